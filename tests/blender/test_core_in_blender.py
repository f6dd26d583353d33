"""The geometry core inside Blender's Python, imported through the extension module as a
headless `blender -b --python-expr` build does (README, Headless builds)."""

import importlib

from conftest import ROOT


def test_core_cli_builds_a_solid_from_the_extension_module(addon, tmp_path):
    cli = importlib.import_module(f"{addon.__name__}.core.cli")
    stl = tmp_path / "band.stl"
    status = cli.main([str(ROOT / "examples" / "trefoil_band.obj"), "--levels", "1", "--stl", str(stl), "--quiet"])
    assert status == 0
    # Binary STL: an 80-byte header, a count, then 50 bytes per triangle.
    assert stl.stat().st_size > 84 + 50
