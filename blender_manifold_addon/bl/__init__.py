"""Adapters between bpy and our data: mesh read and write, Geometry Nodes modifier inputs,
the scene's units, rendering. Nothing here decides anything about a sculpture."""
