"""The print checks run where scipy is missing, as in Blender, which bundles
numpy but not scipy: in a Python whose ``import scipy`` fails they give the
same report as in one that has it."""

import ast
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

CHECK = """
import json, sys
{block}
sys.path.insert(0, {root!r})
from tests.core.print_shapes import box, join, tube
from blender_manifold_addon.core.printer import PrinterSettings
from blender_manifold_addon.core.printing import check_print
# a tube (a bore) beside two plates 0.3 mm apart (a gap), standing as it can
v, t = join(tube(inner=2, outer=3.5, n=12), box((10, 0, 0), (20, 10, 2)),
            box((12, 1, 2.3), (22, 11, 4)))
posed, report = check_print(v, t, PrinterSettings(min_bore=6), pose="auto")
print(json.dumps({{"print": report.as_dict(), "posed": posed.round(9).tolist(),
                  "scipy": "scipy" in sys.modules}}))
"""

BLOCK = """
import importlib.abc
class NoScipy(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == "scipy" or name.startswith("scipy."):
            raise ImportError(f"no module named {name!r} (blocked: Blender has no scipy)")
sys.meta_path.insert(0, NoScipy())
try:
    import scipy  # noqa: F401
    raise SystemExit("scipy was not blocked")
except ImportError:
    pass
"""


def run(block):
    done = subprocess.run([sys.executable, "-c", CHECK.format(block=block, root=str(ROOT))],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_print_checks_without_scipy_match_those_with_it():
    without, with_ = run(BLOCK), run("import scipy.spatial")
    assert not without.pop("scipy") and with_.pop("scipy")
    assert without == with_
    report = without["print"]
    assert report["min_gap_mm"] == pytest.approx(0.3, abs=1e-9)
    assert report["min_bore_mm"] == pytest.approx(4 * math.cos(math.pi / 12), abs=1e-9)
    assert {f["check"] for f in report["findings"]} >= {"gap", "bore"}


def test_no_module_of_the_add_on_imports_scipy():
    for path in sorted((ROOT / "blender_manifold_addon").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            assert not [n for n in names if n.split(".")[0] == "scipy"], path
