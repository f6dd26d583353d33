"""Task runner for a fresh machine that has Python 3.11 and nothing else (stdlib only).

    python3.11 dev.py test      set up both venvs, build the zips, run every test
    python3.11 dev.py example   set up .venv, build the example sculptures and samples into out/
    python3.11 dev.py gallery   set up .venv, rebuild the examples' pictures and the README gallery
    python3.11 dev.py build     set up .venv, build the extension zips into dist/
    python3.11 dev.py docs      set up .venv, render the pictures in docs/
    python3.11 dev.py setup     set up both venvs only

.venv holds bpy 5.0.1 (Blender 5.0 as a module) and the test tools; .venv-blender42 holds
bpy 4.2 LTS for a second run of the integration tests. A venv is reinstalled only when its
requirements file changes (a hash stamp inside it says what it holds).
"""

import argparse
import hashlib
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ElementTree
from pathlib import Path

ROOT = Path(__file__).resolve().parent
MAIN = (ROOT / ".venv", ROOT / "requirements-dev.txt")
LTS = (ROOT / ".venv-blender42", ROOT / "requirements-blender42.txt")
DIST = ROOT / "dist"
EXAMPLES = ROOT / "examples"
OUT = ROOT / "out"


def step(message):
    print(f"==> {message}", flush=True)


def run(*command, **kwargs):
    subprocess.run([str(c) for c in command], check=True, **kwargs)


def venv_python(venv):
    return venv / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def ensure_venv(venv, requirements):
    """The venv's Python, after installing the requirements if they changed since last time."""
    python = venv_python(venv)
    stamp = venv / "requirements.sha256"
    digest = hashlib.sha256(requirements.read_bytes()).hexdigest()
    if python.exists() and stamp.exists() and stamp.read_text() == digest:
        step(f"{venv.name} is up to date with {requirements.name}")
        return python
    if not python.exists():
        step(f"creating {venv.name}")
        run(sys.executable, "-m", "venv", venv)
    step(f"installing {requirements.name} into {venv.name} (bpy is large: a few minutes the first time)")
    run(python, "-m", "pip", "install", "--disable-pip-version-check", "--progress-bar", "off",
        "-r", requirements)
    stamp.write_text(digest)
    return python


def build(python):
    step(f"building the extension zips into {DIST.relative_to(ROOT)}/")
    run(python, ROOT / "scripts" / "build_extension.py", "--output-dir", DIST, cwd=ROOT)


def pytest_run(python, args, env, report):
    """Run pytest; return (passed, failed, skipped) as its JUnit report counts them."""
    code = subprocess.run([str(python), "-m", "pytest", *args, f"--junitxml={report}"], cwd=ROOT, env=env).returncode
    if not report.exists():
        print(f"pytest exited with {code} and wrote no report", flush=True)
        return 0, 1, 0
    suites = ElementTree.parse(report).getroot().iter("testsuite")
    tests = failed = skipped = 0
    for suite in suites:
        tests += int(suite.get("tests", 0))
        failed += int(suite.get("failures", 0)) + int(suite.get("errors", 0))
        skipped += int(suite.get("skipped", 0))
    passed = tests - failed - skipped
    if code != 0 and failed == 0:
        # Exit 5 is "no tests collected"; any other non-zero exit is a failure too.
        print(f"pytest exited with {code}: counted as a failure", flush=True)
        failed = 1
    elif passed == 0 and failed == 0:
        print("no test ran: counted as a failure", flush=True)
        failed = 1
    return passed, failed, skipped


def cmd_setup(_args):
    ensure_venv(*MAIN)
    ensure_venv(*LTS)


def cmd_build(_args):
    build(ensure_venv(*MAIN))


def cmd_test(_args):
    main, lts = ensure_venv(*MAIN), ensure_venv(*LTS)
    build(main)
    # The install tests install these very zips, on both Blender versions.
    env = os.environ | {"MANIFOLD_DIST": str(DIST)}
    runs = [
        ("core and package tests (no Blender needed)", main, ["tests", "--ignore=tests/blender"]),
        ("integration tests on Blender 5.0", main, ["tests/blender"]),
        ("integration tests on Blender 4.2 LTS", lts, ["tests/blender"]),
    ]
    totals = [0, 0, 0]
    with tempfile.TemporaryDirectory() as reports:
        for index, (title, python, args) in enumerate(runs):
            step(title)
            counts = pytest_run(python, args, env, Path(reports) / f"run{index}.xml")
            totals = [t + c for t, c in zip(totals, counts)]
    passed, failed, skipped = totals
    print(f"total: {passed} passed, {failed} failed, {skipped} skipped", flush=True)
    sys.exit(1 if failed else 0)


def sculpture_examples():
    """The example sculpture names (the package imports without bpy)."""
    sys.path.insert(0, str(ROOT))
    from blender_manifold_addon import examples
    return examples.available()


def cmd_example(args):
    python = ensure_venv(*MAIN)
    known = sculpture_examples()
    samples = {p.stem: p for p in EXAMPLES.glob("*.obj")}
    names = args.names or sorted(samples) + known
    unknown = [n for n in names if n not in samples and n not in known]
    if unknown:
        sys.exit(f"unknown examples {', '.join(unknown)}; known: {', '.join(sorted(samples) + known)}")
    OUT.mkdir(exist_ok=True)
    out = OUT.relative_to(ROOT)
    for name in names:
        step(f"building {name} into {out}/{name}.stl")
        if name in samples:
            run(python, "-m", "blender_manifold_addon.core", samples[name].relative_to(ROOT), "--levels", 3,
                "--thickness", 2, "--stl", f"{out}/{name}.stl", "--json", cwd=ROOT)
        else:
            run(python, "-m", "blender_manifold_addon.batch", name, "--stl", f"{out}/{name}.stl", "--json",
                cwd=ROOT)


def cmd_gallery(args):
    python = ensure_venv(*MAIN)
    step("building every example sculpture into docs/gallery/ and the README gallery")
    run(python, ROOT / "scripts" / "gallery.py", *args.names, cwd=ROOT)


def cmd_docs(_args):
    python = ensure_venv(*MAIN)
    step("rendering the feature palette into docs/")
    run(python, ROOT / "scripts" / "render_docs.py", cwd=ROOT)


def main():
    if sys.version_info[:2] != (3, 11):
        sys.exit(f"run dev.py with Python 3.11 (the bpy wheels are built for it), not {sys.version.split()[0]}")
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("test", help="set up both venvs, build the zips, run every test").set_defaults(fn=cmd_test)
    example = commands.add_parser("example", help="build the sample sculptures into out/")
    example.add_argument("names", nargs="*", help="example sculptures (see batch --list-examples) or samples in "
                         "examples/ without .obj (default: all)")
    example.set_defaults(fn=cmd_example)
    commands.add_parser("build", help="build the extension zips into dist/").set_defaults(fn=cmd_build)
    commands.add_parser("setup", help="set up both venvs only").set_defaults(fn=cmd_setup)
    commands.add_parser("docs", help="render the pictures in docs/").set_defaults(fn=cmd_docs)
    gallery = commands.add_parser("gallery", help="rebuild the example pictures and the README gallery")
    gallery.add_argument("names", nargs="*", help="examples to rebuild (default: all)")
    gallery.set_defaults(fn=cmd_gallery)
    args = parser.parse_args()
    try:
        args.fn(args)
    except subprocess.CalledProcessError as error:
        sys.exit(f"failed ({error.returncode}): {' '.join(error.cmd)}")


if __name__ == "__main__":
    main()
