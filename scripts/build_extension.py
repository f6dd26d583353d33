"""Build the installable extension zips into dist/, one per platform.

Fetches the manifold3d wheels that blender_manifest.toml lists (the manifest is the one
place they are named), then packs with Blender's own builder, the `blender_ext.py` that
ships inside the bpy module. Run it with a Python that has bpy installed:

    .venv/bin/python scripts/build_extension.py [--output-dir dist]
"""

import argparse
import importlib.util
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "blender_manifold_addon"


def blender_tools():
    """Paths of Blender's extension CLI and of the tag list Blender validates against,
    found in the installed bpy module without importing it."""
    spec = importlib.util.find_spec("bpy")
    if spec is None or spec.origin is None:
        sys.exit("bpy is not installed in this Python: run this with .venv/bin/python")
    found = sorted(Path(spec.origin).parent.glob("*/scripts/addons_core/bl_pkg/cli/blender_ext.py"))
    if not found:
        sys.exit(f"Blender's extension CLI not found under {Path(spec.origin).parent}")
    scripts = found[-1].parents[3]
    return found[-1], scripts / "modules" / "_bpy_internal" / "extensions" / "tags.py"


def manifest():
    with open(PACKAGE / "blender_manifest.toml", "rb") as fh:
        return tomllib.load(fh)


def pip_download_args(wheel_name):
    """pip arguments that fetch exactly this wheel: name-version-pytag-abi-platform.whl."""
    name, version, python_tag, abi, platforms = wheel_name[:-len(".whl")].split("-")
    args = ["--only-binary=:all:", "--no-deps", "--implementation", "cp",
            "--python-version", python_tag[2:], "--abi", abi]
    for platform in platforms.split("."):
        args += ["--platform", platform]
    return args + [f"{name}=={version}"]


def fetch_wheels(wheel_paths):
    """Download the listed wheels that are not already on disk."""
    for rel in wheel_paths:
        target = (PACKAGE / rel).resolve()
        if target.exists():
            continue
        print(f"fetching {target.name}", flush=True)
        target.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run([sys.executable, "-m", "pip", "download", "--quiet", "--dest", str(target.parent),
                        *pip_download_args(target.name)], check=True)
        if not target.exists():
            sys.exit(f"pip fetched a different file than the manifest lists: {target.name} is missing "
                     f"from {target.parent}")


def build(output_dir):
    blender_ext, tags = blender_tools()
    fetch_wheels(manifest().get("wheels", []))
    output_dir.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, str(blender_ext), "build", "--source-dir", str(PACKAGE),
                    "--output-dir", str(output_dir), "--valid-tags", str(tags), "--split-platforms"],
                   check=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output-dir", type=Path, default=ROOT / "dist")
    build(parser.parse_args().output_dir.resolve())


if __name__ == "__main__":
    main()
