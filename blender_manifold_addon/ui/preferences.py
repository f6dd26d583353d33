"""Add-on preferences: the settings each new sculpture starts from, live rebuild, the printer."""

import bpy

from .. import names
from ..model import sculpture
from ..model.print_settings import PrinterFields, draw_printer


class ManifoldPreferences(PrinterFields, bpy.types.AddonPreferences):
    bl_idname = names.PACKAGE

    thickness_mm: sculpture.setting_property(
        "thickness_mm", description="Printed wall thickness of new sculptures, in millimetres",
        soft_min=0.2, precision=2)
    subdivision_levels: sculpture.setting_property(
        "levels", description="Catmull-Clark levels of new sculptures before thickening; each "
                              "level quadruples the faces")
    live_rebuild: bpy.props.BoolProperty(
        name="Live Rebuild",
        description="Rebuild a live sculpture whenever a feature, the connector or a build "
                    "setting changes",
        default=names.LIVE_REBUILD,
    )
    live_face_limit: bpy.props.IntProperty(
        name="Live Rebuild Face Limit",
        description="Live rebuild skips a sculpture whose solid would have more faces than "
                    "this (the Build button builds it), so the viewport stays responsive",
        default=names.LIVE_FACE_LIMIT,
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
