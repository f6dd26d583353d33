"""The tube family (tunnel, bulb, toroid_segment, toroid_end): what each shape
promises beyond the checks every kind gets in test_kinds.py."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core.intersect import has_self_intersections
from blender_manifold_addon.generators import KINDS
from blender_manifold_addon.generators.bulb import BEND_MARGIN
from blender_manifold_addon.generators.feature import reference_mesh
from blender_manifold_addon.generators.toroid import MINOR_LIMIT

from .kind_tools import port_points, values

TUBES = ["tunnel", "bulb", "toroid_segment", "toroid_end"]


def plane_normal(points):
    return np.linalg.svd(points - points.mean(axis=0))[2][2]


@pytest.mark.parametrize("name", TUBES)
@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_no_self_intersections_anywhere_in_the_range(name, data):
    kind = KINDS[name]
    v = data.draw(values(kind, count_span=10))
    mesh = reference_mesh(kind, v).mesh
    assert not has_self_intersections(mesh.vertices, mesh.triangles()), v


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_tunnel_narrows_from_its_ends_to_its_waist(data):
    kind = KINDS["tunnel"]
    v = data.draw(values(kind, count_span=10))
    fm = reference_mesh(kind, v)
    radius = np.hypot(fm.mesh.vertices[:, 0], fm.mesh.vertices[:, 1])
    waist = min(v["waist_radius"], v["end_radius_a"], v["end_radius_b"])
    assert radius.min() >= waist - 1e-9
    assert radius.max() <= max(v["end_radius_a"], v["end_radius_b"]) + 1e-9
    for number, end, z in ((1, "end_radius_a", -0.5), (2, "end_radius_b", 0.5)):
        loop = port_points(fm, number)
        assert np.allclose(np.hypot(loop[:, 0], loop[:, 1]), v[end])
        assert np.allclose(loop[:, 2], z * v["length"])


def test_tunnel_with_equal_ends_is_mirror_symmetric():
    kind = KINDS["tunnel"]
    fm = reference_mesh(kind, {"end_radius_a": 1.3, "end_radius_b": 1.3, "rings": 7})
    pts = fm.mesh.vertices
    mirrored = pts * [1.0, 1.0, -1.0]
    gap = np.linalg.norm(pts[:, None, :] - mirrored[None, :, :], axis=2).min(axis=1)
    assert gap.max() < 1e-9


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_bulb_ends_are_stub_sized_circles_turned_by_the_bend(data):
    """The end loops are circles of the end radii, and the second one's plane
    is turned from the first by the bend, unless that would fold the bulge."""
    kind = KINDS["bulb"]
    v = data.draw(values(kind, count_span=10))
    fm = reference_mesh(kind, v)
    normals = []
    for number, end in ((1, "end_radius_a"), (2, "end_radius_b")):
        loop = port_points(fm, number)
        assert np.allclose(np.linalg.norm(loop - loop.mean(axis=0), axis=1), v[end], atol=1e-9)
        normals.append(plane_normal(loop))
    bulge = max(v["bulge_radius"], v["end_radius_a"], v["end_radius_b"])
    bend = min(v["bend"], v["length"] / (BEND_MARGIN * bulge))
    turned = math.acos(min(1.0, abs(float(normals[0] @ normals[1]))))
    assert turned == pytest.approx(bend, abs=1e-6)


def test_straight_bulb_swells_to_its_bulge_at_the_peak():
    kind = KINDS["bulb"]
    v = kind.values({"bend": 0.0, "peak": 0.25, "rings": 8, "bulge_radius": 1.4})
    pts = reference_mesh(kind, v).mesh.vertices
    radius = np.hypot(pts[:, 0], pts[:, 1])
    assert radius.max() == pytest.approx(1.4)
    assert pts[np.argmax(radius), 2] == pytest.approx(0.25 * v["length"])
    assert radius.min() == pytest.approx(min(v["end_radius_a"], v["end_radius_b"]))


def torus_angles(points, major):
    """(angle along the ring, angle around the tube, distance from the tube's centre circle)."""
    ring = np.hypot(points[:, 0], points[:, 1]) - major
    return (np.arctan2(points[:, 1], points[:, 0]), np.arctan2(points[:, 2], ring),
            np.hypot(ring, points[:, 2]))


@pytest.mark.parametrize("name", ["toroid_segment", "toroid_end"])
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_toroids_lie_on_a_torus_with_an_open_hole(name, data):
    kind = KINDS[name]
    v = data.draw(values(kind, count_span=10))
    minor = min(v["minor_radius"], MINOR_LIMIT * v["major_radius"])
    _, _, off_centre = torus_angles(reference_mesh(kind, v).mesh.vertices, v["major_radius"])
    assert np.allclose(off_centre, minor)


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_toroid_segment_ends_are_the_sweep_apart(data):
    kind = KINDS["toroid_segment"]
    v = data.draw(values(kind, count_span=10))
    fm = reference_mesh(kind, v)
    for number, side in ((1, -1.0), (2, 1.0)):
        along, _, _ = torus_angles(port_points(fm, number), v["major_radius"])
        assert np.allclose(along, side * 0.5 * v["sweep"])


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_toroid_end_opening_is_the_rectangle_on_the_outer_equator(data):
    """The port runs around the rectangle |along| ≤ width/2, |around| ≤
    height/2 centred on +x, with opening_segments edges on each of its sides."""
    kind = KINDS["toroid_end"]
    v = data.draw(values(kind, count_span=10))
    fm = reference_mesh(kind, v)
    loop = port_points(fm, 1)
    assert len(loop) == 4 * v["opening_segments"]
    along, around, _ = torus_angles(loop, v["major_radius"])
    across = np.maximum(np.abs(along) / v["opening_width"], np.abs(around) / v["opening_height"])
    assert np.allclose(across, 0.5)


def test_toroid_end_defaults_are_an_even_angular_grid():
    """At the defaults the opening's quads are cut like their neighbours: every
    step along the ring is the same angle, and every step around the tube."""
    kind = KINDS["toroid_end"]
    v = kind.values()
    along, around, _ = torus_angles(reference_mesh(kind).mesh.vertices, v["major_radius"])
    for angles, count in ((along, v["segments"] + v["opening_segments"]),
                          (around, v["tube_segments"] + v["opening_segments"])):
        steps = np.diff(np.unique(np.round(np.mod(angles, 2 * np.pi), 9)))
        assert len(steps) == count - 1
        assert np.allclose(steps, 2 * np.pi / count)
