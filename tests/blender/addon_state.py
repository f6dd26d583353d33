"""What of the add-on Blender currently holds: shared by conftest.py and install_probe.py,
which runs in a subprocess of its own."""

import importlib
import sys

import bpy

REPOSITORY = "user_default"
PACKAGE = "blender_manifold_addon"
MODULE = f"bl_ext.{REPOSITORY}.{PACKAGE}"


def building():
    """The enabled add-on's build (``services.build``)."""
    return importlib.import_module(f"{MODULE}.services.build")


def refereed(collection):
    """The sculpture's report (``BuildReport``) once every check its last build
    left to run has answered, manifold3d's too."""
    importlib.import_module(f"{MODULE}.services.live").wait_for_checks(collection)
    return importlib.import_module(f"{MODULE}.model.sculpture").report_of(collection)


def loaded_modules():
    """Names in sys.modules that belong to the add-on."""
    return sorted(n for n in sys.modules if n == MODULE or n.startswith(MODULE + "."))


def registered_classes():
    """Every bpy class defined in the add-on's modules that Blender has registered."""
    found, pending = set(), [bpy.types.bpy_struct]
    while pending:
        for cls in pending.pop().__subclasses__():
            pending.append(cls)
            if cls.__module__.startswith(MODULE) and cls.is_registered:
                found.add(cls)
    return found


def registered_handlers():
    """Names of the add-on's functions in any of bpy.app.handlers' lists."""
    return sorted(f"{name}:{fn.__name__}" for name in dir(bpy.app.handlers)
                  if isinstance(getattr(bpy.app.handlers, name), list)
                  for fn in getattr(bpy.app.handlers, name)
                  if getattr(fn, "__module__", "").startswith(MODULE))


def repository_directory():
    repo = next(r for r in bpy.context.preferences.extensions.repos if r.module == REPOSITORY)
    return repo.directory
