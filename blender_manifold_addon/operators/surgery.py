"""Surgery on the connecting sheet in Edit Mode: Add Handle, Split Tunnel,
Punch Hole, Grow Funnel, Grow Bulb on the selected connector faces. The geometry is
``assembly.surgery``'s; these operators read the selection, say what the cut
does to the topology (``Previewing``) and make it in the edit mesh, so
Blender's Edit Mode undo takes it back. The new vertices are free: the
rubber sheet carries them, the rims they grow from keep their anchors."""

import bmesh
import bpy

from ..services import connect
from ..assembly import surgery
from ..model import sculpture
from .sculpt import (Previewing, SculptureOperator, _connector_edit, active_sculpture,
                     draw_with_preview, preview_property, with_preview)

SIDES = [("FRONT", "Front", "Along the patch's normal (the side the sheet's faces face)"),
         ("BACK", "Back", "Against the patch's normal")]
SIGN = {"FRONT": 1, "BACK": -1}


def tube_rows():
    return bpy.props.IntProperty(name="Rows", default=0, min=0, max=64,
                                 description="Quad rows along the tube (0: about as long as "
                                             "the rims' edges)")


def _planned(props, cut, obj, bm):
    """(The connector's sheet, read from its edit mesh, whose mesh data lags
    behind; the cut ``cut`` makes with the options ``props`` of its selected
    faces).
    Raises ``SurgeryError`` saying why there is none."""
    bm.faces.index_update()
    sheet = connect.bmesh_sheet(bm, obj.matrix_world)
    selected = [f.index for f in bm.faces if f.select]
    return sheet, cut(props, sheet[0], selected, sheet[1].feature != 0)


class SurgeryOperator(SculptureOperator, Previewing):
    """Reads the connector's selected faces, cuts, says the topology, applies."""
    topology: preview_property()

    @classmethod
    def poll(cls, context):
        return super().poll(context) and _connector_edit(cls, context)

    @staticmethod
    def cut(props, mesh, selected, anchored):
        """The ``surgery.Cut`` the options ``props`` (the operator's, or a
        button's for its tooltip) make of the selected faces."""
        raise NotImplementedError

    def execute(self, context):
        obj = context.edit_object
        coll = active_sculpture(context)
        bm = bmesh.from_edit_mesh(obj.data)
        try:
            sheet, cut = _planned(self, self.cut, obj, bm)
        except surgery.SurgeryError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        said = self.foresee(connect.preview, coll, surgery.cut_sheet(sheet, cut), sheet)
        self.also(coll, sheet, [f.index for f in bm.faces if f.select])
        new = connect.apply_cut(bm, cut, obj.matrix_world.inverted())
        for face in bm.faces:
            face.select_set(False)
        for face in new:
            face.select_set(True)
        bmesh.update_edit_mesh(obj.data)
        self.report({"INFO"}, f"{self.bl_label}: {len(new)} new faces in {obj.name}" + said)
        return {"FINISHED"}

    @classmethod
    def description(cls, context, properties):
        """The tooltip: what the cut of the faces selected now does."""
        obj, coll = context.edit_object, active_sculpture(context)
        if coll is None or obj is None or not sculpture.is_connector(obj):
            return cls.bl_description
        try:
            sheet, cut = _planned(properties, cls.cut, obj, bmesh.from_edit_mesh(obj.data))
            return with_preview(cls.bl_description,
                                connect.preview(coll, surgery.cut_sheet(sheet, cut), sheet))
        except ValueError:
            return cls.bl_description

    def also(self, coll, sheet, selected):
        """More for the redo panel (the handle's other choice)."""

    def draw(self, context):
        draw_with_preview(self, self.shown)


class OBJECT_OT_manifold_add_handle(SurgeryOperator, bpy.types.Operator):
    bl_idname = "object.manifold_add_handle"
    bl_label = "Add Handle"
    bl_description = ("Join two selected patches of connector faces with a tube leaving each "
                      "along its normal: from the same side it adds a handle, from opposite "
                      "sides it is Dyck's loop and makes the surface single-sided")

    side_a: bpy.props.EnumProperty(name="First End", items=SIDES, default="FRONT",
                                   description="Side of the sheet the tube leaves the first "
                                               "patch (the one with the lowest face) from")
    side_b: bpy.props.EnumProperty(name="Second End", items=SIDES, default="FRONT",
                                   description="Side of the sheet the tube enters the second "
                                               "patch from")
    rows: tube_rows()

    shown = ("side_a", "side_b", "rows")

    @staticmethod
    def cut(props, mesh, selected, anchored):
        return surgery.handle(mesh, selected, SIGN[props.side_a], SIGN[props.side_b],
                              rows=props.rows or None, anchored=anchored)

    def also(self, coll, sheet, selected):
        other = "BACK" if self.side_b == "FRONT" else "FRONT"
        cut = surgery.handle(sheet[0], selected, SIGN[self.side_a], SIGN[other],
                             rows=self.rows or None, anchored=sheet[1].feature != 0)
        try:
            change = connect.preview(coll, surgery.cut_sheet(sheet, cut), sheet)
        except ValueError:
            return
        self.topology += f"\nSecond end from the {other.lower()}: {', '.join(change.words())}"


class OBJECT_OT_manifold_split_tunnel(SurgeryOperator, bpy.types.Operator):
    bl_idname = "object.manifold_split_tunnel"
    bl_label = "Split Tunnel"
    bl_description = ("Join two selected patches of connector faces that face each other "
                      "across a tunnel with a tube straight between them: the tunnel splits "
                      "into two branches that recombine")

    rows: tube_rows()

    shown = ("rows",)

    @staticmethod
    def cut(props, mesh, selected, anchored):
        return surgery.split(mesh, selected, props.rows or None, anchored)


class OBJECT_OT_manifold_punch_hole(SurgeryOperator, bpy.types.Operator):
    bl_idname = "object.manifold_punch_hole"
    bl_label = "Punch Hole"
    bl_description = ("Open the selected patch of connector faces into a new rim, bordered "
                      "by a strip of quads (one border more)")

    width: bpy.props.FloatProperty(name="Rim Strip", default=0.3, min=0.05, max=0.9,
                                   subtype="FACTOR",
                                   description="How far the strip reaches from the patch's "
                                               "rim towards its middle")

    shown = ("width",)

    @staticmethod
    def cut(props, mesh, selected, anchored):
        return surgery.hole(mesh, selected, props.width, anchored)


class Growing(SurgeryOperator):
    """Grows a patch out from one side of the sheet."""
    side: bpy.props.EnumProperty(name="Side", items=SIDES, default="FRONT",
                                 description="Side of the sheet it grows from")
    length: bpy.props.FloatProperty(name="Length", default=1.0, min=1e-3, subtype="DISTANCE",
                                    description="How far it reaches out")


class OBJECT_OT_manifold_grow_funnel(Growing, bpy.types.Operator):
    bl_idname = "object.manifold_grow_funnel"
    bl_label = "Grow Funnel"
    bl_description = ("Grow the selected patch of connector faces out into a funnel that "
                      "ends in a rim (one border more)")

    flare: bpy.props.FloatProperty(name="Flare", default=0.5, min=-0.9, max=5.0,
                                   description="How much wider the open end is than the "
                                               "patch (0: a straight tube)")

    shown = ("side", "length", "flare")

    @staticmethod
    def cut(props, mesh, selected, anchored):
        return surgery.funnel(mesh, selected, SIGN[props.side], props.length, props.flare,
                              anchored)


class OBJECT_OT_manifold_grow_bulb(Growing, bpy.types.Operator):
    bl_idname = "object.manifold_grow_bulb"
    bl_label = "Grow Bulb"
    bl_description = ("Grow the selected patch of connector faces out into a closed bulb "
                      "(the topology stays as it is)")

    radius: bpy.props.FloatProperty(name="Radius", default=1.5, min=0.2, max=5.0,
                                    description="The bulb's widest radius, times the patch's")

    shown = ("side", "length", "radius")

    @staticmethod
    def cut(props, mesh, selected, anchored):
        return surgery.bulb(mesh, selected, SIGN[props.side], props.length, props.radius,
                            anchored)


def draw_entries(layout):
    """The surgery operators, for the Connect panel in the connector's Edit Mode."""
    col = layout.column(align=True)
    col.label(text="Grow the surface (faces selected):")
    col.operator(OBJECT_OT_manifold_add_handle.bl_idname, icon="MOD_CURVE")
    col.operator(OBJECT_OT_manifold_split_tunnel.bl_idname, icon="MOD_BOOLEAN")
    col.operator(OBJECT_OT_manifold_punch_hole.bl_idname, icon="MESH_CIRCLE")
    col.operator(OBJECT_OT_manifold_grow_funnel.bl_idname, icon="MESH_CONE")
    col.operator(OBJECT_OT_manifold_grow_bulb.bl_idname, icon="MESH_UVSPHERE")


classes = (OBJECT_OT_manifold_add_handle, OBJECT_OT_manifold_split_tunnel,
           OBJECT_OT_manifold_punch_hole,
           OBJECT_OT_manifold_grow_funnel, OBJECT_OT_manifold_grow_bulb)
