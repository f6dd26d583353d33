"""Each example's stated symmetry (``SYMMETRY``) holds on the built solid, and
is all it has: every element of the group maps the solid's vertices onto
themselves, and the rotations, mirrors and rotoreflections about the usual
axes that are not in the group do not. Solids are built by the batch at
level 1 (subdividing and thickening keep a symmetry of the control mesh;
validity is tested at the examples' own levels) and read back from the STL."""

import importlib

import numpy as np
import pytest
from scipy.spatial import cKDTree

from test_examples import batch, examples, read_stl

symmetry = importlib.import_module("blender_manifold_addon.assembly.symmetry")
groups = importlib.import_module("blender_manifold_addon.assembly.symmetry")

#: an element holds when no vertex lands farther than this from a vertex (of the solid's size)
HOLDS = 1e-5
#: an element is absent when some vertex lands at least this far from every vertex
ABSENT = 1e-3

AXES = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1),
        (0, 1, 1), (0, 1, -1), (1, 1, 1), (1, -1, 1), (-1, 1, 1), (-1, -1, 1)]


def candidates():
    """Rotations by 360°/k (k = 2..8), the rotoreflections with them, and the
    mirrors, about AXES; and the inversion."""
    out = [-np.eye(3)]
    for axis in AXES:
        out.append(groups.mirror(axis))
        for k in range(2, 9):
            turn = groups.rotation(axis, 2 * np.pi / k)
            out += [turn, groups.mirror(axis) @ turn]
    return out


def misfit(tree, points, g, size):
    """The farthest any of ``points`` moved by ``g`` lands from the solid's
    vertices, relative to its size."""
    return tree.query(points @ g.T)[0].max() / size


@pytest.fixture(scope="module")
def solids(tmp_path_factory):
    out = tmp_path_factory.mktemp("symmetry")
    cache = {}

    def solid(name):
        if name not in cache:
            stl = out / f"{name}.stl"
            run = batch(name, "--levels", 1, "--stl", stl, "--allow-invalid", "--quiet")
            assert run.returncode == 0, run.stderr
            cache[name] = read_stl(stl).vertices.astype(np.float64)
        return cache[name]
    return solid


@pytest.mark.parametrize("name", examples.available())
def test_stated_symmetry_holds_on_the_solid_and_is_all_it_has(name, solids):
    points = solids(name)
    size = float(np.ptp(points, axis=0).max())
    tree = cKDTree(points)
    group = symmetry.elements(examples.module(name).SYMMETRY)
    for g in group:
        assert misfit(tree, points, g, size) < HOLDS, (name, g.round(3))
    sample = points[::7]
    for g in candidates():
        if not any(np.allclose(g, e, atol=1e-9) for e in group):
            assert misfit(tree, sample, g, size) > ABSENT, (name, g.round(3))


def test_a_broken_symmetry_is_found():
    """Moving one vertex a little breaks a mirror the rest still has."""
    rng = np.random.default_rng(1)
    half = rng.uniform(0.1, 1.0, (500, 3))
    points = np.vstack([half, half * (-1, 1, 1)])
    g = symmetry.elements("Cs")[1]
    assert misfit(cKDTree(points), points, g, 2.0) < HOLDS
    points[0] += (0.01, 0.0, 0.0)
    assert misfit(cKDTree(points), points, g, 2.0) > ABSENT


def test_group_names_give_groups_of_their_order():
    orders = {"C1": 1, "Ci": 2, "Cs": 2, "C5": 5, "C3v": 6, "C2h": 4, "D3": 6, "T": 12,
              "Td": 24, "O": 24, "Oh": 48}
    assert {name: len(symmetry.elements(name)) for name in orders} == orders
    with pytest.raises(ValueError):
        symmetry.elements("Q7")
