"""The curved tube between two port loops (assembly/tube.py)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.assembly.symmetry import rotation
from blender_manifold_addon.assembly.tube import tube
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.core.validate import validate


def circle(n, centre, normal, radius=0.3, start=0.0):
    """n points round a circle about ``normal``, anticlockwise seen from its tip."""
    normal = np.asarray(normal, float) / np.linalg.norm(normal)
    u = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    t = start + 2 * np.pi * np.arange(n) / n
    return np.asarray(centre, float) + radius * (np.outer(np.cos(t), u) + np.outer(np.sin(t), v))


def mesh_of(loop_a, loop_b, t):
    return PolyMesh.from_faces(np.vstack([loop_a, loop_b[t.order], t.inner]), t.faces)


turns = st.floats(0.0, 2.6)
slots = st.integers(0, 11)


@settings(max_examples=40, deadline=None)
@given(turns, slots, st.booleans(), st.integers(6, 12))
def test_a_tube_is_an_annulus_of_quads_that_leaves_and_enters_along_the_ports(turn, shift,
                                                                               backwards, n):
    # a stub pointing along +x at the origin, another turned by `turn` about z
    out_a = np.array([1.0, 0.0, 0.0])
    out_b = -(rotation((0, 0, 1), turn) @ out_a)
    loop_a = circle(n, (0, 0, 0), out_a)
    loop_b = circle(n, 3 * rotation((0, 0, 1), turn / 2) @ out_a, out_b, start=0.4)
    loop_b = np.roll(loop_b[::-1] if backwards else loop_b, shift, axis=0)
    t = tube(loop_a, out_a, loop_b, out_b)
    mesh = mesh_of(loop_a, loop_b, t)
    he, _ = validate(mesh)
    top = classify(he).summary()
    assert (top["borders"], top["sides"], top["euler"], top["components"]) == (2, 2, 0, 1)
    assert set(np.diff(mesh.face_offsets)) == {4}
    # the first and last rows sit just off the loops, along the ways out
    rows = t.inner.reshape(-1, n, 3)
    lead = rows[0].mean(axis=0) - loop_a.mean(axis=0)
    tail = rows[-1].mean(axis=0) - loop_b.mean(axis=0)
    assert lead @ out_a > 0.9 * np.linalg.norm(lead)
    assert tail @ out_b > 0.9 * np.linalg.norm(tail)
    # the tube does not wring: each quad's sides are about as long as the loop's edges
    edge = np.linalg.norm(loop_a - np.roll(loop_a, 1, axis=0), axis=1).mean()
    pts = mesh.vertices[mesh.corner_verts.reshape(-1, 4)]
    across = np.linalg.norm(pts[:, 0] - pts[:, 3], axis=1)
    assert across.max() < 3 * edge


@settings(max_examples=20, deadline=None)
@given(slots, st.booleans())
def test_the_tube_does_not_depend_on_where_the_second_loop_starts(shift, backwards):
    out_a, out_b = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    loop_a = circle(12, (0, 0, 0), out_a)
    loop_b = circle(12, (2.0, 0.0, 2.0), out_b)
    plain = tube(loop_a, out_a, loop_b, out_b)
    other = np.roll(loop_b[::-1] if backwards else loop_b, shift, axis=0)
    moved = tube(loop_a, out_a, other, out_b)
    assert np.allclose(other[moved.order], loop_b[plain.order])
    assert np.allclose(moved.inner, plain.inner)


def test_facing_loops_give_a_straight_tube_of_matched_points():
    out = np.array([0.0, 1.0, 0.0])
    loop_a = circle(8, (0, 0, 0), out)
    loop_b = loop_a + 4 * out
    t = tube(loop_a, out, loop_b, -out, rows=4)
    assert np.array_equal(t.order, np.arange(8))
    rows = t.inner.reshape(3, 8, 3)
    for r, row in enumerate(rows, start=1):
        assert np.allclose(row, loop_a + out * row[:, 1:2].mean(), atol=1e-9)
    assert (np.diff(rows[:, 0, 1]) > 0).all()
