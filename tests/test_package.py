"""The package as plain Python sees it: importable without Blender, pinned consistently."""

import ast
import importlib.util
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


def _script(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_readme_layout_is_the_tree():
    """Every module of the package is in the README's Layout with its docstring's first
    sentence (``python3.11 scripts/layout.py`` rewrites it after a move)."""
    layout = _script("layout")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert layout.current(readme) == layout.layout()


# The package root holds what Blender loads (__init__), the entry points a user runs or
# imports (batch, sweep, modeling) and the names every layer reads; the Blender layer's
# modules live in bl/, model/, services/, headless/, ui/ and operators/.
ROOT_MODULES = {"__init__", "batch", "sweep", "modeling", "names"}


def _imports(path):
    """The package's modules a module imports (absolute names), from its relative imports."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    rel = path.relative_to(ROOT).with_suffix("")
    here = list(rel.parts if rel.name == "__init__" else rel.parts[:-1])
    if here[-1:] == ["__init__"]:
        here = here[:-1]
    found = set()
    # what a module imports only for its annotations (under ``if TYPE_CHECKING:``) is no
    # import at run time
    typing_only = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
                   and getattr(node.test, "id", None) == "TYPE_CHECKING" for n in ast.walk(node)}
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.ImportFrom) and node.level:
            base = here[:len(here) - node.level + 1] + (node.module.split(".") if node.module else [])
            for alias in node.names:
                sub = base + [alias.name]
                is_module = (ROOT.joinpath(*sub).with_suffix(".py").exists()
                             or (ROOT.joinpath(*sub) / "__init__.py").exists())
                found.add(".".join(sub if is_module else base))
    return found


def _module_graph():
    graph = {}
    for path in (ROOT / "blender_manifold_addon").rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        graph[".".join(parts)] = _imports(path)
    return graph


def test_the_package_root_holds_only_entry_points():
    roots = {p.stem for p in (ROOT / "blender_manifold_addon").glob("*.py")}
    assert roots == ROOT_MODULES


def test_no_module_imports_itself_round_a_circle():
    """Imports go one way (the package's __init__ files aside, which only name their
    package): a circle would mean two modules that are one."""
    graph = {m: {d for d in deps if d in graph_keys and d != m}
             for graph_keys in [set(_module_graph())] for m, deps in _module_graph().items()}
    packages = {m for m in graph if (ROOT.joinpath(*m.split(".")) / "__init__.py").exists()}
    for m in graph:
        graph[m] -= packages
    state, path = {}, []

    def visit(m):
        state[m] = "open"
        path.append(m)
        for d in sorted(graph[m]):
            if state.get(d) == "open":
                raise AssertionError("import circle: " + " → ".join(path[path.index(d):] + [d]))
            if d not in state:
                visit(d)
        path.pop()
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m)


def test_the_core_and_the_model_import_nothing_above_them():
    """Data flows features → assembly → core → result: the core imports only itself (and
    the names), the model no service, interface or operator."""
    below = {"core": ("core", "names"),
             "assembly": ("core", "assembly", "generators", "names"),
             "generators": ("core", "generators", "names"),
             "model": ("core", "assembly", "generators", "bl", "model", "names")}
    for m, deps in _module_graph().items():
        room = m.split(".")[1] if "." in m else ""
        if room in below:
            allowed = tuple(f"blender_manifold_addon.{r}" for r in below[room])
            wrong = sorted(d for d in deps if d != "blender_manifold_addon" and not d.startswith(allowed))
            assert not wrong, f"{m} imports {wrong}"
