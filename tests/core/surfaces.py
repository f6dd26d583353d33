"""Embedded test surfaces of known topology, built by gluing quads.

The general one is a *disk with bands*: every compact surface with a border
is a disk with ribbons glued to arcs of its rim, each ribbon flat or with a
half-twist, plus holes punched into the disk. The disk is a flat strip; each
band rises to its own height before it crosses over the others, so nothing
intersects, and the expected b, s and χ follow from the gluing alone
(``expected``), independently of the mesh code under test. Closed surfaces
(torus, sphere) and twisted rings come from parametric grids.
"""

from dataclasses import dataclass

import numpy as np

from blender_manifold_addon.core.mesh import PolyMesh


@dataclass
class Surface:
    mesh: PolyMesh
    euler: int
    borders: int
    sides: int
    components: int = 1
    genus: int = None

    def __post_init__(self):
        if self.genus is None:
            self.genus = (2 - self.euler - self.borders) // self.sides


@dataclass
class BandSpec:
    start: int      # slot index on the disk's top edge
    end: int        # slot index, > start
    twisted: bool


def _left(d):
    left = np.cross([0.0, 0.0, 1.0], d)
    return left / np.linalg.norm(left)


def disk_with_bands(bands, holes=(), top_steps=2):
    """Strip of quads along x (3 rows), bands glued to slots of its top edge
    (slot s is the edge from x = 2s+1 to 2s+2 at y = 1), holes punched into
    the middle row at slots ``holes``."""
    slots = [s for b in bands for s in (b.start, b.end)]
    assert len(set(slots)) == len(slots), "each slot takes one band end"
    length = 2 * (max(slots + list(holes) + [0]) + 1) + 1
    nx, ny = length + 1, 4
    disk = np.array([[i, j - 2.0, 0.0] for i in range(nx) for j in range(ny)])

    def dv(i, j):
        return i * ny + j

    skip = {(2 * h + 1, 1) for h in holes}
    faces = [[dv(i, j), dv(i + 1, j), dv(i + 1, j + 1), dv(i, j + 1)]
             for i in range(length) for j in range(3) if (i, j) not in skip]
    points = [disk]
    n_points = len(disk)
    for k, band in enumerate(bands):
        z = 2.0 * (k + 1)
        xp, xq = 2 * band.start + 1.5, 2 * band.end + 1.5
        top = [(x, 6.0, z) for x in np.linspace(xp, xq, top_steps * (band.end - band.start) + 1)]
        centre = np.array([(xp, 2.0, 0.0), (xp, 3.0, z), (xp, 4.5, z)] + top
                          + [(xq, 4.5, z), (xq, 3.0, z), (xq, 2.0, 0.0)])
        full = np.vstack([[xp, 1.0, 0.0], centre, [xq, 1.0, 0.0]])
        d = np.gradient(full, axis=0)[1:-1]
        # half-twist spread over the top: rotate the width about the path
        n_top = len(top)
        first = 3
        angle = np.zeros(len(centre))
        if band.twisted:
            angle[first:first + n_top] = np.linspace(0.0, np.pi, n_top)
            angle[first + n_top:] = np.pi
        rails = []
        for c, di, a in zip(centre, d, angle):
            t = di / np.linalg.norm(di)
            w = _left(di)
            w = np.cos(a) * w + np.sin(a) * np.cross(t, w)
            rails.append((c + 0.5 * w, c - 0.5 * w))
        ids = []
        for r0, r1 in rails:
            points.append(np.array([r0, r1]))
            ids.append((n_points, n_points + 1))
            n_points += 2
        p0, p1 = band.start, band.end
        begin = (dv(2 * p0 + 1, 3), dv(2 * p0 + 2, 3))
        # planar U-turn keeps the left rail on the left: it lands on the
        # slot's right end; a half-twist swaps the rails
        finish = (dv(2 * p1 + 1, 3), dv(2 * p1 + 2, 3)) if band.twisted else \
            (dv(2 * p1 + 2, 3), dv(2 * p1 + 1, 3))
        chain = [begin] + ids + [finish]
        for (a0, a1), (b0, b1) in zip(chain[:-1], chain[1:]):
            faces.append([a0, b0, b1, a1])
    mesh = PolyMesh.from_faces(np.vstack(points), faces)
    return Surface(mesh, euler=1 - len(holes) - len(bands),
                   borders=len(holes) + _rim_count(bands), sides=1 if any(
                       b.twisted for b in bands) else 2)


def _rim_count(bands):
    """Border loops of a disk with bands, traced on the gluing pattern alone:
    slot ends joined by free arcs of the disk rim and by the bands' edges."""
    ends = sorted(s for b in bands for s in (b.start, b.end))
    if not ends:
        return 1
    # node 2s is the left end of slot s, 2s+1 its right end
    link = {}
    for s, s_next in zip(ends, ends[1:] + ends[:1]):
        link.setdefault(2 * s + 1, []).append(2 * s_next)   # free arc of the rim
        link.setdefault(2 * s_next, []).append(2 * s + 1)
    for b in bands:
        pairs = [(2 * b.start, 2 * b.end), (2 * b.start + 1, 2 * b.end + 1)] if b.twisted \
            else [(2 * b.start, 2 * b.end + 1), (2 * b.start + 1, 2 * b.end)]
        for u, v in pairs:
            link.setdefault(u, []).append(v)
            link.setdefault(v, []).append(u)
    seen, loops = set(), 0
    for node in link:
        if node in seen:
            continue
        loops += 1
        stack = [node]
        while stack:
            u = stack.pop()
            if u not in seen:
                seen.add(u)
                stack.extend(link[u])
    return loops


def twisted_ring(half_twists, around=40, across=4, radius=2.0, width=1.0):
    """A ribbon around a circle with ``half_twists`` half-twists: an annulus
    when even, a Möbius band when odd."""
    pts = []
    for i in range(around):
        t = 2 * np.pi * i / around
        a = half_twists * t / 2
        for s in np.linspace(-width / 2, width / 2, across + 1):
            r = radius + s * np.cos(a)
            pts.append([r * np.cos(t), r * np.sin(t), s * np.sin(a)])
    n = across + 1
    faces = []
    for i in range(around):
        for j in range(across):
            if i + 1 < around:
                faces.append([i * n + j, (i + 1) * n + j, (i + 1) * n + j + 1, i * n + j + 1])
            else:
                # after a full turn the width has turned half_twists * 180°
                k0, k1 = (across - j, across - j - 1) if half_twists % 2 else (j, j + 1)
                faces.append([i * n + j, k0, k1, i * n + j + 1])
    odd = half_twists % 2 == 1
    return Surface(PolyMesh.from_faces(np.array(pts), faces), euler=0,
                   borders=1 if odd else 2, sides=1 if odd else 2)


def torus(around=24, across=12, radius=2.0, tube=0.7):
    u = 2 * np.pi * np.arange(around) / around
    v = 2 * np.pi * np.arange(across) / across
    uu, vv = np.meshgrid(u, v, indexing="ij")
    pts = np.stack([(radius + tube * np.cos(vv)) * np.cos(uu),
                    (radius + tube * np.cos(vv)) * np.sin(uu),
                    tube * np.sin(vv)], axis=-1).reshape(-1, 3)

    def idx(i, j):
        return (i % around) * across + (j % across)

    faces = [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)]
             for i in range(around) for j in range(across)]
    return Surface(PolyMesh.from_faces(pts, faces), euler=0, borders=0, sides=2)


def cube_sphere():
    """The six faces of a cube: a sphere."""
    pts = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
    faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
    return Surface(PolyMesh.from_faces(pts, faces), euler=2, borders=0, sides=2)


def union(a, b, shift=(0.0, 0.0, -20.0)):
    """Two surfaces side by side as one mesh of two components."""
    faces = a.mesh.faces() + [[v + a.mesh.n_vertices for v in f] for f in b.mesh.faces()]
    pts = np.vstack([a.mesh.vertices, b.mesh.vertices + np.asarray(shift)])
    return Surface(PolyMesh.from_faces(pts, faces), a.euler + b.euler, a.borders + b.borders,
                   min(a.sides, b.sides), a.components + b.components, a.genus + b.genus)


def random_rigid(mesh, rng):
    """Rotate, scale and move a mesh at random (topology must not care)."""
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return PolyMesh(mesh.vertices @ q.T * rng.uniform(0.5, 2.0) + rng.normal(size=3),
                    mesh.corner_verts, mesh.face_offsets)


def klein_bottle(around=16, across=9, radius=2.0):
    """The figure-8 immersion of a Klein bottle (it passes through itself, so
    it is for topology, not for solids): a grid whose last column is glued to
    the first upside down, (u + 2π, v) ~ (u, −v). ``across`` odd keeps the
    double circle of the immersion off the grid's vertices."""
    u = 2 * np.pi * np.arange(around) / around
    v = 2 * np.pi * np.arange(across) / across
    uu, vv = np.meshgrid(u, v, indexing="ij")
    r = radius + np.cos(uu / 2) * np.sin(vv) - np.sin(uu / 2) * np.sin(2 * vv)
    pts = np.stack([r * np.cos(uu), r * np.sin(uu),
                    np.sin(uu / 2) * np.sin(vv) + np.cos(uu / 2) * np.sin(2 * vv)],
                   axis=-1).reshape(-1, 3)

    def idx(i, j):
        return (i % around) * across + ((-j if i == around else j) % across)

    faces = [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)]
             for i in range(around) for j in range(across)]
    return Surface(PolyMesh.from_faces(pts, faces), euler=0, borders=0, sides=1)


def projective_plane(n=4):
    """A projective plane: the quad sphere of a cube with n × n quads a side,
    each point glued to its antipode (one face of each antipodal pair kept),
    placed by the cross-cap map (xy, xz, y² − z²), which antipodes share."""
    g = np.linspace(-1.0, 1.0, n + 1)
    pts, faces = {}, []

    def point(p):
        key = tuple(np.round(p, 9))
        antipode = tuple(np.round(-np.asarray(p), 9))
        return pts.setdefault(antipode if antipode in pts else key, len(pts))

    for axis in range(3):
        for sign in (-1.0, 1.0):
            for i in range(n):
                for j in range(n):
                    quad = []
                    for a, b in ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)):
                        p = np.empty(3)
                        p[axis], p[(axis + 1) % 3], p[(axis + 2) % 3] = sign, g[a], g[b]
                        quad.append(p)
                    corners = quad if sign > 0 else quad[::-1]  # outward on both sides
                    faces.append([point(p) for p in corners])
    # the antipodal face of each face is the same face: keep each once
    kept = {}
    for f in faces:
        kept.setdefault(frozenset(f), f)
    key_of = sorted(pts, key=pts.get)
    on_sphere = np.array(key_of) / np.linalg.norm(key_of, axis=1, keepdims=True)
    x, y, z = on_sphere.T
    placed = np.stack([x * y, x * z, y * y - z * z], axis=1) + 0.05 * on_sphere ** 2
    return Surface(PolyMesh.from_faces(placed, list(kept.values())), euler=1, borders=0, sides=1)


def fan_and_pentagon():
    """Seven triangles round one vertex and a pentagon: n-gons, valence 7 and 2."""
    ring = [(np.cos(a), np.sin(a), 0.0) for a in np.linspace(0, 2 * np.pi, 8)[:-1]]
    points = [(0.0, 0.0, 0.3)] + ring + [(2.0, 0.5, 0.0), (2.2, 1.2, 0.0), (1.4, 1.6, 0.0)]
    faces = [[0, 1 + i, 1 + (i + 1) % 7] for i in range(7)] + [[1, 8, 9, 10, 2]]
    return PolyMesh.from_faces(np.array(points), faces)
