"""Object Mode for operators that read or write whole objects, as Blender's own
Add menu leaves Edit Mode before adding."""

import contextlib

import bpy


def to_object_mode(context):
    """Leave Edit (or any other) Mode, so every object's data is current."""
    if context.mode != "OBJECT" and context.active_object is not None:
        bpy.ops.object.mode_set(mode="OBJECT")


@contextlib.contextmanager
def in_object_mode(context):
    """Object Mode for the block (the edit data reaches the meshes, and what the
    block writes reaches the edit data after), then back to the mode it left."""
    obj, mode = context.active_object, context.active_object and context.active_object.mode
    to_object_mode(context)
    try:
        yield
    finally:
        if mode not in (None, "OBJECT") and obj.name in bpy.data.objects \
                and context.view_layer.objects.active == obj:
            bpy.ops.object.mode_set(mode=mode)
