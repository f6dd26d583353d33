"""Integration harness: a real headless Blender (the bpy module) with the add-on set up the
way Blender sets up an extension.

Before bpy is imported, BLENDER_USER_RESOURCES points at a fresh temporary folder, so no
test reads or writes a real user's Blender settings. The source package is linked into
that folder's "user_default" extension repository and enabled with Blender's own
addon_enable operator, which imports it as bl_ext.user_default.blender_manifold_addon.

Every test fails if anything it ran printed a Python traceback or a handler error
(``no_errors_printed``).
"""

import atexit
import os
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import pytest

if "bpy" in sys.modules:
    raise RuntimeError("bpy was imported before tests/blender/conftest.py could give it a fresh user folder")

USER_RESOURCES = Path(tempfile.mkdtemp(prefix="manifold-blender-user-"))
# Registered before bpy is imported, so it runs after anything bpy does at exit.
atexit.register(shutil.rmtree, USER_RESOURCES, ignore_errors=True)
for _name in [n for n in os.environ if n.startswith("BLENDER_USER_")]:
    del os.environ[_name]
os.environ["BLENDER_USER_RESOURCES"] = str(USER_RESOURCES)

# Bytecode cached for the run, outside the source tree, in this process and in every
# subprocess it starts (the batch, the install probe). Blender unloads an extension's
# modules when it is disabled, and the ``addon`` fixture enables the add-on for every
# test: without a cache (PYTHONDONTWRITEBYTECODE) each enable compiled the whole
# package again, most of the time of a short test. Only the speed changes.
PYCACHE = Path(tempfile.mkdtemp(prefix="manifold-pycache-"))
atexit.register(shutil.rmtree, PYCACHE, ignore_errors=True)
sys.pycache_prefix, sys.dont_write_bytecode = str(PYCACHE), False
os.environ["PYTHONPYCACHEPREFIX"] = str(PYCACHE)
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)

import bpy  # noqa: E402
import addon_utils  # noqa: E402  (Blender's own; importable once bpy is)

from addon_state import MODULE, PACKAGE, repository_directory  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / PACKAGE
with open(SOURCE / "blender_manifest.toml", "rb") as _fh:
    MANIFEST = tomllib.load(_fh)


def enable_addon():
    """Enable through Blender's operator (as the Preferences checkbox does); return the module."""
    assert bpy.ops.preferences.addon_enable(module=MODULE) == {"FINISHED"}
    return sys.modules[MODULE]


def disable_addon():
    assert bpy.ops.preferences.addon_disable(module=MODULE) == {"FINISHED"}


@pytest.fixture(scope="session")
def extension_link():
    """The source package, linked into the temporary user_default repository."""
    link = Path(repository_directory()) / PACKAGE
    link.parent.mkdir(parents=True, exist_ok=True)
    link.symlink_to(SOURCE, target_is_directory=True)
    yield link
    link.unlink()


@pytest.fixture
def addon(extension_link):
    """The enabled add-on module; disabled again after the test, so each test starts from
    the default preferences."""
    module = enable_addon()
    yield module
    if addon_utils.check(MODULE)[1]:
        disable_addon()


@pytest.fixture
def prefs(addon):
    return bpy.context.preferences.addons[MODULE].preferences


@pytest.fixture
def empty_scene(addon):
    """A new empty file, as File → New would give, with the add-on still enabled."""
    assert bpy.ops.wm.read_homefile(use_empty=True) == {"FINISHED"}
    return bpy.context.scene




@pytest.fixture(scope="session")
def level_one_stl(tmp_path_factory):
    """name → the STL (millimetres) of that example as the batch builds it at level 1,
    built once per run: the symmetry and print-pose tests measure the same solid.
    Read only (its mode says so), so no test can change what another one reads."""
    out, built = tmp_path_factory.mktemp("level-one"), {}

    def stl(name):
        if name not in built:
            path = out / f"{name}.stl"
            # a wall thinner than asked at level 1 is no matter to what they measure
            run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", name,
                                  "--levels", "1", "--stl", str(path), "--quiet", "--allow-invalid"],
                                 cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                                 capture_output=True, text=True)
            assert run.returncode == 0, run.stderr
            path.chmod(0o444)
            built[name] = path
        return built[name]
    return stl


#: what Blender or Python print when code raised where nobody could catch it
ERROR_MARKS = ("Traceback (most recent call last)", "Error in bpy.app.handlers")


class PrintedErrors:
    """What the test printed to standard error so far, read through ``capfd``:
    Blender prints "Error in bpy.app.handlers..." from C, straight to file
    descriptor 2, so capturing ``sys.stderr`` alone would miss it."""

    def __init__(self, capfd):
        self.capfd, self.text = capfd, ""

    def found(self):
        """The error marks printed so far."""
        out, err = self.capfd.readouterr()
        sys.stdout.write(out)  # back into the capture, for pytest's report
        self.text += err
        return [mark for mark in ERROR_MARKS if mark in self.text]

    def forget(self):
        """Drop what was printed so far (a test that printed an error on purpose)."""
        self.found()
        self.text = ""


@pytest.fixture(autouse=True)
def no_errors_printed(capfd):
    """Fail the test if its process printed a traceback or handler error."""
    printed = PrintedErrors(capfd)
    yield printed
    found = printed.found()
    sys.stderr.write(printed.text)
    if found:
        pytest.fail(f"the test printed {' and '.join(map(repr, found))}:\n{printed.text}",
                    pytrace=False)


# ---------------------------------------------------------------- the end of the run

#: Two Blenders' bpy modules do not end a long pytest run on their own, every test
#: passed: 4.2's, where hypothesis ran while the add-on was enabled, often segfaults
#: (exit 139): its exit stops freeing Blender's own interface classes part-way, and the
#: C++ destructors of its space types free the rest after Python has ended
#: (``bpy_class_free`` in ``~SpaceType``; in probe runs neither hypothesis without the
#: add-on nor the add-on without hypothesis did it, both together half the time); 4.5's
#: hangs in the destructor of a global state whose "delayed close" thread still waits on
#: it. The full runs on 5.2 and 5.3 exit cleanly. The add-on's own exits are tested
#: where a user meets them, in subprocesses that must exit 0 (the batch, the install
#: probe), so on those two this process ends with pytest's status once pytest has
#: written its report.
EXITS_BEFORE_BLENDER = bpy.app.version[:2] in {(4, 2), (4, 5)}
EXIT_STATUS = pytest.StashKey[int]()


def pytest_sessionfinish(session, exitstatus):
    session.config.stash[EXIT_STATUS] = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    if EXITS_BEFORE_BLENDER and EXIT_STATUS in config.stash:
        sys.stdout.flush()
        sys.stderr.flush()
        for folder in (USER_RESOURCES, PYCACHE):  # atexit does not run
            shutil.rmtree(folder, ignore_errors=True)
        os._exit(config.stash[EXIT_STATUS])
