"""File → Export: the active sculpture's printable solid as binary STL, OBJ or
3MF, in millimetres (a 3MF as posed and scaled on the bed by the sculpture's
print settings). Files are written to a temporary file and renamed, so a
failed export leaves any previous file intact.

Export writes only the truth: a result that is out of date (its sculpture
changed since the build, or the last build failed) or that failed its build
checks is refused unless Export Anyway is ticked, as the command line refuses
one without ``--allow-invalid``; a 3MF is refused too on an error of the
print checks (which it runs if the last ones are stale). Export waits for
manifold3d, the referee of every file that leaves, and writes nothing, even
with Export Anyway, where it has not confirmed our proof."""

import os

import bpy
import numpy as np
from bpy_extras.io_utils import ExportHelper

from ..services import live, print_checks
from ..model import sculpture
from ..bl.mesh import to_polymesh
from ..core import io
from ..core.threemf import write_3mf
from .modes import in_object_mode
from .sculpt import NO_SCULPTURE, active_sculpture, refuse
from ..services import build
from .. import names


def export(collection, path, write):
    """Write the printable mesh with ``write(path, mesh)``; returns the mesh."""
    mesh = build.printable_mesh(collection)
    write(path, mesh)
    return mesh


class ExportSolid(ExportHelper):
    """Shared behaviour; each format sets ``filename_ext``, ``filter_glob`` and ``write``."""
    bl_options = {"REGISTER"}

    anyway: bpy.props.BoolProperty(
        name="Export Anyway", default=False,
        description="Write the solid even if it is out of date or failed its print checks "
                    "(the command line's --allow-invalid)")

    @classmethod
    def poll(cls, context):
        return active_sculpture(context) is not None or refuse(cls, NO_SCULPTURE)

    def invoke(self, context, event):
        if not self.filepath:
            folder = os.path.dirname(bpy.data.filepath)
            name = bpy.path.clean_name(active_sculpture(context).name)
            self.filepath = os.path.join(folder, name + self.filename_ext)
        return super().invoke(context, event)

    def refusals(self, collection):
        return build.export_refusals(collection)

    def write_file(self, collection):
        """Write the file; returns the mesh written."""
        return export(collection, self.filepath, self.write)

    def execute(self, context):
        coll = active_sculpture(context)
        live.wait_for_checks(coll)  # checks still running: only a checked solid goes out
        held = build.referee_refusal(coll)
        if held:
            self.report({"ERROR"}, f"Nothing written: {held}")
            return {"CANCELLED"}
        try:
            with in_object_mode(context):  # the connector's edits count
                refusals = self.refusals(coll)
            if refusals and not self.anyway:
                self.report({"ERROR"}, f"Nothing written: {'; '.join(refusals)} (or tick "
                                       f"Export Anyway)")
                return {"CANCELLED"}
            mesh = self.write_file(coll)
        except (build.ExportError, OSError, ValueError) as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        if refusals:
            self.report({"WARNING"}, f"Wrote {coll.name} to {self.filepath} anyway: "
                                     + "; ".join(refusals))
        else:
            self.report({"INFO"}, f"Wrote {mesh.n_faces:,} faces of {coll.name} to "
                                  f"{self.filepath}")
        return {"FINISHED"}


class EXPORT_MESH_OT_manifold_stl(ExportSolid, bpy.types.Operator):
    bl_idname = "export_mesh.manifold_stl"
    bl_label = "Export Printable STL"
    bl_description = "Write the active sculpture's printable solid as binary STL, in millimetres"

    filename_ext = ".stl"
    filter_glob: bpy.props.StringProperty(default="*.stl", options={"HIDDEN"})
    write = staticmethod(io.write_stl)


class EXPORT_MESH_OT_manifold_obj(ExportSolid, bpy.types.Operator):
    bl_idname = "export_mesh.manifold_obj"
    bl_label = "Export Printable OBJ"
    bl_description = "Write the active sculpture's printable solid as OBJ, in millimetres"

    filename_ext = ".obj"
    filter_glob: bpy.props.StringProperty(default="*.obj", options={"HIDDEN"})
    write = staticmethod(io.write_obj)


def sheet_of_triangles(mesh, poly):
    """Per triangle of ``poly`` (the result ``mesh``'s faces fanned) 0 or 1: the
    wall's sheet it lies on (rims go with the first)."""
    attr = mesh.attributes.get(names.SHEET_ATTRIBUTE)
    if attr is None:
        raise build.ExportError(f"{mesh.name} has no {names.SHEET_ATTRIBUTE} "
                                    f"attribute: build it again for two materials")
    sheet = np.zeros(len(mesh.polygons), np.int32)
    attr.data.foreach_get("value", sheet)
    return np.repeat(sheet == 2, poly.face_sizes - 2).astype(np.int64)


class EXPORT_MESH_OT_manifold_3mf(ExportSolid, bpy.types.Operator):
    bl_idname = "export_mesh.manifold_3mf"
    bl_label = "Export Printable 3MF"
    bl_description = ("Write the active sculpture's printable solid as 3MF, in millimetres, "
                      "posed and scaled on the bed as its print settings say")

    filename_ext = ".3mf"
    filter_glob: bpy.props.StringProperty(default="*.3mf", options={"HIDDEN"})
    two_materials: bpy.props.BoolProperty(
        name="Two materials", default=False,
        description="Give the wall's two sheets a material each, so a two-colour print shows "
                    "both sides (on a one-sided piece, the seam where the colour swaps)")

    def refusals(self, collection):
        out = super().refusals(collection)
        if sculpture.result_of(collection) is None:
            return out  # write_file says: build it first
        return out + [f"the print checks of {collection.name} found: {e}"
                      for e in print_checks.current_report(collection).errors()]

    def write_file(self, collection):
        report = print_checks.current_report(collection)
        mesh = sculpture.result_of(collection).data
        poly = to_polymesh(mesh)
        write_3mf(self.filepath, print_checks.posed_vertices(collection, report),
                  poly.triangles(), title=collection.name,
                  sheets=sheet_of_triangles(mesh, poly) if self.two_materials else None)
        return poly


OPERATORS = (EXPORT_MESH_OT_manifold_stl, EXPORT_MESH_OT_manifold_obj, EXPORT_MESH_OT_manifold_3mf)


def draw_export_menu(self, context):
    for op in OPERATORS:
        self.layout.operator(op.bl_idname, text=f"Manifold Sculpture ({op.filename_ext})")


def register_menu():
    bpy.types.TOPBAR_MT_file_export.append(draw_export_menu)


def unregister_menu():
    bpy.types.TOPBAR_MT_file_export.remove(draw_export_menu)


classes = OPERATORS
