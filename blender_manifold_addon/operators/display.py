"""Operators of the Topology panel: select a rim on the result, move the
orientation seam of a single-sided sculpture (``display``)."""

import bmesh
import bpy
import numpy as np

from ..services import display
from ..model import sculpture
from .modes import to_object_mode
from .sculpt import NO_SCULPTURE, SculptureOperator, _connector_edit, active_sculpture, build_with_progress, refuse
from ..services import build
from .. import names


def border_labels(obj):
    """The result's ``manifold_border`` per vertex, or None without one."""
    attr = obj.data.attributes.get(display.BORDER_ATTRIBUTE) if obj.type == "MESH" else None
    if attr is None or attr.domain != "POINT":
        return None
    values = np.zeros(len(attr.data), dtype=np.int32)
    attr.data.foreach_get("value", values)
    return values


class OBJECT_OT_manifold_display(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_display"
    bl_label = "Display"
    bl_description = "Colour the sculpture's result by what it shows of its topology"

    mode: bpy.props.EnumProperty(name="Display", items=names.DISPLAY_MODES,
                                 description="What the result's colours show")

    @classmethod
    def description(cls, context, properties):
        return next(text for key, _, text in names.DISPLAY_MODES if key == properties.mode)

    def execute(self, context):
        coll = active_sculpture(context)
        s = sculpture.settings(coll)
        s.display = self.mode
        display.paint(sculpture.result_of(coll), self.mode)
        return {"FINISHED"}


class OBJECT_OT_manifold_select_rim(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_select_rim"
    bl_label = "Select Rim"
    bl_description = "Select the vertices of this border loop (rim) on the sculpture's result"

    index: bpy.props.IntProperty(name="Rim", default=1, min=1,
                                 description="Number of the border loop, as the Topology "
                                             "panel lists it")

    @classmethod
    def poll(cls, context):
        coll = active_sculpture(context)
        if coll is None:
            return refuse(cls, NO_SCULPTURE)
        obj = sculpture.result_of(coll)
        return (obj is not None and border_labels(obj) is not None) or refuse(
            cls, f"Build {coll.name} first: its result shows the rims")

    def execute(self, context):
        coll = active_sculpture(context)
        obj = sculpture.result_of(coll)
        border = border_labels(obj)
        picked = np.flatnonzero(border == self.index)
        if not len(picked):
            self.report({"ERROR"}, f"{obj.name} has {border.max(initial=0)} rims, no rim "
                                   f"{self.index}: build {coll.name} again")
            return {"CANCELLED"}
        to_object_mode(context)
        for other in context.selected_objects:
            other.select_set(False)
        obj.hide_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        context.tool_settings.mesh_select_mode = (True, False, False)
        bpy.ops.object.mode_set(mode="EDIT")
        # in Edit Mode: writing the selection of a result's edges in Object Mode
        # crashed Blender 5.0 (the mesh's .select_edge read as INT32_2D)
        bm = bmesh.from_edit_mesh(obj.data)
        on = np.zeros(len(bm.verts), dtype=bool)
        on[picked] = True
        for vert, flag in zip(bm.verts, on.tolist()):
            vert.select_set(flag)
        bm.select_flush(False)
        bm.select_flush(True)
        bmesh.update_edit_mesh(obj.data)
        self.report({"INFO"}, f"Selected rim {self.index} of {coll.name}: {len(picked)} "
                              f"vertices of {obj.name}")
        return {"FINISHED"}


class OBJECT_OT_manifold_move_seam(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_move_seam"
    bl_label = "Move Seam Here"
    bl_description = ("Run the seam of a single-sided sculpture, where its two sheets swap "
                      "colours, along the selected connector faces (put it where it is least "
                      "seen), and rebuild")

    @classmethod
    def poll(cls, context):
        return super().poll(context) and _connector_edit(cls, context)

    def execute(self, context):
        coll = active_sculpture(context)
        obj = context.edit_object
        bpy.ops.object.mode_set(mode="OBJECT")  # the selection reaches the mesh data
        mesh = obj.data
        picked = np.zeros(len(mesh.polygons), dtype=bool)
        mesh.polygons.foreach_get("select", picked)
        if not picked.any():
            bpy.ops.object.mode_set(mode="EDIT")
            self.report({"ERROR"}, f"Select the faces of {obj.name} the seam should run "
                                   f"along, then Move Seam Here")
            return {"CANCELLED"}
        attr = mesh.attributes.get(display.SEAM_HERE_ATTRIBUTE)
        if attr is None or (attr.domain, attr.data_type) != ("FACE", "INT"):
            if attr is not None:
                mesh.attributes.remove(attr)
            attr = mesh.attributes.new(display.SEAM_HERE_ATTRIBUTE, "INT", "FACE")
        attr.data.foreach_set("value", picked.astype(np.int32))
        mesh.update()
        try:
            outcome = build_with_progress(context, coll)
        except build.BuildError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        finally:
            bpy.ops.object.mode_set(mode="EDIT")
        if outcome.report.sides == 2:
            self.report({"INFO"}, f"{coll.name} is two-sided: it has no seam (the faces are "
                                  f"kept for when it becomes single-sided)")
        else:
            self.report({"INFO"}, f"The seam of {coll.name} runs along the {int(picked.sum())} "
                                  f"selected faces of {obj.name} as far as its topology allows")
        sculpture.settings(coll).display = "SHEETS"  # show where it went
        display.paint(sculpture.result_of(coll), "SHEETS")
        return {"FINISHED"}


classes = (OBJECT_OT_manifold_display, OBJECT_OT_manifold_select_rim, OBJECT_OT_manifold_move_seam)
