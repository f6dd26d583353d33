"""The composite kinds (saddle, cross_tunnel, tunnel_chain, dyck_disk,
dyck_disk4, branching_tunnel): what each shape promises beyond the checks every kind gets in
test_kinds.py."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core.intersect import has_self_intersections
from blender_manifold_addon.generators import KINDS, branching_tunnel, tunnel_chain
from blender_manifold_addon.generators.cross_tunnel import separation, waist
from blender_manifold_addon.generators.dyck import hole_size
from blender_manifold_addon.generators.expr import NumpyMath
from blender_manifold_addon.generators.feature import reference_mesh

from .kind_tools import port_points, values

COMPOSITE = ["saddle", "cross_tunnel", "tunnel_chain", "dyck_disk", "dyck_disk4",
             "branching_tunnel"]
M = NumpyMath()


@pytest.mark.parametrize("name", COMPOSITE)
@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_control_mesh_never_meets_itself(name, data):
    kind = KINDS[name]
    mesh = reference_mesh(kind, data.draw(values(kind, count_span=5))).mesh
    assert not has_self_intersections(mesh.vertices, mesh.triangles())


@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_saddle_ends_are_the_documented_index_ranges(data):
    kind = KINDS["saddle"]
    p = data.draw(values(kind, count_span=5))
    border = port_points(reference_mesh(kind, p), 1)
    nx, ny, hx, hy = p["segments_x"], p["segments_y"], p["size_x"] / 2, p["size_y"] / 2
    corners = {0: (-hx, -hy), nx: (hx, -hy), nx + ny: (hx, hy), 2 * nx + ny: (-hx, hy)}
    for index, corner in corners.items():
        assert border[index, :2] == pytest.approx(corner)
    assert len(border) == 2 * (nx + ny)


@pytest.mark.parametrize("name", ["dyck_disk", "dyck_disk4"])
@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_dyck_rim_and_stub_ends_are_circles(name, data):
    """The rim lies on the disk's circle; every stub ends in a circle of the
    stub radius at the stub length above or below, as its port name says."""
    kind = KINDS[name]
    p = data.draw(values(kind, count_span=5))
    fm = reference_mesh(kind, p)
    rim = port_points(fm, 1)
    assert np.hypot(rim[:, 0], rim[:, 1]) == pytest.approx(p["disk_radius"])
    assert rim[:, 2] == pytest.approx(0.0)
    radius = hole_size(M, p) * p["disk_radius"]
    ups = 0
    for number, port in enumerate(kind.ports[1:], start=2):
        end = port_points(fm, number)
        up = port.name.endswith("up")
        ups += up
        assert end[:, 2] == pytest.approx(p["stub_length"] if up else -p["stub_length"])
        centre = end.mean(axis=0)
        assert np.hypot(*(end[:, :2] - centre[:2]).T) == pytest.approx(radius)
    assert ups == len(kind.ports[1:]) // 2


def test_dyck_disk4_turns_into_itself_upside_down():
    """Stubs alternate: a quarter turn about z with z flipped maps the
    vertices onto themselves."""
    v = reference_mesh(KINDS["dyck_disk4"]).mesh.vertices
    turned = np.stack([-v[:, 1], v[:, 0], -v[:, 2]], axis=1)
    nearest = np.linalg.norm(turned[:, None] - v[None], axis=2).min(axis=1)
    assert nearest.max() < 1e-9


@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_cross_tunnel_is_symmetric_and_its_waists_are_circles(data):
    """Mirrored in x and in y the collar and tunnels map onto themselves; at
    its middle each tunnel is a circle of its waist radius around its axis."""
    kind = KINDS["cross_tunnel"]
    p = data.draw(values(kind, count_span=5))
    p["rings"] += p["rings"] % 2    # a ring of vertices at each waist
    v = reference_mesh(kind, p).mesh.vertices
    for flip in ((-1, 1, 1), (1, -1, 1)):
        nearest = np.linalg.norm(v[:, None] * flip - v[None], axis=2).min(axis=1)
        assert nearest.max() < 1e-9 * float(kind.size(M, p))
    half, size = 0.5 * separation(M, p), float(kind.size(M, p))
    for axis, zc, name in ((0, half, "upper_radius"), (1, -half, "lower_radius")):
        # on the tunnel's middle plane, off the collar, at the tunnel's height
        ring = v[(np.abs(v[:, axis]) < 1e-12 * size)
                 & (np.abs(v[:, 1 - axis]) < 0.5 * p["collar_radius"])
                 & (np.abs(v[:, 2] - zc) < 0.99 * half)]
        assert len(ring) == 4 * p["segments"]
        assert np.hypot(ring[:, 1 - axis], ring[:, 2] - zc) == pytest.approx(waist(M, p, name))


@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_tunnel_chain_keeps_each_tunnel_in_its_slab(data):
    """Sections lie in their planes, in order along x, and every arch runs
    strictly between its two planes: tunnels cannot meet."""
    kind = KINDS["tunnel_chain"]
    p = data.draw(values(kind, count_span=5))
    planes = [tunnel_chain.section(M, p, k)[0] for k in range(tunnel_chain.SECTIONS)]
    assert np.all(np.diff(planes) > 0)
    u, v = np.meshgrid(np.linspace(0, 1, 7), np.linspace(0.01, 0.99, 9))
    for j in range(1, tunnel_chain.TUNNELS + 1):
        for sign in (1, -1):
            x, _, _ = tunnel_chain.arch_position(j, sign)(M, u, v, p)
            assert np.all((x > planes[j - 1]) & (x < planes[j]))
    for k, x in enumerate(planes):
        px, _, _ = tunnel_chain.center_position(k)(M, u, v, p)
        assert np.all(px == x)


@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_branching_tunnel_ends_are_circles_and_branches_keep_apart(data):
    """The trunk ends in a circle of its radius on the axis, its length down;
    each branch in a circle of its (held) radius whose axis is tilted by the
    branch's angle; and every point of a branch lies on its own side of x = 0."""
    kind = KINDS["branching_tunnel"]
    p = data.draw(values(kind, count_span=5))
    fm = reference_mesh(kind, p)
    trunk = port_points(fm, 1)
    assert np.hypot(trunk[:, 0], trunk[:, 1]) == pytest.approx(p["trunk_radius"])
    assert trunk[:, 2] == pytest.approx(-p["trunk_length"])
    u, v = np.meshgrid(np.linspace(0, 1, 17), np.linspace(0, 1, 9))
    for number, (name, hole, sign) in enumerate(branching_tunnel.BRANCHES, start=2):
        end = port_points(fm, number)
        centre = end.mean(axis=0)
        radius = branching_tunnel.branch_radius(M, p, name)
        assert np.linalg.norm(end - centre, axis=1) == pytest.approx(radius)
        normal = np.linalg.svd(end - centre)[2][2]
        tilt = np.arccos(min(1.0, abs(normal[2])))
        assert tilt == pytest.approx(p[f"{name}_angle"], abs=1e-6)
        x, _, _ = branching_tunnel.branch_position(name, hole, sign)(M, u, v, p)
        assert np.all(sign * x > 0)
