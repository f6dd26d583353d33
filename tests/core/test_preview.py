"""The topology preview of a change of the control mesh (assembly.preview)."""

import numpy as np
from hypothesis import given, settings

from blender_manifold_addon.assembly.preview import compare, shape
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build

from . import strategies


def grid(n=3, shift=(0.0, 0.0, 0.0)):
    """An n × n sheet of quads wound alike, vertex j*(n+1)+i at (i, j)."""
    m = n + 1
    xy = np.array([(i, j, 0.0) for j in range(m) for i in range(m)]) + shift
    faces = [[j * m + i, j * m + i + 1, (j + 1) * m + i + 1, (j + 1) * m + i]
             for j in range(n) for i in range(n)]
    return xy, faces


def mesh(xy, faces):
    return PolyMesh.from_faces(xy, faces)


def test_no_change_keeps_the_topology():
    m = mesh(*grid())
    change = compare(m, m)
    assert change.before == change.after == shape(m)
    assert change.words() == ["keeps the topology"]
    assert shape(m)[:5] == (1, 1, 2, 1, 0) and shape(m).solid == (1, 0)


def test_punching_a_face_opens_a_rim():
    xy, faces = grid()
    change = compare(mesh(xy, faces), mesh(xy, faces[:4] + faces[5:]))
    assert (change.after.borders, change.after.euler) == (2, 0)
    assert change.words() == ["opens a new rim"]
    assert change.line().startswith("b 1 → 2, s 2 → 2, χ 1 → 0, genus 0 → 0: ")


def test_a_band_on_one_rim_splits_it_or_makes_a_moebius_band():
    xy, faces = grid()
    # bottom edge 0→1 and top edge 13→12 are wound so; the band runs them back
    straight = compare(mesh(xy, faces), mesh(xy, faces + [[1, 0, 12, 13]]))
    assert straight.after[:5] == (1, 2, 2, 0, 0)
    assert straight.words() == ["splits a rim in two"]
    twisted = compare(mesh(xy, faces), mesh(xy, faces + [[1, 0, 13, 12]]))
    assert twisted.after[:5] == (1, 1, 1, 0, 1)
    assert twisted.words() == ["makes the surface single-sided", "reshapes a rim"]


def test_a_band_between_the_rims_of_an_annulus_adds_a_handle():
    xy, faces = grid()
    annulus = faces[:4] + faces[5:]
    # the outer edge 0→1 and the hole's edge 9→10 (of the face above it), run back
    change = compare(mesh(xy, annulus), mesh(xy, annulus + [[1, 0, 10, 9]]))
    assert change.after[:5] == (1, 1, 2, -1, 1)
    assert change.words() == ["adds a handle", "joins two rims into one"]
    assert change.after.solid == (1, 2)


def test_a_band_between_two_sheets_joins_them():
    xy, faces = grid()
    xy2, faces2 = grid(shift=(0.0, 0.0, 5.0))
    two = mesh(np.vstack([xy, xy2]), faces + [[v + 16 for v in f] for f in faces2])
    joined = mesh(two.vertices, two.faces() + [[1, 0, 16, 17]])
    change = compare(two, joined)
    assert change.before.components == 2 and change.after.components == 1
    assert change.words() == ["joins two pieces into one", "joins two rims into one"]


def test_a_face_on_an_inner_edge_is_no_manifold():
    xy, faces = grid()
    change = compare(mesh(xy, faces), mesh(xy, faces + [[5, 6, 3]]))
    assert change.after is None and "edge" in change.problem
    assert change.line().startswith("b 1, s 2, χ 1, genus 0; the change makes no 2-manifold")


def test_words_do_not_depend_on_winding_or_numbering():
    xy, faces = grid()
    after = faces + [[1, 0, 13, 12]]
    rng = np.random.default_rng(1)
    perm = rng.permutation(len(xy))
    renumber = [[int(perm[v]) for v in f[::-1]] for f in after]
    moved = np.empty_like(xy)
    moved[perm] = xy
    a = compare(mesh(xy, faces), mesh(xy, after))
    b = compare(mesh(xy, faces), mesh(moved, renumber))
    assert a.after == b.after and a.words() == b.words()


@settings(max_examples=25, deadline=None)
@given(strategies.any_surfaces())
def test_shape_is_the_built_solids_topology(surface):
    """The preview's figures are the build's, and its solid is what the
    thickened wall is (shell count and genera from its triangles)."""
    m = surface.mesh if hasattr(surface, "mesh") else surface
    s = shape(m)
    result = build(m, levels=0, thickness=0.05, intersections=False)
    top = result.as_dict()
    assert s[:5] == (top["components"], top["borders"], top["sides"], top["euler"],
                     top["genus"])
    report = top["solid"]
    shells = sum(len(c["genus"]) for c in report["shells"])
    assert (shells, report["genus"]) == s.solid
