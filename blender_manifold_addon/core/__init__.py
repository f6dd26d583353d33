"""The geometry core: pure Python + numpy, never imports bpy.

Data flows one way: validate → classify → subdivide → thicken → check."""
