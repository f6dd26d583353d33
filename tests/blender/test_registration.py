"""The add-on as Blender holds it once enabled from an extension repository."""

from pathlib import Path

import addon_utils
import bpy
import pytest

from addon_state import MODULE, loaded_modules, registered_classes, registered_handlers
from conftest import USER_RESOURCES, disable_addon, enable_addon


def test_enabled_as_an_extension_module(addon):
    assert addon.__name__ == MODULE
    assert addon_utils.check(MODULE) == (True, True)
    assert MODULE in bpy.context.preferences.addons
    # Imported from the repository folder, not from the source tree on sys.path.
    assert Path(addon.__file__).is_relative_to(USER_RESOURCES)


def test_preferences_defaults(prefs):
    assert type(prefs).bl_idname == MODULE
    assert prefs.thickness_mm == 2.0
    assert prefs.subdivision_levels == 3
    assert prefs.live_rebuild is True


def test_preferences_class_is_registered(addon):
    names = {cls.__name__ for cls in registered_classes()}
    assert "ManifoldPreferences" in names


def test_disable_leaves_nothing_behind(extension_link):
    enable_addon()
    classes = registered_classes()
    assert classes and loaded_modules() and registered_handlers()

    disable_addon()

    assert addon_utils.check(MODULE) == (False, False)
    assert MODULE not in bpy.context.preferences.addons
    assert [cls for cls in classes if cls.is_registered] == []
    assert loaded_modules() == []
    assert registered_handlers() == []


def test_enable_after_disable_imports_afresh(extension_link):
    first = enable_addon()
    disable_addon()
    second = enable_addon()
    try:
        assert second is not first
        assert bpy.context.preferences.addons[MODULE].preferences.thickness_mm == 2.0
    finally:
        disable_addon()


def test_empty_scene_keeps_the_addon(empty_scene):
    assert len(empty_scene.objects) == 0
    assert addon_utils.check(MODULE) == (True, True)


@pytest.mark.parametrize("menu", ["VIEW3D_MT_add", "TOPBAR_MT_file_export"])
def test_menu_entry_comes_and_goes(extension_link, menu):
    def ours():
        return [f for f in getattr(bpy.types, menu)._dyn_ui_initialize()
                if getattr(f, "__module__", "").startswith(MODULE)]

    enable_addon()
    assert len(ours()) == 1
    disable_addon()
    assert ours() == []
