"""The sculpture's data as Blender holds it: the sculpture collection and its settings,
feature objects and their parameters, rim curves, print settings."""
