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
#: rows along each stub: two long ones keep the stub's bend into the disk
#: wider than the wall
STUB_ROWS = 2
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
        obj = s.feature(KIND, name=f"Disk {n + 1}", location=tuple(mid), matrix=frame,
                        rings=STUB_ROWS, **disk)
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
        s.tube(obj_a, forward, obj_b, back, out_a=way_a[forward], out_b=way_b[back])
