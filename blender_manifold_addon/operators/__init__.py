"""Blender operators: add features, connect, symmetry, build, export.

Imported only from register(), so modules here may import bpy. Each operator module
defines its own ``classes`` tuple; add it to ``classes`` below to have it registered.
"""

classes = ()
