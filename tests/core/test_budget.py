"""Issue 12: a build's size and memory are known before it starts, and a
build over the budget is refused with the numbers."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from blender_manifold_addon.core import budget
from blender_manifold_addon.core.errors import MeshError
from blender_manifold_addon.core.io import write_obj
from blender_manifold_addon.core.pipeline import build

from . import surfaces

ROOT = Path(__file__).resolve().parents[2]

PEAK = """
import json, resource, sys
from blender_manifold_addon.core.io import read_obj
from blender_manifold_addon.core.pipeline import build
mesh = read_obj(sys.argv[1])
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
result = build(mesh, int(sys.argv[2]), None if sys.argv[3] == "-" else float(sys.argv[3]))
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"peak": (peak - before) * 1024, "faces": int(result.surface.he.n_faces)}))
"""


@pytest.mark.skipif(sys.platform != "linux", reason="ru_maxrss in kilobytes")
@pytest.mark.parametrize("thickness", ["-", "0.1"])
def test_the_estimate_bounds_the_peak_memory(tmp_path, thickness):
    torus = surfaces.torus(30, 15).mesh
    obj = tmp_path / "torus.obj"
    write_obj(obj, torus)
    run = subprocess.run([sys.executable, "-c", PEAK, str(obj), "4", thickness], cwd=ROOT,
                         capture_output=True, text=True, check=True)
    measured = json.loads(run.stdout)
    assert measured["faces"] == budget.surface_faces(torus, 4)
    assert measured["peak"] <= budget.needed(torus, 4, thickness != "-")


def test_a_build_over_the_budget_is_refused_with_its_numbers():
    torus = surfaces.torus(30, 15).mesh
    need = budget.needed(torus, 6, True)
    with pytest.raises(MeshError, match=f"{budget.surface_faces(torus, 6):,} faces"):
        build(torus, 6, 0.1, memory=int(need) - 1)
    with pytest.raises(MeshError, match="inf faces"):
        build(torus, 10 ** 30, None)


def test_the_command_line_limit(tmp_path):
    obj = tmp_path / "torus.obj"
    write_obj(obj, surfaces.torus(30, 15).mesh)
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.core", str(obj),
                          "--levels", "6", "--max-memory", "0.5", "--quiet"],
                         cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 2 and "limit given (0.5 GB)" in run.stderr, run.stderr
