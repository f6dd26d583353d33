"""Gaps and bores on analytic shapes: walls facing each other across air
count, the two sides of a concave crease never do."""

import manifold3d
import numpy as np
import pytest

from blender_manifold_addon.core import clearance
from blender_manifold_addon.core.detour import EdgeGraph, close_along
from blender_manifold_addon.core.overhang import face_frames
from blender_manifold_addon.core.printer import PrinterSettings

from .print_shapes import box, join, lathe

GAP = PrinterSettings(min_gap=0.5)


def extruded(section, length=6.0, edge=1.0):
    """The prism of the counter-clockwise ``section`` (x, z), ``length`` deep
    along y, meshed finely (edges at most ``edge``)."""
    prism = manifold3d.Manifold.extrude(manifold3d.CrossSection([np.array(section, float)]),
                                        length).refine_to_length(edge).to_mesh()
    v = np.asarray(prism.vert_properties)[:, [0, 2, 1]].astype(float)  # the section in xz
    t = np.asarray(prism.tri_verts)[:, [0, 2, 1]].astype(np.int64)  # (a mirror: turned back)
    return v, t


def groove(opening, fillet=0.0, mouth=4.0):
    """A block with a groove along y in its top, its sides ``opening`` degrees
    apart, ``mouth`` wide at the top on either side of x = 0; its bottom a sharp
    V, or rounded by a concave fillet of radius ``fillet``."""
    half = np.radians(opening) / 2
    depth = mouth / np.tan(half)
    top = depth + 2
    apex = np.array([0.0, top - depth])
    if fillet:
        centre = apex + [0, fillet / np.sin(half)]
        ends = [np.arctan2(*(apex + side * fillet / np.tan(half) - centre)[::-1])
                for side in (np.array([np.sin(half), np.cos(half)]),
                             np.array([-np.sin(half), np.cos(half)]))]
        turn = np.linspace(ends[0], ends[1] - 2 * np.pi * (ends[1] > ends[0]), 9)
        bottom = centre + fillet * np.stack([np.cos(turn), np.sin(turn)], 1)
    else:
        bottom = [apex]
    return extruded([(-mouth - 3, 0), (mouth + 3, 0), (mouth + 3, top), (mouth, top), *bottom,
                     (-mouth, top), (-mouth - 3, top)])


def gaps(mesh, settings=GAP):
    v, t = mesh
    return clearance.gaps(v, t, face_frames(v, t)[0], settings)


def bores(mesh, settings):
    v, t = mesh
    return clearance.bores(v, t, face_frames(v, t)[0], settings)


@pytest.mark.parametrize("opening", [40, 50, 60, 75, 90, 120, 150, 170])
def test_a_v_groove_is_no_gap(opening):
    """Near its bottom the groove's sides are closer than the gap, and face
    each other (for openings under 90°), but they are one wall bent."""
    assert gaps(groove(opening)).narrowest is None


@pytest.mark.parametrize("opening", [40, 60, 90, 150])
@pytest.mark.parametrize("fillet", [0.1, 0.4])
def test_a_concave_fillet_is_no_gap(opening, fillet):
    assert gaps(groove(opening, fillet)).narrowest is None


def test_a_slit_is_a_gap():
    """A groove of 10°, its sides head-on, fuses."""
    found = gaps(groove(10))
    assert found.narrowest is not None and found.narrowest < 0.5


def slot(width, depth=6.0):
    """A block with a slot ``width`` wide between two plates, open along +x,
    ``depth`` deep: the plates are one wall, joined behind the slot."""
    return extruded([(0, 0), (depth + 2, 0), (depth + 2, 2), (2, 2), (2, 2 + width),
                     (depth + 2, 2 + width), (depth + 2, 4 + width), (0, 4 + width)])


@pytest.mark.parametrize("width", [0.05, 0.2, 0.45, 0.55, 0.9])
def test_parallel_plates_are_a_gap_of_their_exact_distance(width):
    """Whether joined behind a slot or separate, facing plates are a gap at
    every distance within reach, measured exactly."""
    for mesh in (slot(width), join(box((0, 0, 0), (8, 8, 2)), box((1, 2, 2 + width),
                                                                 (9, 9, 4 + width)))):
        found = gaps(mesh)
        assert found.narrowest == pytest.approx(width, abs=1e-6)  # float32 corners
        fused = found.findings("gap", "error", GAP.min_gap, 0.0, mesh[1], "{width}")
        assert bool(fused) == (width < GAP.min_gap)


def torus(major, minor, n=32, m=16):
    angle = 2 * np.pi * (np.arange(m) + 0.5) / m
    return lathe(np.stack([major + minor * np.cos(angle), minor * np.sin(angle)], 1), n,
                 closed=True)


def test_a_torus_hole_narrower_than_the_gap_is_one():
    """Across its hole a torus faces itself head-on: a hole that narrow closes."""
    hole = 2 * (2.15 - 2.0 * np.cos(np.pi / 16)) * np.cos(np.pi / 32)  # as meshed
    found = gaps(torus(2.15, 2.0))
    assert found.narrowest == pytest.approx(hole, rel=0.05)


def test_a_torus_hole_is_a_bore():
    """Half way round the hole along the surface, against straight across:
    a detour of π/2, far enough for a bore (as is a tube's, ``test_printing``)."""
    hole = 2 * (4.0 - 2.0 * np.cos(np.pi / 16)) * np.cos(np.pi / 32)
    found = bores(torus(4.0, 2.0), PrinterSettings(min_bore=6.0))
    assert found.narrowest == pytest.approx(hole, rel=0.05)


def test_paths_along_a_box_are_no_shorter_than_around_it():
    """From the middle of one face of a cube to the middle of the opposite one
    the surface path is twice the side (over an edge) and the straight line one
    side: limits below the surface path never reach, above it (with the zigzag
    of the edges) they do."""
    mesh = manifold3d.Manifold.cube([10, 10, 10]).refine_to_length(0.5).to_mesh()
    v = np.asarray(mesh.vert_properties, float)
    t = np.asarray(mesh.tri_verts, np.int64)
    graph = EdgeGraph(v, t)
    p, q = np.array([[5.0, 5.0, 0.0]]), np.array([[5.0, 5.0, 10.0]])
    centre = v[t].mean(axis=1)
    fa = np.array([np.argmin(np.linalg.norm(centre - p, axis=1))])
    fb = np.array([np.argmin(np.linalg.norm(centre - q, axis=1))])
    assert not close_along(graph, p, fa, q, fb, np.array([19.9]))[0]
    assert close_along(graph, p, fa, q, fb, np.array([20 * 1.06]))[0]


def links_of(links, vertex):
    """The links leaving ``vertex``: (next vertex, length) pairs, sorted."""
    span = slice(links.start[vertex], links.start[vertex + 1])
    return sorted(zip(links.next[span].tolist(), links.length[span].tolist()))


@pytest.mark.parametrize("seed", range(4))
def test_links_around_a_few_places_are_those_of_the_whole_mesh(seed):
    """Every vertex within the balls keeps every link it has in the whole
    mesh's graph, to the last bit (and the local links take fewer triangles)."""
    v, t = torus(20.0, 6.0, n=96, m=48)
    rng = np.random.default_rng(seed)
    centre = v[rng.integers(len(v), size=3)] + rng.normal(0, 1, (3, 3))
    radius = rng.uniform(1, 4, 3)
    graph = EdgeGraph(v, t)
    local = graph.around(centre, radius)
    assert 0 < graph.taken < len(t) / 2
    inside = np.flatnonzero((np.linalg.norm(v[:, None] - centre, axis=2) <= radius).any(axis=1))
    assert len(inside)
    for k in inside:
        assert links_of(local, k) == links_of(graph.links, k)
    # and once half the mesh has been taken, all of it
    assert graph.around(v.mean(axis=0)[None], np.array([100.0])) is graph.links
    assert graph.around(centre, radius) is graph.links


def test_the_search_finds_the_shortest_path_through_the_links():
    """Against scipy's Dijkstra on the same links: a path within the limit is
    found exactly when the shortest one (leg, links, leg) is within it."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    v, t = torus(4.0, 2.0, n=24, m=12)
    graph = EdgeGraph(v, t)
    rng = np.random.default_rng(1)
    fa, fb = rng.integers(len(t), size=(2, 200))
    weights = rng.dirichlet(np.ones(3), size=(2, 200))
    p = np.einsum("ij,ijk->ik", weights[0], v[t[fa]])
    q = np.einsum("ij,ijk->ik", weights[1], v[t[fb]])
    whole = graph.links
    source = np.repeat(np.arange(len(v)), np.diff(whole.start))
    links = csr_matrix((whole.length, (source, whole.next)), shape=(len(v), len(v)))
    between = dijkstra(links, indices=np.arange(len(v)))
    for legs in (True, False):
        shortest = np.array([min(legs * np.linalg.norm(p[k] - v[a]) + between[a, b]
                                 + legs * np.linalg.norm(v[b] - q[k])
                                 for a in t[fa[k]] for b in t[fb[k]]) for k in range(200)])
        apart = shortest > 0  # (not two triangles with a corner in common, without legs)
        for factor in (0.999, 1.001):
            found = close_along(graph, p, fa, q, fb, shortest * factor, legs)
            assert (found[apart] == (factor > 1)).all()
