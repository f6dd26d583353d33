"""Tests for the self-intersection check.

The reference here is written independently of the module: for every pair of
triangles it asks whether an edge of one meets the other (closed triangles),
with orientation predicates evaluated in whatever number type the coordinates
come in — exactly for integers and Fractions. Two triangles intersect iff an
edge of one meets the other; sharing one vertex, they meet elsewhere iff the
edge opposite it in one meets the other."""

import itertools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import blender_manifold_addon.core.chunks as chunks
from blender_manifold_addon.core.errors import BadFaceIndexError, NonFiniteVertexError
from blender_manifold_addon.core.broad_phase import candidate_pairs
from blender_manifold_addon.core.intersect import REL_TOL, has_self_intersections, self_intersections
from blender_manifold_addon.core.narrow_phase import Triangles


# ------------------------------------------------------------------ reference

def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _sign(x):
    return (x > 0) - (x < 0)


def _orient(a, b, c, d):
    """Sign of the volume of tetrahedron abcd."""
    return _sign(_dot(_cross(_sub(b, a), _sub(c, a)), _sub(d, a)))


def _orient2(a, b, c):
    return _sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def _on_segment2(p, a, b):
    """p, collinear with ab, lies on the closed segment ab."""
    return (min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
            and min(a[1], b[1]) <= p[1] <= max(a[1], b[1]))


def _segments_meet2(p, q, a, b):
    o1, o2, o3, o4 = _orient2(p, q, a), _orient2(p, q, b), _orient2(a, b, p), _orient2(a, b, q)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    return ((o1 == 0 and _on_segment2(a, p, q)) or (o2 == 0 and _on_segment2(b, p, q))
            or (o3 == 0 and _on_segment2(p, a, b)) or (o4 == 0 and _on_segment2(q, a, b)))


def _in_triangle2(p, a, b, c):
    s = {_orient2(a, b, p), _orient2(b, c, p), _orient2(c, a, p)}
    return not (1 in s and -1 in s)


def _segment_meets_triangle(p, q, tri):
    """Closed segment pq against closed, non-degenerate triangle ``tri``."""
    a, b, c = tri
    o1, o2 = _orient(a, b, c, p), _orient(a, b, c, q)
    if o1 * o2 > 0:
        return False
    if o1 == 0 and o2 == 0:
        # In the triangle's plane: drop the normal's largest coordinate.
        n = _cross(_sub(b, a), _sub(c, a))
        drop = max(range(3), key=lambda i: abs(n[i]))
        keep = [i for i in range(3) if i != drop]
        p2, q2, a2, b2, c2 = ([pt[i] for i in keep] for pt in (p, q, a, b, c))
        return (_in_triangle2(p2, a2, b2, c2) or _in_triangle2(q2, a2, b2, c2)
                or any(_segments_meet2(p2, q2, u, v) for u, v in ((a2, b2), (b2, c2), (c2, a2))))
    # pq spans the plane: the crossing point is inside iff pq's line does not
    # pass strictly to both sides of the triangle's edges.
    s = {_orient(p, q, a, b), _orient(p, q, b, c), _orient(p, q, c, a)}
    return not (1 in s and -1 in s)


def _edges(tri):
    return ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0]))


def reference_pair(pts, ta, tb):
    """Do triangles ``ta`` and ``tb`` (vertex-index triples into ``pts``)
    intersect, by the module's rules for shared vertices and edges?"""
    A, B = [pts[v] for v in ta], [pts[v] for v in tb]
    shared = set(ta) & set(tb)
    if len(shared) == 3:
        return True
    if len(shared) == 2:
        p, q = (pts[v] for v in shared)
        a = pts[next(v for v in ta if v not in shared)]
        b = pts[next(v for v in tb if v not in shared)]
        folded = _dot(_cross(_sub(q, p), _sub(a, p)), _cross(_sub(q, p), _sub(b, p))) > 0
        return _orient(p, q, a, b) == 0 and folded
    if len(shared) == 1:
        (s,) = shared
        opp_a = [pts[v] for v in ta if v != s]
        opp_b = [pts[v] for v in tb if v != s]
        return _segment_meets_triangle(*opp_a, B) or _segment_meets_triangle(*opp_b, A)
    return (any(_segment_meets_triangle(p, q, B) for p, q in _edges(A))
            or any(_segment_meets_triangle(p, q, A) for p, q in _edges(B)))


def _degenerate(pts, t):
    a, b, c = (pts[v] for v in t)
    return _cross(_sub(b, a), _sub(c, a)) == (0, 0, 0)


def reference(pts, tris, candidates=None):
    """All intersecting pairs ``(i, j)``, ``i < j``, as a set. ``pts`` is a list
    of coordinate tuples; zero-area triangles take no part."""
    tris = [tuple(int(v) for v in t) for t in tris]
    ok = [not _degenerate(pts, t) for t in tris]
    if candidates is None:
        candidates = itertools.combinations(range(len(tris)), 2)
    return {(i, j) for i, j in candidates
            if ok[i] and ok[j] and reference_pair(pts, tris[i], tris[j])}


def box_overlapping_pairs(v, t):
    """All pairs i < j whose bounding boxes overlap: a trivially correct
    prefilter that lets the reference run on meshes of a few thousand faces."""
    p = v[t]
    lo, hi = p.min(axis=1), p.max(axis=1)
    pairs = []
    for i in range(len(t)):
        j = np.arange(i + 1, len(t))
        m = np.all((lo[j] <= hi[i]) & (lo[i] <= hi[j]), axis=1)
        pairs.extend((i, int(k)) for k in j[m])
    return pairs


def as_set(pairs):
    assert pairs.dtype == np.int64 and pairs.ndim == 2 and pairs.shape[1] == 2
    listed = [tuple(p) for p in pairs.tolist()]
    assert listed == sorted(set(listed)), "pairs must be sorted and unique"
    assert all(i < j for i, j in listed)
    return set(listed)


def check_against_reference(pts, tris, **kw):
    got = as_set(self_intersections(np.array(pts, dtype=np.float64).reshape(-1, 3),
                                    np.array(tris, dtype=np.int64).reshape(-1, 3), **kw))
    assert got == reference(pts, tris)
    return got


# ----------------------------------------------------------------- generators

@st.composite
def soups(draw, grid=3, plane=None):
    """Triangles over a small pool of integer points, so that shared vertices,
    shared edges, coincident points and coplanar pairs are common. ``plane``
    maps (x, y) to a point on a plane."""
    n_pts = draw(st.integers(3, 12))
    c = st.integers(0, grid - 1)
    if plane is None:
        pts = draw(st.lists(st.tuples(c, c, c), min_size=n_pts, max_size=n_pts))
    else:
        pts = [plane(x, y) for x, y in
               draw(st.lists(st.tuples(c, c), min_size=n_pts, max_size=n_pts))]
    tri = st.lists(st.integers(0, n_pts - 1), min_size=3, max_size=3, unique=True)
    tris = draw(st.lists(tri, min_size=1, max_size=12))
    return pts, tris


def torus(nu, nv, R=2.0, r=0.7, center=(0.0, 0.0, 0.0)):
    u = np.arange(nu) * 2 * np.pi / nu
    w = np.arange(nv) * 2 * np.pi / nv
    U, W = np.meshgrid(u, w, indexing="ij")
    verts = np.stack([(R + r * np.cos(W)) * np.cos(U), (R + r * np.cos(W)) * np.sin(U),
                      r * np.sin(W)], axis=-1).reshape(-1, 3) + center
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a, b = i * nv + j, (i + 1) % nu * nv + j
    c, d = (i + 1) % nu * nv + (j + 1) % nv, i * nv + (j + 1) % nv
    tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                           np.stack([a, c, d], -1).reshape(-1, 3)])
    return verts, tris


def generic(v, seed, jitter=1e-3):
    """Randomly rotate and jitter, so that no four vertices are coplanar by
    accident and float predicates in the reference are exact in effect."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return (v + rng.uniform(-jitter, jitter, v.shape)) @ q.T


def octahedron():
    return [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4),
            (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]


def icosahedron_faces():
    return [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
            (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
            (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]


def grid_sheet(n):
    """Triangles of an n-by-n grid of quads, vertices numbered row-major."""
    tris = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = i * (n + 1) + j, i * (n + 1) + j + 1, (i + 1) * (n + 1) + j + 1, \
                (i + 1) * (n + 1) + j
            tris += [(a, b, c), (a, c, d)]
    return tris


def subdivided_cube(n):
    """A closed cube whose faces are n-by-n grids: lots of coplanar pairs."""
    pts, index, tris = [], {}, []

    def vid(p):
        if p not in index:
            index[p] = len(pts)
            pts.append(p)
        return index[p]

    for axis in range(3):
        for side in (0, n):
            u, w = [a for a in range(3) if a != axis]
            for i in range(n):
                for j in range(n):
                    quad = []
                    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = [0, 0, 0]
                        p[axis], p[u], p[w] = side, i + di, j + dj
                        quad.append(vid(tuple(p)))
                    if side == 0:
                        quad.reverse()
                    tris += [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    return pts, tris


# ------------------------------------------------------ hand-made pair cases

@pytest.mark.parametrize("pts, tris, expected", [
    # shared edge, flat, on opposite sides: a normal mesh neighbour
    ([(0, 0, 0), (2, 0, 0), (1, 1, 0), (1, -1, 0)], [(0, 1, 2), (1, 0, 3)], set()),
    # shared edge, folded flat onto each other
    ([(0, 0, 0), (2, 0, 0), (1, 1, 0), (1, 2, 0)], [(0, 1, 2), (1, 0, 3)], {(0, 1)}),
    # shared edge, folded to a sharp but non-zero angle
    ([(0, 0, 0), (2, 0, 0), (1, 1, 0), (1, 2, 1)], [(0, 1, 2), (1, 0, 3)], set()),
    # shared vertex, touching only there (coplanar and not)
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (-2, 0, 0), (0, -2, 0)], [(0, 1, 2), (0, 3, 4)], set()),
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (-2, 0, 1), (0, -2, 1)], [(0, 1, 2), (0, 3, 4)], set()),
    # shared vertex, coplanar wedges overlapping
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 1, 0), (1, 2, 0)], [(0, 1, 2), (0, 3, 4)], {(0, 1)}),
    # shared vertex, coplanar, edges along the same ray
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (1, 0, 0), (0, -2, 0)], [(0, 1, 2), (0, 3, 4)], {(0, 1)}),
    # shared vertex, coplanar, edges on opposite rays
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (-1, 0, 0), (0, -2, 0)], [(0, 1, 2), (0, 3, 4)], set()),
    # shared vertex, one piercing the other away from it
    ([(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, -1), (1, 1, 2)], [(0, 1, 2), (0, 3, 4)], {(0, 1)}),
    # same three vertices
    ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2), (2, 1, 0)], {(0, 1)}),
    # disjoint, a vertex touching a face, an edge crossing a face
    ([(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 1), (2, 1, 1), (1, 2, 1)], [(0, 1, 2), (3, 4, 5)],
     set()),
    ([(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 0), (2, 1, 1), (1, 2, 1)], [(0, 1, 2), (3, 4, 5)],
     {(0, 1)}),
    ([(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, -1), (2, 1, 1), (1, 2, 1)], [(0, 1, 2), (3, 4, 5)],
     {(0, 1)}),
    # coplanar, no shared vertex: apart, touching at a corner, overlapping
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (3, 3, 0), (2, 3, 0), (3, 2, 0)], [(0, 1, 2), (3, 4, 5)],
     set()),
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (1, 1, 0), (2, 3, 0), (3, 2, 0)], [(0, 1, 2), (3, 4, 5)],
     {(0, 1)}),
    ([(0, 0, 0), (2, 0, 0), (0, 2, 0), (1, 0, 0), (3, 1, 0), (0, 3, 0)], [(0, 1, 2), (3, 4, 5)],
     {(0, 1)}),
    # a zero-area triangle takes no part
    ([(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, -1), (1, 1, 0), (1, 1, 1)], [(0, 1, 2), (3, 4, 5)],
     set()),
])
def test_hand_made_pairs(pts, tris, expected):
    assert check_against_reference(pts, tris) == expected


def test_ray_behind_a_thin_wedge_is_not_in_it():
    # Sharing vertex 0, coplanar: triangle 1 points straight away from the
    # very thin triangle 0. Near its apex the thin wedge's two edge lines are
    # within the tolerance of each other over a long stretch behind it.
    f = Fraction
    pts = [(f(0), f(0), f(0)), (f(1), f(0), f(0)), (f(1), f(3, 2 * 10 ** 9), f(0)),
           (f(-1, 20), f(0), f(0)), (f(-1, 20), f(-1, 20), f(0))]
    assert check_against_reference(pts, [(0, 1, 2), (0, 3, 4)]) == set()


# ------------------------------------------------- random soups and meshes

@settings(max_examples=300, deadline=None)
@given(soups(grid=3))
def test_integer_soups_match_exact_reference(soup):
    check_against_reference(*soup)


@settings(max_examples=200, deadline=None)
@given(soups(grid=5, plane=lambda x, y: (x, y, 0)))
def test_planar_soups_match_exact_reference(soup):
    check_against_reference(*soup)


@settings(max_examples=200, deadline=None)
@given(soups(grid=3, plane=lambda x, y: (x, y - x, 2 * x + y)))
def test_tilted_planar_soups_match_exact_reference(soup):
    check_against_reference(*soup)


@settings(max_examples=100, deadline=None)
@given(soups(grid=6))
def test_finer_integer_soups_match_exact_reference(soup):
    # A finer grid allows near-touching gaps near the default tolerance, so
    # ask for none: what is left is the floor for rounding noise.
    check_against_reference(*soup, rel_tol=0)


@pytest.mark.parametrize("seed", range(60))
def test_touching_at_a_grazing_angle(seed):
    # A corner lying exactly on a slightly tilted plane, its triangle at a
    # small angle to that plane; exact binary fractions, shifted. Even with no
    # tolerance asked for, rounding noise in its distance must count as zero.
    rng = np.random.default_rng(seed)
    s, u = 2.0 ** -rng.integers(6, 14), 2.0 ** -rng.integers(8, 20)
    x0, y0 = rng.integers(1, 8, 2) / 16
    shift = rng.integers(-50, 50, 3) / 8
    a0 = (x0, y0, s * (x0 + y0))
    tri_a = [a0, (x0 + 1, y0, s * (x0 + 1 + y0) + u), (x0, y0 + 1, s * (x0 + y0 + 1) + u)]
    pts = [tuple(float(c) for c in np.add(p, shift))
           for p in [(0, 0, 0), (1, 0, s), (0, 1, s)] + tri_a]
    assert check_against_reference([tuple(map(Fraction, p)) for p in pts],
                                   [(0, 1, 2), (3, 4, 5)], rel_tol=0) == {(0, 1)}


@pytest.mark.parametrize("seed", range(40))
def test_float_soups_match_exact_reference(seed):
    rng = np.random.default_rng(seed)
    n_pts = rng.integers(4, 12)
    v = rng.uniform(-1, 1, (n_pts, 3))
    tris = np.array([rng.choice(n_pts, 3, replace=False) for _ in range(rng.integers(2, 12))])
    pts = [tuple(Fraction(float(x)) for x in p) for p in v]
    got = as_set(self_intersections(v, tris))
    assert got == reference(pts, tris)


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(["octahedron", "icosahedron", "sheet"]), st.data())
def test_random_closed_and_crumpled_meshes_match_exact_reference(kind, data):
    tris = {"octahedron": octahedron(), "icosahedron": icosahedron_faces(),
            "sheet": grid_sheet(3)}[kind]
    n_pts = max(max(t) for t in tris) + 1
    c = st.integers(0, 2)
    pts = data.draw(st.lists(st.tuples(c, c, c), min_size=n_pts, max_size=n_pts))
    check_against_reference(pts, tris)


def test_order_of_triangles_and_corners_does_not_matter():
    rng = np.random.default_rng(7)
    v = rng.integers(0, 3, (10, 3)).astype(float)
    tris = np.array([rng.choice(10, 3, replace=False) for _ in range(30)])
    base = as_set(self_intersections(v, tris))
    assert base, "the soup should be tangled enough to test anything"
    perm = rng.permutation(len(tris))
    shuffled = np.roll(tris[perm], 1, axis=1)[:, ::-1]
    got = {tuple(sorted((int(perm[i]), int(perm[j]))))
           for i, j in self_intersections(v, shuffled)}
    assert got == base


# ----------------------------------------------------------- closed meshes

def test_sphere_like_closed_meshes_report_nothing():
    v, t = torus(48, 20)
    assert len(self_intersections(generic(v, 0), t)) == 0
    assert not has_self_intersections(v, t)


def test_nested_offset_tori_report_nothing():
    v1, t1 = torus(60, 20, r=0.7)
    v2, t2 = torus(60, 20, r=0.65)
    v = np.concatenate([v1, v2])
    t = np.concatenate([t1, t2[:, ::-1] + len(v1)])
    assert len(self_intersections(v, t)) == 0


def test_nearly_flat_fine_patches_report_nothing():
    # Tiny triangles on gently curved height fields, with a far triangle
    # setting the model size: neighbours' corners lie about the tolerance
    # away from each other's planes, which meet at grazing angles. Corners
    # near a plane but far from the planes' common line must not be snapped
    # onto that line.
    vs, ts, n_v = [], [], 0
    for k, curv in enumerate(np.geomspace(0.01, 10, 13)):
        x = np.arange(13) * 1e-4
        X, Y = np.meshgrid(x, x, indexing="ij")
        Z = curv * (X ** 2 + 0.7 * Y ** 2 + 0.3 * X * Y)
        vs.append(np.stack([X + k * 0.01, Y, Z], axis=-1).reshape(-1, 3))
        ts.append(np.array(grid_sheet(12)) + n_v)
        n_v += 169
    vs.append(np.array([[0.0, 1, 0], [1, 1, 0], [0, 1, 1]]))
    ts.append(np.array([[n_v, n_v + 1, n_v + 2]]))
    assert len(self_intersections(np.concatenate(vs), np.concatenate(ts))) == 0


def test_subdivided_cube_reports_nothing():
    # flat faces: coplanar pairs sharing edges, vertices and nothing at all
    pts, tris = subdivided_cube(4)
    assert len(self_intersections(np.array(pts, dtype=float), np.array(tris))) == 0


def test_cube_with_a_face_folded_over_is_caught():
    pts, tris = subdivided_cube(3)
    v = np.array(pts, dtype=float)
    t = np.array(tris)
    # a new triangle on edge bc of triangle abc, folded flat onto it
    a, b, c = t[0]
    v2 = np.concatenate([v, [(2 * v[a] + v[b] + v[c]) / 4]])
    t2 = np.concatenate([t, [[len(v), c, b]]])
    got = as_set(self_intersections(v2, t2))
    assert got == reference([tuple(p) for p in v2.tolist()], t2.tolist())
    assert got


def test_interpenetrating_tori_report_exactly_the_crossing_pairs():
    v1, t1 = torus(40, 16)
    v2, t2 = torus(40, 16)
    tilt = np.array([[1, 0, 0], [0, np.cos(0.6), -np.sin(0.6)], [0, np.sin(0.6), np.cos(0.6)]])
    v2 = v2 @ tilt.T + (1.5, 0.2, 0.0)
    v = generic(np.concatenate([v1, v2]), 1)
    t = np.concatenate([t1, t2 + len(v1)])
    got = as_set(self_intersections(v, t))
    pts = [tuple(p) for p in v.tolist()]
    expected = reference(pts, t, box_overlapping_pairs(v, t))
    assert got == expected
    assert got and all(i < len(t1) <= j for i, j in got)


def test_torus_with_a_vertex_pushed_through_the_far_wall():
    nu, nv = 40, 16
    v, t = torus(nu, nv)
    # vertex on the outer equator, moved inward past the tube's inner wall
    k = 5 * nv
    v = v.copy()
    v[k] *= (2.0 - 0.7 - 0.3) / (2.0 + 0.7)
    v = generic(v, 2, jitter=1e-4)
    got = as_set(self_intersections(v, t))
    expected = reference([tuple(p) for p in v.tolist()], t, box_overlapping_pairs(v, t))
    assert got == expected
    fan = set(np.flatnonzero((t == k).any(axis=1)).tolist())
    assert got and all(i in fan or j in fan for i, j in got)
    assert has_self_intersections(v, t)


def test_giant_triangle_through_a_fine_mesh():
    # one triangle spanning thousands of cells of the fine grid goes to a
    # coarser level and must still meet the fine triangles it crosses
    v, t = torus(60, 24)
    big = np.array([[-5.0, -5.0, 0.1], [5.0, -5.0, 0.1], [0.0, 6.0, 0.1]])
    v = generic(np.concatenate([v, big]), 3)
    t = np.concatenate([t, [[len(v) - 3, len(v) - 2, len(v) - 1]]])
    got = as_set(self_intersections(v, t))
    g = len(t) - 1
    expected = reference([tuple(p) for p in v.tolist()], t, [(i, g) for i in range(g)])
    assert got == expected
    assert len(got) > 50


def test_mixed_sizes_across_several_levels():
    rng = np.random.default_rng(11)
    centers = rng.uniform(-1, 1, (300, 3))
    scale = np.repeat(10.0 ** rng.uniform(-2, 0, 300), 3)[:, None]
    v = np.repeat(centers, 3, axis=0) + rng.normal(size=(900, 3)) * scale
    t = np.arange(900).reshape(-1, 3)
    got = as_set(self_intersections(v, t))
    expected = reference([tuple(p) for p in v.tolist()], t, box_overlapping_pairs(v, t))
    assert got == expected
    assert got


@pytest.mark.parametrize("kind", ["mixed sizes", "mesh"])
def test_broad_phase_yields_each_overlapping_pair_once(kind):
    rng = np.random.default_rng(5)
    if kind == "mixed sizes":
        centers = rng.uniform(-1, 1, (400, 3))
        scale = np.repeat(10.0 ** rng.uniform(-2.5, 0.3, 400), 3)[:, None]
        v = np.repeat(centers, 3, axis=0) + rng.normal(size=(1200, 3)) * scale
        t = np.arange(1200).reshape(-1, 3)
    else:
        v, t = torus(60, 24)
        v = generic(v, 4, jitter=0.02)
    geo = Triangles(v, t, REL_TOL)
    pairs = list(candidate_pairs(geo))
    cand = np.concatenate([np.sort(geo.ids[np.stack([i, j], axis=1)], axis=1)
                           for i, j in pairs])
    listed = [tuple(p) for p in cand.tolist()]
    assert len(listed) == len(set(listed))
    assert set(box_overlapping_pairs(v, t)) <= set(listed)
    # nothing beyond the float32 rounding of the boxes
    p = v[t]
    lo, hi = p.min(axis=1), p.max(axis=1)
    gap = np.maximum(lo[cand[:, 1]] - hi[cand[:, 0]], lo[cand[:, 0]] - hi[cand[:, 1]]).max(axis=1)
    assert gap.max() < 1e-6


def test_small_chunks_give_the_same_pairs(monkeypatch):
    v, t = torus(30, 12)
    v = v.copy()
    v[0] *= 0.4
    whole = self_intersections(v, t)
    assert len(whole)
    monkeypatch.setattr(chunks, "CHUNK", 7)
    assert np.array_equal(self_intersections(v, t), whole)


# -------------------------------------------------------------------- API

def test_max_pairs_and_has_self_intersections():
    v, t = torus(30, 12)
    v = v.copy()
    v[0] *= 0.4
    everything = as_set(self_intersections(v, t))
    assert len(everything) > 2
    some = as_set(self_intersections(v, t, max_pairs=2))
    assert len(some) == 2 and some <= everything
    assert has_self_intersections(v, t)


def test_empty_and_tiny_inputs():
    assert self_intersections(np.zeros((0, 3)), np.zeros((0, 3), dtype=int)).shape == (0, 2)
    assert self_intersections(np.eye(3), [[0, 1, 2]]).shape == (0, 2)
    assert not has_self_intersections(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))


def test_bad_input_is_rejected():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0], [0, 1, 0]])
    with pytest.raises(NonFiniteVertexError):
        self_intersections(v, [[0, 1, 2]])
    assert self_intersections(v, [[0, 1, 3]]).shape == (0, 2)  # unused vertex 2 is harmless
    with pytest.raises(BadFaceIndexError):
        self_intersections(v, [[0, 1, 4]])
    with pytest.raises(BadFaceIndexError):
        self_intersections(v, [[0, 1, -1]])
