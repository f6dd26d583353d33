"""Platonic Dyck clusters (section 9): shared construction.

A 4-stub Dyck disk stands at every edge of a polyhedron, in the plane of
the edge and the centre, so that round each polyhedron vertex the disks fan
out like the pages of a book round the axis centre → vertex. The disk's
stubs sit at the corners of a square with two sides along the edge: near
each end of its edge it has one stub on each side, and one of them faces
the next page round that vertex, the other the previous page. Between two
neighbouring pages a curved tube joins the stub of one that faces the other
to the other's stub that faces back: a ring of k tubes round each vertex of
valence k, like a truncated corner. (Stubs of one disk keep one hand, so
the tube runs from the stub farther from the vertex's axis to the nearer
one, and each ring turns like a pinwheel.)

Sidedness: at a vertex, call a disk's normal positive if it turns
anticlockwise round the vertex's axis (seen from outside). A tube leaves one
page's anticlockwise side and enters the next page's clockwise side, so an
orientation carries across it only if it is positive on one of the two
disks and negative on the other: it must alternate round the ring. Round a
vertex of odd valence it cannot: single-sided. With even valence everywhere
it depends on how the rings fit together (a disk's normal turns
anticlockwise round one end of its edge and clockwise round the other); the
core's classifier decides.

Topology, for N disks: each disk is χ = -3 with 5 borders (its rim and four
stub ends); the 2N tubes are annuli (χ = 0) closing all 4N stub ends. So
χ = -3N and b = N (the rims), and formula (1) gives genus (2 + 2N) / s:
2N + 2 single-sided, N + 1 two-sided. The paper says "the genus ... is
always one higher than the number of disks": it counts handles,
(2 - χ - b) / 2 = N + 1, whatever the sidedness.
"""

import numpy as np

from ..modeling import Sculpt

KIND = "dyck_disk4"
STUBS = ("stub_1_up", "stub_2_down", "stub_3_down", "stub_4_up")


def expect(disks, sides):
    """EXPECT for a cluster of ``disks`` disks (formula (1))."""
    return {"borders": disks, "sides": sides, "euler": -3 * disks,
            "genus": (2 + 2 * disks) // sides}


def paper(disks, sides=None):
    """What the paper states: the genus, which it counts as handles,
    (2 - χ - b) / 2 = N + 1 (half of formula (1)'s genus when single-sided),
    a puncture per disk rim, and the sidedness where it says it."""
    stated = {"genus": disks + 1, "borders": disks}
    if sides:
        stated["sides"] = sides
    return stated


def edges(vertices):
    """The polyhedron's edges: the vertex pairs at the shortest distance."""
    v = np.asarray(vertices, dtype=np.float64)
    d = np.linalg.norm(v[:, None] - v[None], axis=2)
    shortest = d[d > 1e-9].min()
    return [(a, b) for a in range(len(v)) for b in range(a + 1, len(v))
            if abs(d[a, b] - shortest) < 1e-6 * shortest]


def unit(v):
    return v / np.linalg.norm(v)


def page_frame(a, b):
    """The disk's axes for edge a→b: x along the edge, y away from the
    centre in the plane of the edge and the centre, z its normal."""
    x = unit(b - a)
    mid = (a + b) / 2
    y = unit(mid - x * (mid @ x))
    return np.column_stack([x, y, np.cross(x, y)])


def untwisted(points_a, points_b):
    """Loop b's points reordered to match each point of loop a with the one
    across from it, so the tube between them does not twist: the cyclic
    order, either way round, whose offsets from the loops' centres, seen
    along the tube's axis, agree best. Returns the slots of loop b."""
    ca, cb = points_a.mean(axis=0), points_b.mean(axis=0)
    axis = unit(cb - ca)
    oa = points_a - ca
    oa -= np.outer(oa @ axis, axis)
    ob = points_b - cb
    ob -= np.outer(ob @ axis, axis)
    n = len(points_b)
    orders = [np.roll(np.arange(n)[::step], -shift) for step in (1, -1) for shift in range(n)]
    return min(orders, key=lambda order: np.square(oa - ob[order]).sum())


def turn(u, v):
    """The smallest rotation taking unit vector u to unit vector v."""
    axis = np.cross(u, v)
    sin, cos = np.linalg.norm(axis), u @ v
    if sin < 1e-12:
        return np.eye(3)
    k = np.cross(np.eye(3), axis / sin)
    return np.eye(3) + sin * k + (1 - cos) * (k @ k)


def tube(s, obj_a, port_a, dir_a, obj_b, port_b, dir_b):
    """A curved tube from one stub end to another: its centre line is the
    cubic that leaves each stub along the stub's axis (``dir_a``, ``dir_b``:
    unit vectors out of the stubs), its cross-sections the two end circles
    turned along with the line and blended. (A ``band`` runs straight from
    end to end, which kinks at both stubs when they do not face each other.)"""
    a, b = s.port_points(obj_a, port_a), s.port_points(obj_b, port_b)
    order = untwisted(a, b)
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    # tangents of the length that makes the cubic a circular arc where the
    # ends allow one: 2 tan(θ/4) / sin(θ/2) times the chord, θ the turn
    turning = np.arccos(np.clip(dir_a @ -dir_b, -1.0, 1.0))
    arc = 2 * np.tan(turning / 4) / np.sin(turning / 2) if turning > 1e-6 else 1.0
    reach = arc * np.linalg.norm(cb - ca)

    def centre(t):
        h = np.array([2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2,
                      t**3 - t**2])
        return h @ np.array([ca, reach * dir_a, cb, reach * -dir_b])

    def tangent(t):
        return unit(centre(t + 1e-4) - centre(t - 1e-4))

    n = len(a)
    edge = np.linalg.norm(a - np.roll(a, 1, axis=0), axis=1).mean()
    length = sum(np.linalg.norm(centre((k + 1) / 32) - centre(k / 32)) for k in range(32))
    # square quads: rows as long as the loops' edges
    rows = max(3, round(length / edge))
    points = [s.on_port(obj_a, port_a, k) for k in range(n)]
    points += [s.on_port(obj_b, port_b, int(k)) for k in order]
    for r in range(1, rows):
        t = r / rows
        ring = ((1 - t) * (a - ca) @ turn(dir_a, tangent(t)).T
                + t * (b[order] - cb) @ turn(-dir_b, tangent(t)).T)
        points += list(centre(t) + ring)
    grid = [np.arange(n), *(2 * n + (r - 1) * n + np.arange(n) for r in range(1, rows)),
            n + np.arange(n)]
    faces = [[int(lo[k]), int(lo[(k + 1) % n]), int(hi[(k + 1) % n]), int(hi[k])]
             for lo, hi in zip(grid, grid[1:]) for k in range(n)]
    s.patch(points, faces)


def cluster(name, vertices, *, levels, mm_per_unit, thickness_mm=2.0, **disk):
    """The sculpture: a ``dyck_disk4`` (parameters ``disk``) on every edge of
    the polyhedron with these vertices, and a ring of tubes round every
    vertex. Returns the collection."""
    v = np.asarray(vertices, dtype=np.float64)
    s = Sculpt(name, levels=levels, thickness_mm=thickness_mm, mm_per_unit=mm_per_unit)
    pages = {k: [] for k in range(len(v))}
    for n, (a, b) in enumerate(edges(v)):
        frame = page_frame(v[a], v[b])
        mid = (v[a] + v[b]) / 2
        obj = s.feature(KIND, name=f"Disk {n + 1}", location=tuple(mid), matrix=frame, **disk)
        ends = {port: s.port_points(obj, port).mean(axis=0) for port in STUBS}
        for k in (a, b):
            pages[k].append((obj, mid, frame[:, 2], ends))
    for k, around in pages.items():
        ring(s, v[k], around)
    return s.collection


def ring(s, vertex, pages):
    """Tubes round ``vertex`` between neighbouring pages (each: the disk, its
    centre, its normal and its stub ends' centres)."""
    axis = unit(vertex)
    u = unit(np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0]))
    w = np.cross(axis, u)
    # anticlockwise round the axis, seen from outside
    pages = sorted(pages, key=lambda p: np.arctan2(p[1] @ w, p[1] @ u))
    facing = []
    for obj, mid, normal, ends in pages:
        near = sorted(ends, key=lambda port: np.linalg.norm(ends[port] - vertex))[:2]
        # each near stub leaves the disk along +normal or -normal; the one
        # whose way agrees with the turn round the axis faces the next page
        way = {port: normal * np.sign((ends[port] - mid) @ normal) for port in near}
        ahead = np.cross(axis, mid)
        forward = max(near, key=lambda port: way[port] @ ahead)
        back = min(near, key=lambda port: way[port] @ ahead)
        facing.append((obj, forward, back, way))
    for (obj_a, forward, _, way_a), (obj_b, _, back, way_b) in zip(facing,
                                                                   facing[1:] + facing[:1]):
        tube(s, obj_a, forward, way_a[forward], obj_b, back, way_b[back])
