"""Issue 12: a build's size and memory are known before it starts, and a
build over the budget is refused with the numbers."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from blender_manifold_addon.core import budget
from blender_manifold_addon.core.errors import MeshError
from blender_manifold_addon.core.io import write_obj
from blender_manifold_addon.core.mesh import PolyMesh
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


def sun(k, rings):
    """A flat disk: a centre of ``k`` triangles, then rings of ``k`` vertices
    joined by triangles (every ring vertex of valence 6): one high-valence
    fan among valence-6 vertices, and long thin triangles far out."""
    points = [[0.0, 0.0, 0.0]]
    for r in range(1, rings + 1):
        a = 2 * np.pi * (np.arange(k) + 0.5 * r) / k
        points += np.stack([r * np.cos(a), r * np.sin(a), 0 * a], 1).tolist()
    faces = [[0, 1 + i, 1 + (i + 1) % k] for i in range(k)]
    for r in range(1, rings):
        lo, hi = 1 + (r - 1) * k, 1 + r * k
        for i in range(k):
            j = (i + 1) % k
            faces += [[lo + i, hi + i, lo + j], [lo + j, hi + i, hi + j]]
    return PolyMesh.from_faces(np.array(points), faces)


def prisms(n, count):
    """``count`` prisms side by side, each two ``n``-gon caps and ``n`` quads."""
    points, faces = [], []
    a = 2 * np.pi * np.arange(n) / n
    for c in range(count):
        base = len(points)
        for z in (0.0, 1.0):
            points += np.stack([3 * c + np.cos(a), np.sin(a), z + 0 * a], 1).tolist()
        faces += [[base + i for i in reversed(range(n))], [base + n + i for i in range(n)]]
        faces += [[base + i, base + (i + 1) % n, base + n + (i + 1) % n, base + n + i]
                  for i in range(n)]
    return PolyMesh.from_faces(np.array(points), faces)


SOLID_PEAK = """
import json, resource, sys
from blender_manifold_addon.core import budget
from blender_manifold_addon.core.io import read_obj
from blender_manifold_addon.core.pipeline import build
mesh, levels = read_obj(sys.argv[1]), int(sys.argv[2])
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
result = build(mesh, levels, 0.05)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"peak": (peak - before) * 1024, "need": budget.needed(mesh, levels, True)
                  + budget.pair_bytes(result.solid.mesh)}))
"""


@pytest.mark.skipif(sys.platform != "linux", reason="ru_maxrss in kilobytes")
@pytest.mark.parametrize("shape, levels", [
    (sun(200, 8), 1), (sun(12, 20), 2), (sun(40, 10), 3), (prisms(150, 2), 0)],
    ids=["a fan of 200 at level 1", "thin triangles", "a fan of 40 at level 3",
         "150-gons at level 0"])
def test_the_estimate_bounds_the_peak_memory_of_adversarial_shapes(tmp_path, shape, levels):
    """A vertex of many triangles among valence-6 ones (the vertex-star
    tables, the self-intersection test's pairs around it), long thin
    triangles, n-gons at level 0 (their triangles): the peak of the build
    with every check, measured in a process of its own, within the estimate."""
    obj = tmp_path / "shape.obj"
    write_obj(obj, shape)
    run = subprocess.run([sys.executable, "-c", SOLID_PEAK, str(obj), str(levels)], cwd=ROOT,
                         capture_output=True, text=True, check=True)
    measured = json.loads(run.stdout)
    assert measured["peak"] <= measured["need"], measured


def test_the_pairs_around_a_vertex_are_counted_before_the_test():
    """A fan of 2,000 triangles: refused under a small budget, with the
    numbers, before the self-intersection test runs."""
    fan = sun(2000, 2)
    with pytest.raises(MeshError, match="2,000 triangles around one vertex"):
        build(fan, 0, 0.1, memory=int(0.5e9))
    assert budget.counted_faces(prisms(200, 1), 0) == 2 * 198 + 200 * 2
    assert build(fan, 0, 0.1, intersections=False, memory=int(0.5e9)).solid is not None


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


@pytest.mark.parametrize("limit", ["inf", "1e300"])
def test_a_limit_beyond_any_memory_is_no_bound(tmp_path, limit):
    obj = tmp_path / "torus.obj"
    write_obj(obj, surfaces.torus(8, 5).mesh)
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.core", str(obj),
                          "--levels", "1", "--thickness", "0.1", "--max-memory", limit,
                          "--print-checks", "--allow-invalid", "--quiet"],
                         cwd=ROOT, capture_output=True, text=True)
    # the thin test wall may fail a print check: the limit itself raises nothing
    assert run.returncode == 0 and "error" not in run.stderr.lower(), run.stderr
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.core", str(obj),
                          "--max-memory", "nan", "--quiet"], cwd=ROOT, capture_output=True,
                         text=True)
    assert run.returncode == 2 and run.stderr.startswith("error: --max-memory"), run.stderr
