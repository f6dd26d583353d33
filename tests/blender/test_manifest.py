"""blender_manifest.toml as Blender's own extension tools judge it."""

from bl_pkg import bl_extension_cli
from bl_pkg.cli import blender_ext

from conftest import MANIFEST, SOURCE

PLATFORMS = {"linux-x64", "linux-arm64", "macos-arm64", "macos-x64", "windows-x64", "windows-arm64"}
# Blender 4.2-5.0 run Python 3.11; 5.1 and later run Python 3.13.
PYTHONS = {(3, 11), (3, 13)}


def validate(path):
    """What `blender --command extension validate PATH` runs, tag list included."""
    return bl_extension_cli.cli_extension_handler(["validate", str(path)])


def test_blender_validates_the_manifest(capfd):
    assert validate(SOURCE) == 0
    assert "Success" in capfd.readouterr().out


def test_validator_rejects_a_broken_manifest(tmp_path):
    text = (SOURCE / "blender_manifest.toml").read_text()
    assert 'tags = ["Modeling", "Mesh"]' in text
    (tmp_path / "blender_manifest.toml").write_text(text.replace('"Mesh"', '"Not A Blender Tag"'))
    (tmp_path / "__init__.py").write_text("")
    assert validate(tmp_path) != 0


def test_minimum_blender_is_4_2():
    assert MANIFEST["blender_version_min"] == "4.2.0"


def test_wheels_cover_every_platform_and_python():
    assert set(MANIFEST["platforms"]) == PLATFORMS
    covered = set()
    for wheel in MANIFEST["wheels"]:
        python_tag, _abi, platform_tag = wheel[:-len(".whl")].split("-")[-3:]
        # The last of a compound tag (manylinux_2_27_x86_64.manylinux_2_28_x86_64) names the same machine.
        platforms = blender_ext.blender_platforms_from_wheel_platform(platform_tag.split(".")[-1])
        pythons = blender_ext.python_versions_from_wheel_python_tag(python_tag)
        covered |= {(p, v) for p in platforms for v in pythons}
    assert covered == {(p, v) for p in PLATFORMS for v in PYTHONS}
