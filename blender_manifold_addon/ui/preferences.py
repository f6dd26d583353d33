"""Add-on preferences: the defaults each new build starts from."""

import bpy

from .. import names
from ..model.print_settings import PrinterFields, draw_printer


class ManifoldPreferences(PrinterFields, bpy.types.AddonPreferences):
    bl_idname = names.PACKAGE

    thickness_mm: bpy.props.FloatProperty(
        name="Thickness (mm)",
        description="Printed wall thickness of new sculptures, in millimetres",
        default=2.0,
        min=0.01,
        soft_min=0.2,
        soft_max=20.0,
        precision=2,
    )
    subdivision_levels: bpy.props.IntProperty(
        name="Levels",
        description="Catmull-Clark levels of new sculptures before thickening; each level "
                    "quadruples the faces",
        default=3,
        min=0,
        soft_max=5,
        max=7,
    )
    live_rebuild: bpy.props.BoolProperty(
        name="Live Rebuild",
        description="Rebuild a live sculpture whenever a feature, the connector or a build "
                    "setting changes",
        default=True,
    )
    live_face_limit: bpy.props.IntProperty(
        name="Live Rebuild Face Limit",
        description="Live rebuild skips a sculpture whose solid would have more faces than "
                    "this (the Build button builds it), so the viewport stays responsive",
        default=300_000,
        min=1000,
        soft_max=2_000_000,
    )

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "thickness_mm")
        layout.prop(self, "subdivision_levels")
        layout.prop(self, "live_rebuild")
        layout.prop(self, "live_face_limit")
        layout.label(text="Printer (a sculpture can override it)", icon="MOD_BUILD")
        draw_printer(layout, self)


classes = (ManifoldPreferences,)
