"""Add → Manifold Feature → Example Sculpture: model one of the paper's sculptures
(``examples/``) in the current scene, ready to change and build."""

import bpy

from .. import examples
from .modes import to_object_mode
from .sculpt import build_with_progress
from ..services import build

# Blender keeps only pointers to enum strings: the items must outlive the call
EXAMPLE_ITEMS = []


def _items():
    if not EXAMPLE_ITEMS:
        for name in examples.available():
            info = examples.summary(examples.module(name))
            EXAMPLE_ITEMS.append((name, info["title"], info["description"]))
    return EXAMPLE_ITEMS


class OBJECT_OT_manifold_add_example(bpy.types.Operator):
    bl_idname = "object.manifold_add_example"
    bl_label = "Add Example Sculpture"
    bl_description = ("Model one of the reference paper's sculptures from the add-on's "
                      "features and connecting mesh, as a new sculpture collection")
    bl_options = {"REGISTER", "UNDO"}

    example: bpy.props.EnumProperty(name="Example", items=_items())
    build: bpy.props.BoolProperty(name="Build", default=True,
                                  description="Build the printable solid right away")

    @classmethod
    def description(cls, context, properties):
        """Each example's menu entry tells what that example is."""
        return next((text for name, _, text in _items() if name == properties.example),
                    cls.bl_description)

    def execute(self, context):
        to_object_mode(context)
        coll = examples.module(self.example).build()
        layer = context.view_layer.layer_collection.children.get(coll.name)
        if layer is not None:
            context.view_layer.active_layer_collection = layer
        if not self.build:
            return {"FINISHED"}
        try:
            outcome = build_with_progress(context, coll)
        except build.BuildError as err:
            self.report({"WARNING"}, f"Modelled {coll.name}, but the build stopped: {err}")
            return {"FINISHED"}
        self.report({"INFO"}, f"Built {coll.name} in {1e3 * outcome.seconds:.0f} ms")
        return {"FINISHED"}


class VIEW3D_MT_manifold_examples(bpy.types.Menu):
    bl_idname = "VIEW3D_MT_manifold_examples"
    bl_label = "Example Sculpture"

    def draw(self, context):
        for name, title, _ in EXAMPLE_ITEMS:
            self.layout.operator(OBJECT_OT_manifold_add_example.bl_idname,
                                 text=title).example = name


def draw_feature_menu(self, context):
    self.layout.separator()
    self.layout.menu(VIEW3D_MT_manifold_examples.bl_idname, icon="OUTLINER_COLLECTION")


# at the foot of the palette's own submenu: one Add-menu entry for the add-on
def register_menu():
    bpy.types.VIEW3D_MT_manifold_add.append(draw_feature_menu)


def unregister_menu():
    bpy.types.VIEW3D_MT_manifold_add.remove(draw_feature_menu)


classes = (OBJECT_OT_manifold_add_example, VIEW3D_MT_manifold_examples)
