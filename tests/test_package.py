"""The package as plain Python sees it: importable without Blender, pinned consistently."""

import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Prepended to the code the subprocess runs: from then on every Blender module fails to
# import, as in a plain Python where bpy was never installed.
BLOCK_BLENDER = """
import importlib.abc, sys
BLENDER_MODULES = {"bpy", "bpy_extras", "bmesh", "mathutils", "gpu", "gpu_extras", "blf", "bl_math",
                   "aud", "idprop", "imbuf", "freestyle", "addon_utils"}

class BlockBlender(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in BLENDER_MODULES:
            raise ImportError(f"{name} is blocked: this Python stands for one without Blender")
        return None

sys.meta_path.insert(0, BlockBlender())
"""


def run_without_blender(code, cwd):
    return subprocess.run([sys.executable, "-c", BLOCK_BLENDER + code], cwd=cwd, capture_output=True, text=True)


def test_package_and_every_core_module_import_without_bpy():
    run = run_without_blender(
        "import importlib, pkgutil\n"
        "import blender_manifold_addon, blender_manifold_addon.core as core\n"
        "for module in pkgutil.walk_packages(core.__path__, core.__name__ + '.'):\n"
        "    if not module.name.endswith('.__main__'):\n"
        "        importlib.import_module(module.name)\n"
        "assert 'bpy' not in sys.modules\n", cwd=ROOT)
    assert run.returncode == 0, run.stderr


def test_core_cli_starts_without_bpy():
    run = run_without_blender(
        "import runpy\n"
        "sys.argv = ['blender_manifold_addon.core', '--help']\n"
        "runpy.run_module('blender_manifold_addon.core', run_name='__main__')\n", cwd=ROOT)
    assert run.returncode == 0, run.stderr
    assert "usage:" in run.stdout


def test_the_blocker_catches_a_top_level_bpy_import(tmp_path):
    (tmp_path / "needs_blender").mkdir()
    (tmp_path / "needs_blender" / "__init__.py").write_text("import bpy\n")
    run = run_without_blender("import needs_blender\n", cwd=tmp_path)
    assert run.returncode != 0
    assert "bpy is blocked" in run.stderr


def pins(requirements):
    lines = (line.split("#")[0].strip() for line in (ROOT / requirements).read_text().splitlines())
    return dict(line.split("==") for line in lines if line)


#: what sweeps need, in the development venv only (tests/blender/test_sweep.py runs there)
SWEEP_ONLY = ("dask", "distributed", "pillow")


def test_every_blender_venv_pins_the_same_packages_but_bpy_and_numpy():
    """One venv per tested Blender; they differ only in bpy, and in numpy where bpy needs 2."""
    dev = pins("requirements-dev.txt")
    for sweep_only in SWEEP_ONLY:
        dev.pop(sweep_only)
    assert dev.pop("bpy") == "5.0.1"
    numpy1 = dev.pop("numpy")
    assert numpy1.startswith("1.")
    versions = {}
    for path in sorted(ROOT.glob("requirements-blender*.txt")):
        other = pins(path.name)
        versions[path.name] = other.pop("bpy")
        numpy = other.pop("numpy")
        assert numpy == numpy1 or numpy.startswith("2."), path.name
        assert other == dev, path.name
    assert sorted(v.rpartition(".")[0] for v in versions.values()) == ["4.2", "4.5", "5.2", "5.3"]


def test_bundled_wheels_are_the_pinned_manifold3d():
    with open(ROOT / "blender_manifold_addon" / "blender_manifest.toml", "rb") as fh:
        wheels = tomllib.load(fh)["wheels"]
    assert {Path(w).name.split("-")[1] for w in wheels} == {pins("requirements-dev.txt")["manifold3d"]}
