"""Blender operators: add features, connect, symmetry, build, export.

Imported only from register(), so modules here may import bpy. Each operator module
defines its own ``classes`` tuple; add it to ``classes`` below to have it registered.
"""

from . import add_feature, display, examples, export, jitter, moves, printable, sculpt, surgery

classes = (*add_feature.classes, *sculpt.classes, *export.classes, *examples.classes,
           *jitter.classes, *display.classes, *printable.classes, *surgery.classes,
           *moves.classes)


def register_menus():
    add_feature.register_menu()
    examples.register_menu()
    export.register_menu()
    printable.register_menu()


def unregister_menus():
    printable.unregister_menu()
    export.unregister_menu()
    examples.unregister_menu()
    add_feature.unregister_menu()
