"""Manifold Sculptures: design printable 2-manifold sculptures in Blender.

This file must import without bpy: the geometry core (``core/``) also runs as plain
Python, ``python -m blender_manifold_addon.core``. Everything that needs bpy is imported
inside register().
"""

import sys


def _class_registry():
    """Blender's (register, unregister) pair for every class the add-on defines."""
    import bpy

    from . import operators
    from .ui import preferences, panels
    from .model import sculpture

    return bpy.utils.register_classes_factory(
        (*preferences.classes, *sculpture.classes, *operators.classes, *panels.classes))


def register():
    from .services import live
    from . import operators
    from .model import sculpture

    register_classes, _ = _class_registry()
    register_classes()
    sculpture.register()
    operators.register_menus()
    live.register()


def unregister():
    from .services import live
    from . import operators
    from .model import sculpture

    live.unregister()
    operators.unregister_menus()
    sculpture.unregister()
    _, unregister_classes = _class_registry()
    unregister_classes()
    _forget_modules()


def _forget_modules():
    """Drop this package from sys.modules: a disabled add-on leaves nothing behind, and
    the next enable imports the code afresh (Blender itself only reloads the top module)."""
    for name in [n for n in sys.modules if n == __name__ or n.startswith(__name__ + ".")]:
        del sys.modules[name]
