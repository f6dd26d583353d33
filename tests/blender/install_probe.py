"""Install built extension zips with Blender's own operator and report what happened.

Run by test_install.py in a fresh Python whose BLENDER_USER_RESOURCES is an empty folder:

    python install_probe.py THIS_PLATFORM.zip OTHER_PLATFORM.zip

Prints one line, PROBE followed by JSON; the test judges it.
"""

import json
import sys
from pathlib import Path

import bpy
import addon_utils  # Blender's own; importable once bpy is

from addon_state import (MODULE, PACKAGE, REPOSITORY, loaded_modules, registered_classes,
                         registered_handlers, repository_directory)


def install(zip_path):
    return sorted(bpy.ops.extensions.package_install_files(
        filepath=zip_path, repo=REPOSITORY, enable_on_install=True))


def main(this_zip, other_zip):
    report = {}
    # First the wrong platform, while nothing is installed: Blender must refuse it.
    report["other_platform"] = {
        "result": install(other_zip),
        "installed": (Path(repository_directory()) / PACKAGE).exists(),
        "enabled": MODULE in bpy.context.preferences.addons,
    }

    report["result"] = install(this_zip)
    report["check"] = addon_utils.check(MODULE)
    report["module_file"] = sys.modules[MODULE].__file__
    prefs = bpy.context.preferences.addons[MODULE].preferences
    report["prefs"] = {name: getattr(prefs, name)
                       for name in ("thickness_mm", "subdivision_levels", "live_rebuild")}
    site_packages = Path(bpy.utils.user_resource("EXTENSIONS", path=".local")).glob("lib/python*/site-packages")
    report["wheel_files"] = sorted(f.name for d in site_packages for f in d.iterdir())

    classes = registered_classes()
    report["classes"] = sorted(cls.__name__ for cls in classes)
    report["handlers"] = registered_handlers()
    assert bpy.ops.preferences.addon_disable(module=MODULE) == {"FINISHED"}
    report["after_disable"] = {
        "check": addon_utils.check(MODULE),
        "in_preferences": MODULE in bpy.context.preferences.addons,
        "still_registered": sorted(cls.__name__ for cls in classes if cls.is_registered),
        "modules": loaded_modules(),
        "handlers": registered_handlers(),
    }
    print("PROBE " + json.dumps(report))


if __name__ == "__main__":
    main(*sys.argv[1:])
