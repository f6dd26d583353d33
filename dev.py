"""Task runner for a fresh machine that has Python 3.11 and 3.13 and nothing else (stdlib only).

    python3.11 dev.py test      set up every venv, build the zips, run every test
    python3.11 dev.py example   set up .venv, build the example sculptures and samples into out/
    python3.11 dev.py gallery   set up .venv, rebuild the examples' pictures and the README gallery
    python3.11 dev.py build     set up .venv, build the extension zips into dist/
    python3.11 dev.py docs      set up .venv, render the pictures in docs/
    python3.11 dev.py setup     set up every venv only

.venv holds bpy 5.0.1 (Blender 5.0 as a module) and the test tools; it builds, renders and
runs the examples. The test matrix adds one venv per further Blender (``BLENDERS``): 4.2 LTS,
4.5 LTS (Python 3.11), 5.2 LTS and 5.3 (Python 3.13, numpy 2). A venv is reinstalled only
when its requirements file changes (a hash stamp inside it says what it holds).
"""

import argparse
import glob
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
import xml.etree.ElementTree as ElementTree
from pathlib import Path

ROOT = Path(__file__).resolve().parent
# Blender version: (venv, requirements, Python it runs on). The first is the development venv.
BLENDERS = {
    "5.0": (ROOT / ".venv", ROOT / "requirements-dev.txt", "3.11"),
    "4.2 LTS": (ROOT / ".venv-blender42", ROOT / "requirements-blender42.txt", "3.11"),
    "4.5 LTS": (ROOT / ".venv-blender45", ROOT / "requirements-blender45.txt", "3.11"),
    "5.2 LTS": (ROOT / ".venv-blender52", ROOT / "requirements-blender52.txt", "3.13"),
    "5.3": (ROOT / ".venv-blender53", ROOT / "requirements-blender53.txt", "3.13"),
}
MAIN = BLENDERS["5.0"]
# On 5.0, between the full runs on 4.2, 4.5, 5.2 and 5.3: installing the zip, the
# compatibility layer, every feature kind built, a random artist's session, one example, and
# the sweep (Dask is in .venv only).
SMOKE = ["tests/blender/test_install.py", "tests/blender/test_registration.py",
         "tests/blender/test_node_inputs.py", "tests/blender/test_features.py",
         "tests/blender/test_session.py", "tests/blender/test_sweep.py",
         "tests/blender/test_examples.py::test_example_builds_a_valid_solid_with_the_topology_of_its_construction"
         "[dyck_ring_5]"]
DIST = ROOT / "dist"
EXAMPLES = ROOT / "examples"
OUT = ROOT / "out"


def step(message):
    print(f"==> {message}", flush=True)


def run(*command, **kwargs):
    subprocess.run([str(c) for c in command], check=True, **kwargs)


def venv_python(venv):
    return venv / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def interpreter(version):
    """A Python of that version to create a venv with: this one, one on PATH, or pyenv's."""
    if f"{sys.version_info.major}.{sys.version_info.minor}" == version:
        return sys.executable
    root = os.environ.get("PYENV_ROOT") or os.path.expanduser("~/.pyenv")
    found = sorted(glob.glob(os.path.join(root, "versions", f"{version}.*", "bin", f"python{version}")))
    found += [p for p in [shutil.which(f"python{version}")] if p]
    for candidate in found:
        check = subprocess.run([candidate, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                               capture_output=True, text=True)
        if check.stdout.strip() == version:
            return candidate
    sys.exit(f"Python {version} is needed for a test venv and was not found (on PATH or under {root})")


def ensure_venv(venv, requirements, version):
    """The venv's Python, after installing the requirements if they changed since last time."""
    python = venv_python(venv)
    stamp = venv / "requirements.sha256"
    digest = hashlib.sha256(requirements.read_bytes()).hexdigest()
    if python.exists() and stamp.exists() and stamp.read_text() == digest:
        step(f"{venv.name} is up to date with {requirements.name}")
        return python
    if not python.exists():
        step(f"creating {venv.name}")
        run(interpreter(version), "-m", "venv", venv)
    step(f"installing {requirements.name} into {venv.name} (bpy is large: a few minutes the first time)")
    run(python, "-m", "pip", "install", "--disable-pip-version-check", "--progress-bar", "off",
        "-r", requirements)
    stamp.write_text(digest)
    return python


def build(python):
    step(f"building the extension zips into {DIST.relative_to(ROOT)}/")
    run(python, ROOT / "scripts" / "build_extension.py", "--output-dir", DIST, cwd=ROOT)


def pytest_run(python, args, env, report):
    """Run pytest, its output into a log; return (log, (passed, failed, skipped), seconds),
    the counts as its JUnit report gives them."""
    start = time.monotonic()
    with tempfile.TemporaryFile("w+") as log:
        # the slowest tests listed in each run's log: where to look when CI grows
        command = [str(python), "-m", "pytest", *args, "--durations=15", f"--junitxml={report}"]
        code = subprocess.run(command, cwd=ROOT, env=env, stdout=log,
                              stderr=subprocess.STDOUT).returncode
        log.seek(0)
        text = log.read()
    seconds = time.monotonic() - start
    if not report.exists():
        return text + f"pytest exited with {code} and wrote no report\n", (0, 1, 0), seconds
    suites = ElementTree.parse(report).getroot().iter("testsuite")
    tests = failed = skipped = 0
    for suite in suites:
        tests += int(suite.get("tests", 0))
        failed += int(suite.get("failures", 0)) + int(suite.get("errors", 0))
        skipped += int(suite.get("skipped", 0))
    passed = tests - failed - skipped
    if code != 0 and failed == 0:
        # Exit 5 is "no tests collected"; any other non-zero exit is a failure too.
        text += f"pytest exited with {code}: counted as a failure\n"
        failed = 1
    elif passed == 0 and failed == 0:
        text += "no test ran: counted as a failure\n"
        failed = 1
    return text, (passed, failed, skipped), seconds


def cmd_setup(_args):
    for venv in BLENDERS.values():
        ensure_venv(*venv)


def cmd_build(_args):
    build(ensure_venv(*MAIN))


def cmd_test(args):
    python = {name: ensure_venv(*venv) for name, venv in BLENDERS.items()}
    build(python["5.0"])
    # The install tests install these very zips, on every Blender version.
    env = os.environ | {"MANIFOLD_DIST": str(DIST)}
    core = ["tests", "--ignore=tests/blender"]
    # longest first, so that the runs share the cores evenly
    runs = [
        *((f"integration tests on Blender {name}", python[name], ["tests/blender"])
          for name in ("4.2 LTS", "4.5 LTS", "5.2 LTS", "5.3")),
        ("install, feature, session and example tests on Blender 5.0", python["5.0"], SMOKE),
        ("core and package tests on numpy 1.26 (no Blender needed)", python["5.0"], core),
        ("core and package tests on Python 3.13 and numpy 2", python["5.3"], core),
    ]
    step(f"{len(runs)} pytest runs, {args.jobs} at a time; each one's output follows when it ends")
    totals = [0, 0, 0]
    with tempfile.TemporaryDirectory() as reports, ThreadPoolExecutor(args.jobs) as pool:
        pending = [pool.submit(pytest_run, python, run_args, env, Path(reports) / f"run{index}.xml")
                   for index, (_, python, run_args) in enumerate(runs)]
        for (title, *_), future in zip(runs, pending):
            log, counts, seconds = future.result()
            step(f"{title}: {counts[0]} passed, {counts[1]} failed, {counts[2]} skipped in {seconds:.0f} s")
            print(log, flush=True)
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
    step("writing the README's Layout from the tree")
    run(python, ROOT / "scripts" / "layout.py", cwd=ROOT)


def main():
    if sys.version_info[:2] != (3, 11):
        sys.exit(f"run dev.py with Python 3.11 (the bpy wheels are built for it), not {sys.version.split()[0]}")
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    test = commands.add_parser("test", help="set up every venv, build the zips, run every test")
    test.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                      help="pytest runs at a time (default: one per core)")
    test.set_defaults(fn=cmd_test)
    example = commands.add_parser("example", help="build the sample sculptures into out/")
    example.add_argument("names", nargs="*", help="example sculptures (see batch --list-examples) or samples in "
                         "examples/ without .obj (default: all)")
    example.set_defaults(fn=cmd_example)
    commands.add_parser("build", help="build the extension zips into dist/").set_defaults(fn=cmd_build)
    commands.add_parser("setup", help="set up every venv only").set_defaults(fn=cmd_setup)
    commands.add_parser("docs", help="render the pictures in docs/, write the README Layout").set_defaults(fn=cmd_docs)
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
