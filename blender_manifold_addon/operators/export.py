"""File → Export: the active sculpture's printable solid as binary STL, OBJ or
3MF, in millimetres (a 3MF placed on the bed, as modelled). Files are written through ``core.io``, which writes a temporary
file and renames it, so a failed export leaves any previous file intact.

Export writes only the truth: a result that is out of date (its sculpture
changed since the build, or the last build failed) or that failed its print
checks is refused unless Export Anyway is ticked, as the command line refuses
one without ``--allow-invalid``."""

import os

import bpy
from bpy_extras.io_utils import ExportHelper

from .. import live, sculpture
from ..core import io
from ..core.pose import placement
from ..core.printer import PrinterSettings
from ..core.threemf import write_3mf
from .modes import in_object_mode
from .sculpt import NO_SCULPTURE, active_sculpture, refuse


def export(collection, path, write):
    """Write the printable mesh with ``write(path, mesh)``; returns the mesh."""
    mesh = sculpture.printable_mesh(collection)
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

    def execute(self, context):
        coll = active_sculpture(context)
        live.wait_for_checks(coll)  # a live rebuild's slow checks: only a checked solid goes out
        with in_object_mode(context):  # the connector's edits count
            refusals = sculpture.export_refusals(coll)
        if refusals and not self.anyway:
            self.report({"ERROR"}, f"Nothing written: {'; '.join(refusals)} (or tick Export "
                                   f"Anyway)")
            return {"CANCELLED"}
        try:
            mesh = export(coll, self.filepath, self.write)
        except (sculpture.ExportError, OSError, ValueError) as err:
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


def write_placed_3mf(path, mesh):
    """``mesh`` (millimetres) as 3MF, standing as modelled on the bed, centred."""
    vertices = mesh.vertices + placement(mesh.vertices, PrinterSettings())
    write_3mf(path, vertices, mesh.triangles(), title=os.path.splitext(os.path.basename(path))[0])


class EXPORT_MESH_OT_manifold_3mf(ExportSolid, bpy.types.Operator):
    bl_idname = "export_mesh.manifold_3mf"
    bl_label = "Export Printable 3MF"
    bl_description = ("Write the active sculpture's printable solid as 3MF, in millimetres, "
                      "standing as modelled on the bed")

    filename_ext = ".3mf"
    filter_glob: bpy.props.StringProperty(default="*.3mf", options={"HIDDEN"})
    write = staticmethod(write_placed_3mf)


OPERATORS = (EXPORT_MESH_OT_manifold_stl, EXPORT_MESH_OT_manifold_obj, EXPORT_MESH_OT_manifold_3mf)


def draw_export_menu(self, context):
    for op in OPERATORS:
        self.layout.operator(op.bl_idname, text=f"Manifold Sculpture ({op.filename_ext})")


def register_menu():
    bpy.types.TOPBAR_MT_file_export.append(draw_export_menu)


def unregister_menu():
    bpy.types.TOPBAR_MT_file_export.remove(draw_export_menu)


classes = OPERATORS
