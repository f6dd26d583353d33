"""Add-on preferences: the defaults each new build starts from."""

import bpy


class ManifoldPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    thickness_mm: bpy.props.FloatProperty(
        name="Print Thickness (mm)",
        description="Wall thickness of the printed solid, in millimetres",
        default=2.0,
        min=0.01,
        soft_min=0.2,
        soft_max=20.0,
        precision=2,
    )
    subdivision_levels: bpy.props.IntProperty(
        name="Subdivision Levels",
        description="Catmull-Clark levels applied before thickening; each level quadruples the faces",
        default=3,
        min=0,
        soft_max=5,
        max=8,
    )
    live_rebuild: bpy.props.BoolProperty(
        name="Live Rebuild",
        description="Rebuild the printable mesh whenever a feature parameter changes",
        default=True,
    )

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "thickness_mm")
        layout.prop(self, "subdivision_levels")
        layout.prop(self, "live_rebuild")


classes = (ManifoldPreferences,)
