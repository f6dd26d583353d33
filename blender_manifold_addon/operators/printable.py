"""Print operators: run the print checks, select a finding's faces, and Make
Printable, which turns any mesh object into a sculpture of its own.

Make Printable puts the object, unchanged, into a new sculpture as its
connector (it stays in its own collections too), so the sculpture's build,
checks, pose and export all apply and later edits to the object rebuild it.
A mesh that does not build leaves nothing behind."""

import bmesh
import bpy

from ..model import features, print_settings, sculpture
from ..services import print_checks
from ..bl.mesh import to_polymesh
from ..core import budget
from ..model.print_settings import POSE_ITEMS
from .modes import to_object_mode
from .sculpt import NO_SCULPTURE, SculptureOperator, active_sculpture, build_with_progress, refuse
from ..services import build


#: the most faces Make Printable builds: past this the print checks take minutes
MAX_FACES = 2_000_000


def _summary(report):
    bad = len(report.errors())
    return (f"{len(report.findings)} findings, {bad} errors" if report.findings
            else "no findings") + f"; {report.size_text()} as posed"


class OBJECT_OT_manifold_print_checks(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_print_checks"
    bl_label = "Run Print Checks"
    bl_description = ("Check the sculpture's result as a print: pose on the bed, overhangs, "
                      "stability, gaps between walls, bores, wall and bed size (slow on big "
                      "solids)")

    @classmethod
    def poll(cls, context):
        coll = active_sculpture(context)
        if coll is None:
            return refuse(cls, NO_SCULPTURE)
        return sculpture.result_of(coll) is not None or refuse(
            cls, f"{coll.name} has no result yet: build it first")

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            report = print_checks.run(coll)
        except (build.ExportError, ValueError) as err:
            self.report({"ERROR"}, f"Print checks of {coll.name}: {err}")
            return {"CANCELLED"}
        level = "WARNING" if report.errors() else "INFO"
        self.report({level}, f"Print checks of {coll.name}: {_summary(report)}")
        return {"FINISHED"}


class OBJECT_OT_manifold_override_printer(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_override_printer"
    bl_label = "Override Printer"
    bl_description = ("Check this sculpture against its own printer settings, starting from "
                      "the add-on preferences' (or go back to the preferences')")
    bl_options = {"REGISTER", "UNDO"}

    on: bpy.props.BoolProperty(name="Override", default=True,
                               description="Use the sculpture's own printer settings")

    def execute(self, context):
        p = sculpture.settings(active_sculpture(context)).printing
        if self.on:
            print_settings.start_override(p)
        else:
            p.override_printer = False
        return {"FINISHED"}


class OBJECT_OT_manifold_select_finding(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_select_finding"
    bl_label = "Select Finding"
    bl_description = "Select the faces of the result object that this print finding is about"

    index: bpy.props.IntProperty(name="Finding", min=0, options={"HIDDEN"},
                                 description="Which finding of the last print check")

    @classmethod
    def poll(cls, context):
        coll = active_sculpture(context)
        if coll is None:
            return refuse(cls, NO_SCULPTURE)
        if print_checks.report_of(coll) is None:
            return refuse(cls, "Run the print checks first")
        return sculpture.result_of(coll) is not None or refuse(
            cls, f"{coll.name} has no result object: build it again")

    def execute(self, context):
        coll = active_sculpture(context)
        findings = print_checks.report_of(coll).findings
        if self.index >= len(findings) or not len(findings[self.index].indices):
            self.report({"ERROR"}, f"Finding {self.index + 1} of {coll.name} points at no faces")
            return {"CANCELLED"}
        if print_checks.stale(coll):
            self.report({"ERROR"}, f"{coll.name} changed since its print checks: run them again")
            return {"CANCELLED"}
        finding = findings[self.index]
        obj = sculpture.result_of(coll)
        to_object_mode(context)
        for other in context.selected_objects:
            other.select_set(False)
        obj.hide_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        face = finding.element == "face"
        context.tool_settings.mesh_select_mode = (not face, False, face)
        bpy.ops.object.mode_set(mode="EDIT")
        # in Edit Mode, as Select Rim does: writing a result's selection in Object
        # Mode crashed Blender 5.0
        bm = bmesh.from_edit_mesh(obj.data)
        items = bm.faces if face else bm.verts
        for seq in (bm.verts, bm.edges, bm.faces):
            for item in seq:
                item.select = False
        on = set(finding.indices.tolist())
        for i, item in enumerate(items):
            if i in on:
                item.select_set(True)
        bm.select_flush(True)
        bmesh.update_edit_mesh(obj.data)
        self.report({"INFO"}, f"Selected {len(finding.indices)} "
                              f"{'faces' if face else 'vertices'} of {obj.name}")
        return {"FINISHED"}


def _printable_problem(obj):
    """Why ``obj`` cannot be made printable, or None."""
    if obj is None or obj.type != "MESH":
        return "Make a mesh object active"
    if features.kind_of(obj) is not None or sculpture.of_object(obj) is not None:
        return f"{obj.name} is already part of a sculpture: build that sculpture instead"
    if not len(obj.data.polygons):
        return f"{obj.name} has no faces to thicken"
    return None


def can_make_printable(obj):
    return _printable_problem(obj) is None


class OBJECT_OT_manifold_make_printable(bpy.types.Operator):
    bl_idname = "object.manifold_make_printable"
    bl_label = "Make Printable"
    bl_description = ("Make the active mesh (any surface: a hand-made Möbius band, an imported "
                      "OBJ) a sculpture of its own: subdivide and thicken it into a printable "
                      "result, and run the print checks. The mesh itself is not changed")
    bl_options = {"REGISTER", "UNDO"}

    levels: sculpture.setting_property("levels", default=2)
    thickness_mm: sculpture.setting_property("thickness_mm")
    mm_per_unit: sculpture.setting_property(
        "mm_per_unit", description="Printed size of one Blender unit (unset: from the scene's "
                                   "unit scale, as a new sculpture's)")
    pose: bpy.props.EnumProperty(name="Pose", items=POSE_ITEMS, default="model",
                                 description="How the piece stands on the bed")

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            return refuse(cls, "Make Printable works in Object Mode: press Tab to leave Edit Mode")
        problem = _printable_problem(context.active_object)
        return problem is None or refuse(cls, problem)

    def invoke(self, context, event):
        prefs = sculpture.preferences()
        if prefs is not None:
            self.levels, self.thickness_mm = prefs.subdivision_levels, prefs.thickness_mm
        return self.execute(context)

    def execute(self, context):
        obj = context.active_object
        faces = 2 * budget.surface_faces(to_polymesh(obj.data), self.levels)  # both sides
        if faces > MAX_FACES:
            self.report({"ERROR"}, f"{obj.name} cannot be made printable: at {self.levels} "
                                   f"levels its solid would have about {faces:,.0f} faces, "
                                   f"more than Make Printable makes ({MAX_FACES:,}): lower "
                                   f"the levels")
            return {"CANCELLED"}
        coll = sculpture.new(f"{obj.name} Printable", context.scene.collection)
        s = sculpture.settings(coll)
        empty = s.connector  # the object itself connects
        coll.objects.link(obj)
        s.connector, s.connector_mesh = obj, obj.data
        mesh = empty.data
        bpy.data.objects.remove(empty)
        bpy.data.meshes.remove(mesh)
        s.levels, s.thickness_mm, s.printing.pose = self.levels, self.thickness_mm, self.pose
        if self.properties.is_property_set("mm_per_unit"):
            s.mm_per_unit = self.mm_per_unit
        try:
            build_with_progress(context, coll)
            report = print_checks.run(coll)
        except (build.BuildError, ValueError) as err:
            _discard(coll, obj)
            self.report({"ERROR"}, f"{obj.name} cannot be made printable: {err}")
            return {"CANCELLED"}
        self.report({"WARNING"} if report.errors() else {"INFO"},
                    f"Made {coll.name} from {obj.name}: {_summary(report)}")
        return {"FINISHED"}


def _discard(collection, obj):
    """Take a failed Make Printable back: the collection and what it made go,
    ``obj`` stays where it was."""
    collection.objects.unlink(obj)
    for other in list(collection.objects):
        bpy.data.objects.remove(other)
    bpy.data.collections.remove(collection)


def draw_object_menu(self, context):
    self.layout.operator(OBJECT_OT_manifold_make_printable.bl_idname, icon="MOD_SOLIDIFY")


def register_menu():
    bpy.types.VIEW3D_MT_object.append(draw_object_menu)


def unregister_menu():
    bpy.types.VIEW3D_MT_object.remove(draw_object_menu)


classes = (OBJECT_OT_manifold_print_checks, OBJECT_OT_manifold_override_printer,
           OBJECT_OT_manifold_select_finding,
           OBJECT_OT_manifold_make_printable)
