"""Surgery on a connecting sheet (assembly.surgery): the topology the preview
predicts from the faces is the built solid's, for generated sheets."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.assembly import surgery
from blender_manifold_addon.assembly.combine import Anchors
from blender_manifold_addon.assembly.preview import compare
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build


def sheet(nx, ny, wave=0.0, flip=()):
    """An nx × ny grid of unit quads (face j*nx+i at column i, row j), its
    faces in ``flip`` wound the other way, its anchors all free."""
    m = nx + 1
    xy = np.array([(i, j, wave * np.sin(i + 2 * j)) for j in range(ny + 1) for i in range(m)],
                  dtype=float)
    faces = [[j * m + i, j * m + i + 1, (j + 1) * m + i + 1, (j + 1) * m + i]
             for j in range(ny) for i in range(nx)]
    faces = [f[::-1] if k in flip else f for k, f in enumerate(faces)]
    n = len(xy)
    return PolyMesh.from_faces(xy, faces), Anchors.free(n)


def built(mesh):
    """(b, s, χ, genus) the build reports, and (shells, their genus) of its solid."""
    r = build(mesh, levels=1, thickness=0.05, intersections=False).as_dict()
    shells = sum(len(c["genus"]) for c in r["solid"]["shells"])
    return (r["borders"], r["sides"], r["euler"], r["genus"]), (shells, r["solid"]["genus"])


def predicted_and_built(s, cut):
    after = surgery.cut_sheet(s, cut)
    change = compare(s[0], after[0])
    assert built(after[0]) == (tuple(change.after[1:5]), change.after.solid)
    return change


def test_punch_hole_opens_a_rim():
    s = sheet(3, 3)
    change = predicted_and_built(s, surgery.hole(s[0], [4]))
    assert (change.before.borders, change.after.borders) == (1, 2)
    assert change.words() == ["opens a new rim"]


def test_funnel_ends_in_a_rim_and_a_bulb_keeps_the_topology():
    s = sheet(3, 3)
    funnel = surgery.funnel(s[0], [4], length=2.0)
    assert len(funnel.faces) == 4 * 2  # two rows of rim-long quads
    assert predicted_and_built(s, funnel).words() == ["opens a new rim"]
    assert predicted_and_built(s, surgery.bulb(s[0], [4], side=-1)).words() == \
        ["keeps the topology"]


def test_a_handle_on_one_side_adds_a_handle_from_both_sides_makes_dycks_loop():
    s = sheet(5, 3, flip={3, 8})  # the winding does not decide the sides: the sheet's does
    same = predicted_and_built(s, surgery.handle(s[0], [6, 8], 1, 1))
    assert same.words() == ["adds a handle"]
    assert same.after[1:5] == (1, 2, -1, 1)
    opposite = predicted_and_built(s, surgery.handle(s[0], [6, 8], 1, -1))
    assert opposite.words() == ["makes the surface single-sided"]
    assert opposite.after[1:5] == (1, 1, -1, 2)


@pytest.mark.parametrize("selected, why", [
    ([], "Select faces"),
    ([0], "reach the connector's border"),
    ([6, 7], "touch"),
    ([6], "joins two patches"),
    ([6, 7, 8, 11, 13, 16, 17, 18], "not a disk"),
])
def test_refusals_say_why(selected, why):
    s = sheet(5, 5)
    do = surgery.handle if why in ("touch", "joins two patches") else surgery.hole
    if why == "touch":
        selected = [6, 12]  # corner to corner
    with pytest.raises(surgery.SurgeryError, match=why):
        do(s[0], selected)


def test_rims_of_different_lengths_are_refused_with_their_counts():
    s = sheet(7, 4)
    with pytest.raises(surgery.SurgeryError, match="4 and 6 vertices"):
        surgery.handle(s[0], [8, 11, 12], 1, 1)


@st.composite
def sheets_and_surgery(draw):
    nx, ny = draw(st.integers(5, 7)), draw(st.integers(3, 5))
    flip = set(draw(st.lists(st.integers(0, nx * ny - 1), max_size=4)))
    s = sheet(nx, ny, wave=draw(st.sampled_from([0.0, 0.2])), flip=flip)
    inner = [j * nx + i for j in range(1, ny - 1) for i in range(1, nx - 1)]
    kind = draw(st.sampled_from(["hole", "funnel", "bulb", "handle"]))
    if kind == "handle":
        a = draw(st.sampled_from(inner))
        far = [f for f in inner if abs(f % nx - a % nx) > 1 or abs(f // nx - a // nx) > 1]
        if not far:
            return s, surgery.hole(s[0], [a])
        b = draw(st.sampled_from(far))
        return s, surgery.handle(s[0], [a, b], draw(st.sampled_from([1, -1])),
                                 draw(st.sampled_from([1, -1])))
    f = draw(st.sampled_from(inner))
    side = draw(st.sampled_from([1, -1]))
    return s, {"hole": lambda: surgery.hole(s[0], [f]),
               "funnel": lambda: surgery.funnel(s[0], [f], side, length=1.5),
               "bulb": lambda: surgery.bulb(s[0], [f], side)}[kind]()


@settings(max_examples=20, deadline=None)
@given(sheets_and_surgery())
def test_predicted_topology_is_the_built_solids(case):
    """For every operation on generated sheets (any winding): the preview's
    (b, s, χ, genus) is the build's, and the solid is one shell of genus
    1 − χ."""
    s, cut = case
    change = predicted_and_built(s, cut)
    assert change.after.solid == (1, 1 - change.after.euler)


def test_a_rim_along_anchored_vertices_is_joined_to_a_feature():
    """A connector border edge between two anchored vertices is a port edge,
    a feature's face on its other side: a patch may reach it."""
    s = sheet(3, 3)
    anchored = np.zeros(s[0].n_vertices, bool)
    anchored[:4] = True  # the bottom row, on a port
    with pytest.raises(surgery.SurgeryError, match="border"):
        surgery.hole(s[0], [1])
    cut = surgery.hole(s[0], [1], anchored=anchored)
    assert len(cut.faces) == 4 and list(cut.remove) == [1]


def tunnel(around=8, along=5, radius=1.5):
    """An open cylinder of quads along z (face j*around+i), anchors free."""
    xyz = np.array([(radius * np.cos(2 * np.pi * i / around), radius * np.sin(2 * np.pi * i / around),
                     float(j)) for j in range(along + 1) for i in range(around)])
    faces = [[j * around + i, j * around + (i + 1) % around, (j + 1) * around + (i + 1) % around,
              (j + 1) * around + i] for j in range(along) for i in range(around)]
    n = len(xyz)
    return PolyMesh.from_faces(xyz, faces), Anchors.free(n)


@pytest.mark.parametrize("flip", [False, True])
def test_split_tunnel_joins_facing_patches_across_the_inside(flip):
    s = tunnel()
    if flip:  # wound the other way: the sides follow the patches, not the winding
        m = s[0]
        s = (PolyMesh.from_faces(m.vertices, [f[::-1] for f in m.faces()]), s[1])
    cut = surgery.split(s[0], [2 * 8 + 0, 2 * 8 + 4])
    change = predicted_and_built(s, cut)
    assert change.words() == ["adds a handle"]
    # the new tube stays inside the tunnel
    assert np.linalg.norm(cut.points[:, :2], axis=1).max() < 1.5
