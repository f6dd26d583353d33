"""Add → Manifold Feature → <kind>: one operator per feature kind, so each
kind's parameters show in the redo panel, as Blender's own primitives do."""

import bpy

from .. import features
from ..generators import KINDS

SUBTYPES = {"LENGTH": "DISTANCE", "ANGLE": "ANGLE", "FACTOR": "FACTOR", "NONE": "NONE"}


def _property(param):
    common = {"name": param.label, "description": param.description,
              "default": param.default, "min": param.min, "max": param.max}
    if param.integer:
        return bpy.props.IntProperty(**common)
    return bpy.props.FloatProperty(subtype=SUBTYPES[param.unit], **common)


class AddFeature:
    """Shared behaviour; ``kind_name`` is set per generated class."""
    bl_options = {"REGISTER", "UNDO"}
    kind_name = ""

    def execute(self, context):
        kind = KINDS[self.kind_name]
        values = {p.name: getattr(self, p.name) for p in kind.params}
        for obj in context.selected_objects:
            obj.select_set(False)
        obj = features.create(kind, values, location=context.scene.cursor.location.copy(),
                              collection=context.collection)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        return {"FINISHED"}


def _operator(kind):
    return type(f"OBJECT_OT_manifold_add_{kind.name}", (AddFeature, bpy.types.Operator), {
        "bl_idname": f"object.manifold_add_{kind.name}",
        "bl_label": f"Add {kind.label}",
        "bl_description": kind.description,
        "kind_name": kind.name,
        "__annotations__": {p.name: _property(p) for p in kind.params},
    })


OPERATORS = [_operator(kind) for kind in KINDS.values()]


class VIEW3D_MT_manifold_add(bpy.types.Menu):
    bl_idname = "VIEW3D_MT_manifold_add"
    bl_label = "Manifold Feature"

    def draw(self, context):
        layout = self.layout
        layout.operator_context = "INVOKE_REGION_WIN"
        for kind, op in zip(KINDS.values(), OPERATORS):
            layout.operator(op.bl_idname, text=kind.label, icon=kind.icon)


def draw_add_menu(self, context):
    self.layout.menu(VIEW3D_MT_manifold_add.bl_idname, icon="MOD_SOLIDIFY")


def register_menu():
    bpy.types.VIEW3D_MT_add.append(draw_add_menu)


def unregister_menu():
    bpy.types.VIEW3D_MT_add.remove(draw_add_menu)


classes = (*OPERATORS, VIEW3D_MT_manifold_add)
