"""Add → Manifold Feature → <kind>: one operator per feature kind, so each
kind's parameters show in the redo panel, as Blender's own primitives do; and
the operators on a rim's curve (``rim_curve``): edit it, snap it onto the rim,
free the control points from it; and Edit Sweep Curve (``sweep_curve``)."""

import bpy

from ..model import features, rim_curve, sweep_curve
from ..generators import KINDS
from .modes import to_object_mode

def _property(param):
    common = {"name": param.label, "description": param.description,
              "default": param.default, "min": param.min, "max": param.max}
    if param.integer:
        return bpy.props.IntProperty(**common)
    return bpy.props.FloatProperty(subtype=param.subtype, **common)


def select_only(context, obj):
    """Make ``obj`` the one selected object, and the active one."""
    for other in context.selected_objects:
        other.select_set(False)
    obj.hide_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj


class AddFeature:
    """Shared behaviour; ``kind_name`` is set per generated class."""
    bl_options = {"REGISTER", "UNDO"}
    kind_name = ""

    def execute(self, context):
        kind = KINDS[self.kind_name]
        values = {p.name: getattr(self, p.name) for p in kind.params}
        to_object_mode(context)
        obj = features.create(kind, values, location=context.scene.cursor.location.copy(),
                              collection=context.collection)
        select_only(context, obj)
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


def curve_rim(context):
    """The rim the active object is, or whose curve it is (None otherwise)."""
    obj = context.active_object
    if rim_curve.has_curve(features.kind_of(obj)):
        return obj
    return rim_curve.rim_of(obj)


class RimCurveOperator:
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if curve_rim(context) is None:
            cls.poll_message_set("Select a rim or twisted rim, or its curve")
            return False
        return True


class OBJECT_OT_manifold_edit_rim_curve(RimCurveOperator, bpy.types.Operator):
    bl_idname = "object.manifold_edit_rim_curve"
    bl_label = "Edit Rim Curve"
    bl_description = ("Edit the rim's curve in Edit Mode with Blender's curve tools; the rim "
                      "follows it (a rim without one gets a curve through its control points)")

    def execute(self, context):
        obj = curve_rim(context)
        to_object_mode(context)
        curve = rim_curve.link(obj, features.get_params(obj), features.input_paths(obj),
                               context.collection)
        select_only(context, curve)
        bpy.ops.object.mode_set(mode="EDIT")
        return {"FINISHED"}


class OBJECT_OT_manifold_snap_rim_curve(RimCurveOperator, bpy.types.Operator):
    bl_idname = "object.manifold_snap_rim_curve"
    bl_label = "Snap Curve to Rim"
    bl_description = ("Move the curve's points to where the rim holds them (points out of "
                      "the rim's range stay at its limits) and the curve back onto the rim")

    @classmethod
    def poll(cls, context):
        if not super().poll(context):
            return False
        if rim_curve.curve_data(curve_rim(context)) is None:
            cls.poll_message_set("The rim has no curve: Make Curve gives it one")
            return False
        return True

    def execute(self, context):
        obj = curve_rim(context)
        rim_curve.snap(obj, features.get_params(obj))
        return {"FINISHED"}


class OBJECT_OT_manifold_free_rim_curve(RimCurveOperator, bpy.types.Operator):
    bl_idname = "object.manifold_free_rim_curve"
    bl_label = "Free Control Points"
    bl_description = ("Delete the rim's curve: the control points keep their values and are "
                      "set in the modifier again")

    poll = OBJECT_OT_manifold_snap_rim_curve.poll

    def execute(self, context):
        obj = curve_rim(context)
        to_object_mode(context)
        rim_curve.free(obj, features.input_paths(obj))
        select_only(context, obj)
        return {"FINISHED"}


def curve_sweep(context):
    """The sweep the active object is, or whose curve it is (None otherwise)."""
    obj = context.active_object
    if sweep_curve.has_curve(features.kind_of(obj)):
        return obj
    if obj is not None and obj.type == "CURVE" and sweep_curve.has_curve(
            features.kind_of(obj.parent)) and sweep_curve.curve_data(obj.parent) == obj.data:
        return obj.parent
    return None


class OBJECT_OT_manifold_edit_sweep_curve(bpy.types.Operator):
    bl_idname = "object.manifold_edit_sweep_curve"
    bl_label = "Edit Sweep Curve"
    bl_description = ("Edit the sweep's curve in Edit Mode with Blender's curve tools; the "
                      "sweep follows it (a sweep whose curve object was deleted gets it back)")
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if curve_sweep(context) is None:
            cls.poll_message_set("Select a sweep, or its curve")
            return False
        return True

    def execute(self, context):
        obj = curve_sweep(context)
        to_object_mode(context)
        curve = features.link_sweep_curve(obj, context.collection)
        select_only(context, curve)
        bpy.ops.object.mode_set(mode="EDIT")
        return {"FINISHED"}


classes = (*OPERATORS, VIEW3D_MT_manifold_add, OBJECT_OT_manifold_edit_sweep_curve,
           OBJECT_OT_manifold_edit_rim_curve,
           OBJECT_OT_manifold_snap_rim_curve, OBJECT_OT_manifold_free_rim_curve)
