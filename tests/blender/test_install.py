"""The built zip, installed the way a user installs it (Install from Disk), in a fresh
user folder: Blender's own install operator, in a subprocess so the folder is set before
bpy is imported."""

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from bl_pkg import bl_extension_cli
from bl_pkg.cli import blender_ext

from conftest import MANIFEST, ROOT

PROBE = Path(__file__).with_name("install_probe.py")
THIS_PLATFORM = blender_ext.platform_from_this_system()


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    """The zips from scripts/build_extension.py: those dev.py built into MANIFOLD_DIST (the
    files a user gets), or else built here with this bpy's builder."""
    if os.environ.get("MANIFOLD_DIST"):
        return Path(os.environ["MANIFOLD_DIST"])
    out = tmp_path_factory.mktemp("dist")
    subprocess.run([sys.executable, str(ROOT / "scripts" / "build_extension.py"), "--output-dir", str(out)],
                   check=True)
    return out


def zip_for(dist, platform):
    path = dist / f"{MANIFEST['id']}-{MANIFEST['version']}-{platform.replace('-', '_')}.zip"
    assert path.exists(), f"{path.name} was not built"
    return path


@pytest.fixture(scope="module")
def probe(dist, tmp_path_factory):
    other = "windows-x64" if THIS_PLATFORM != "windows-x64" else "linux-x64"
    user = tmp_path_factory.mktemp("user")
    env = {k: v for k, v in os.environ.items() if not k.startswith("BLENDER_USER_")}
    env["BLENDER_USER_RESOURCES"] = str(user)
    run = subprocess.run([sys.executable, str(PROBE), str(zip_for(dist, THIS_PLATFORM)), str(zip_for(dist, other))],
                         env=env, cwd=PROBE.parent, capture_output=True, text=True)
    print(run.stdout, run.stderr)
    assert run.returncode == 0
    line = next(line for line in run.stdout.splitlines() if line.startswith("PROBE "))
    return json.loads(line[len("PROBE "):]) | {"user": str(user)}


def test_zip_holds_the_package_and_only_this_platforms_wheels(dist):
    with zipfile.ZipFile(zip_for(dist, THIS_PLATFORM)) as archive:
        names = archive.namelist()
    package = ROOT / "blender_manifold_addon"
    modules = {p.relative_to(package).as_posix() for p in package.rglob("*.py")
               if "__pycache__" not in p.parts}
    assert {"blender_manifest.toml"} | modules <= set(names)  # every module, in its room
    assert [n for n in names if "__pycache__" in n or n.endswith(".pyc") or Path(n).name.startswith("test")] == []
    expected = {w.removeprefix("./") for w in MANIFEST["wheels"]
                if blender_ext.blender_platform_compatible_with_wheel_platform_from_filepath(THIS_PLATFORM, w)}
    assert len(expected) == 2  # cp311 and cp313
    assert {n for n in names if n.endswith(".whl")} == expected


def test_zip_for_another_platform_is_refused(probe):
    assert probe["other_platform"]["installed"] is False
    assert probe["other_platform"]["enabled"] is False


def test_installs_and_enables_from_the_user_folder(probe):
    assert probe["result"] == ["FINISHED"]
    assert probe["check"] == [True, True]
    assert Path(probe["module_file"]).is_relative_to(probe["user"])


def test_installed_preferences_have_their_defaults(probe):
    assert probe["prefs"] == {"thickness_mm": 2.0, "subdivision_levels": 3, "live_rebuild": True}


def test_bundled_manifold3d_wheel_is_unpacked_for_this_python(probe):
    """Blender 4.2-5.0 take the cp311 wheel, 5.1 and later the cp313 one."""
    version = {Path(w).name.split("-")[1] for w in MANIFEST["wheels"]}.pop()
    assert f"manifold3d-{version}.dist-info" in probe["wheel_files"]
    tag = f"cpython-{sys.version_info.major}{sys.version_info.minor}"
    libraries = [n for n in probe["wheel_files"] if n.startswith("manifold3d.") and n.endswith((".so", ".pyd"))]
    assert len(libraries) == 1 and tag in libraries[0], libraries


def test_blender_validates_every_built_zip(dist, capfd):
    zips = sorted(dist.glob(f"{MANIFEST['id']}-{MANIFEST['version']}-*.zip"))
    assert len(zips) == len(MANIFEST["platforms"])
    for path in zips:
        assert bl_extension_cli.cli_extension_handler(["validate", str(path)]) == 0, path.name
    assert capfd.readouterr().out.count("Success") == len(zips)


def test_disable_leaves_nothing_registered(probe):
    assert "ManifoldPreferences" in probe["classes"]
    assert probe["handlers"]
    assert probe["after_disable"] == {"check": [False, False], "in_preferences": False,
                                      "still_registered": [], "modules": [], "handlers": []}
