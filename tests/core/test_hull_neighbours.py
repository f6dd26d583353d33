"""The core's own convex hulls and fixed-radius neighbours agree with scipy's
(the tests may use scipy; the add-on may not, Blender does not bundle it)."""

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull, cKDTree

from blender_manifold_addon.core.clearance import clear_layers
from blender_manifold_addon.core.hull import hull_2d, hull_3d
from blender_manifold_addon.core.neighbours import _OFFSETS, CellGrid, _box_gaps, pairs_within

seeds = st.integers(0, 2 ** 32 - 1)


def cloud(seed, n, dims, rounded=False):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(n, dims)) * rng.uniform(0.1, 10, dims)
    # coarse coordinates make collinear and coplanar points, and duplicates
    return np.round(points, 1) if rounded else points


@settings(deadline=None, max_examples=40)
@given(seeds, st.integers(3, 300), st.booleans())
def test_hull_2d_is_scipys_counter_clockwise(seed, n, rounded):
    p = cloud(seed, n, 2, rounded)
    d = p - p[0]
    # points on one line have no 2D hull for scipy (that case has its own test below)
    assume(np.any(np.outer(d[:, 0], d[:, 1]) != np.outer(d[:, 1], d[:, 0])))
    ours = hull_2d(p)
    theirs = ConvexHull(p).vertices
    # scipy may name another of two equal points: compare the corners' coordinates
    assert len(ours) == len(theirs)
    start = int(np.flatnonzero((p[theirs] == p[ours[0]]).all(axis=1))[0])
    assert p[ours].tolist() == np.roll(p[theirs], -start, axis=0).tolist()
    edge = np.roll(p[ours], -1, axis=0) - p[ours]
    turn = edge[:, 0] * np.roll(edge, -1, axis=0)[:, 1] - edge[:, 1] * np.roll(edge, -1, axis=0)[:, 0]
    assert (turn > 0).all()


def test_hull_2d_of_fewer_than_three_points_or_a_line():
    assert hull_2d(np.array([[1.0, 2.0]])).tolist() == [0]
    line = np.array([[0.0, 0.0], [2.0, 2.0], [1.0, 1.0]])
    assert sorted(hull_2d(line).tolist()) == [0, 1]


@settings(deadline=None, max_examples=30)
@given(seeds, st.integers(4, 400))
def test_hull_3d_is_scipys(seed, n):
    p = cloud(seed, n, 3)
    ours, theirs = hull_3d(p), ConvexHull(p)
    assert ours.vertices.tolist() == sorted(theirs.vertices.tolist())
    # points in general position: the facets are unique, the same triangles
    assert sorted(map(sorted, ours.triangles.tolist())) == sorted(map(sorted, theirs.simplices.tolist()))
    assert abs(ours.areas.sum() - theirs.area) <= 1e-9 * theirs.area
    # outward: each facet's normal is scipy's for that facet
    key = {tuple(sorted(s)): e[:3] for s, e in zip(theirs.simplices.tolist(), theirs.equations)}
    for tri, normal in zip(ours.triangles.tolist(), ours.normals):
        assert np.allclose(normal, key[tuple(sorted(tri))], atol=1e-9)


def test_hull_3d_of_a_grid_has_the_cubes_corners_and_faces():
    g = np.array([[x, y, z] for x in (0, 1, 2) for y in (0, 1, 2) for z in (0, 1, 2)], float)
    h = hull_3d(g)
    assert sorted(map(tuple, g[h.vertices].tolist())) == \
        sorted((x, y, z) for x in (0, 2) for y in (0, 2) for z in (0, 2))
    assert abs(h.areas.sum() - 24) < 1e-12
    assert sorted(map(tuple, np.unique(np.round(h.normals, 12), axis=0).tolist())) == \
        sorted(map(tuple, np.r_[np.eye(3), -np.eye(3)].tolist()))


@settings(deadline=None, max_examples=40)
@given(seeds, st.integers(1, 600), st.floats(0.01, 3), st.booleans())
def test_pairs_within_are_cKDTrees_query_pairs(seed, n, r, rounded):
    p = cloud(seed, n, 3, rounded)
    theirs = cKDTree(p).query_pairs(r, output_type="ndarray")
    ours = pairs_within(p, r)
    assert ours.tolist() == sorted(map(list, {tuple(x) for x in ours.tolist()}))  # sorted, once
    # the two may differ only on pairs exactly r apart, in rounding (coarse coordinates)
    differ = {tuple(x) for x in ours.tolist()} ^ {tuple(sorted(x)) for x in theirs.tolist()}
    for i, j in differ:
        assert abs(np.linalg.norm(p[i] - p[j]) - r) <= 1e-9 * r, (i, j)


@settings(deadline=None, max_examples=30)
@given(seeds, st.integers(1, 200))
def test_box_gaps_are_the_squared_distances_to_the_27_cells(seed, m):
    """Per offset, the three axes' squared gaps add up to the squared distance
    from each box to that neighbour cell (nearest corners, clamped)."""
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-2.5, 3.5, (2, m, 3))
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    gap2 = _box_gaps(lo, hi)
    for off in _OFFSETS:
        # the point of the box nearest the cell's centre, and its distance to the cell
        u = np.clip(off + 0.5, lo, hi)
        want = ((np.clip(u, off, off + 1) - u) ** 2).sum(axis=1)
        got = sum(gap2[k][o + 1] for k, o in enumerate(off))
        assert np.allclose(got, want, rtol=1e-12, atol=1e-12), off


def unit(v):
    return v / np.linalg.norm(v, axis=1)[:, None]


@settings(deadline=None, max_examples=30)
@given(seeds, st.integers(1, 500), st.integers(1, 300), st.floats(0.05, 2), st.floats(1, 3))
def test_within_finds_every_facing_pair_of_cKDTrees_balls(seed, n, m, r, cells):
    """With normals, cells that cannot face a query are skipped, but no pair
    within the radius whose normals point against each other is lost."""
    rng = np.random.default_rng(seed)
    p, x = rng.uniform(0, 5, (n, 3)), rng.uniform(-1, 6, (m, 3))
    # normals of a smooth field, so that cells have narrow cones and are skipped
    np_, nx = unit(np.sin(p[:, [1, 2, 0]]) + 0.3), unit(np.sin(x[:, [1, 2, 0]]) + 0.3)
    grid = CellGrid(p, r * cells, np_)
    q, j, d = grid.within(x, r, nx)
    assert (d <= r).all() and np.allclose(d, np.linalg.norm(p[j] - x[q], axis=1))
    found = set(zip(q.tolist(), j.tolist()))
    assert len(found) == len(q)
    plain = CellGrid(p, r * cells).within(x, r)
    balls = cKDTree(p).query_ball_point(x, r)
    every = {(i, k) for i, ks in enumerate(balls) for k in ks}
    assert set(zip(plain[0].tolist(), plain[1].tolist())) == every
    facing = {(i, k) for i, k in every if np_[k] @ nx[i] < 0}
    assert facing <= found <= every


@settings(deadline=None, max_examples=20)
@given(seeds, st.integers(1, 300), st.floats(0.2, 2))
def test_clear_layers_bound_the_distance_to_every_point(seed, n, cell):
    rng = np.random.default_rng(seed)
    p = rng.uniform(0, 10, (n, 3))
    grid = CellGrid(p, cell)
    layers = clear_layers(grid, 6).ravel()
    x = rng.uniform(-3, 13, (2000, 3))
    inside = ((x >= grid.origin) & (x < grid.origin + grid.dims * cell)).all(axis=1)
    x = x[inside]
    k = layers[grid.key(grid.index(x))].astype(float)
    nearest = cKDTree(p).query(x)[0]
    assert (nearest >= (k - 1) * cell - 1e-9).all()
    assert (layers[grid.cells] == 0).all() and (np.delete(layers, grid.cells) > 0).all()


@settings(deadline=None, max_examples=25)
@given(seeds, st.integers(1, 60), st.integers(1, 140), st.integers(1, 13))
def test_clear_layers_are_the_chessboard_distance_in_cells(seed, n, long, layers):
    """Per cell, the cells to the nearest occupied one (a step to any of the 26
    around), at most ``layers``: exactly, along a last axis across several
    64-cell words (the grid's own border included)."""
    rng = np.random.default_rng(seed)
    p = rng.uniform(0, 1, (n, 3)) * [6, 4, long]
    grid = CellGrid(p, 1.0)
    got = clear_layers(grid, layers)
    assert got.shape == tuple(grid.dims) and got.dtype == np.uint8
    cells = np.stack(np.unravel_index(grid.cells, grid.dims), axis=1)
    every = np.stack(np.unravel_index(np.arange(grid.n_cells), grid.dims), axis=1)
    chessboard = np.abs(every[:, None] - cells[None]).max(axis=2).min(axis=1)
    assert got.ravel().tolist() == np.minimum(chessboard, layers).tolist()
