"""Surgery on the connecting sheet (no bpy): cut selected face regions out
and grow new faces from their rims, as Hild grows a surface. The moves are
the paper's conclusion's, with TopMod's handles and the loop of its Fig. 18b.

A *region* is a set of connector faces forming a disk whose rim runs
between connector faces only. Every operation removes its regions' faces
and adds free vertices and quads from the rims, as a ``Cut``; ``cut_sheet``
applies one to a sheet (PolyMesh, Anchors), which is how its topology is
previewed (``preview.compare``) before Blender applies the same cut:

- ``handle``: a tube from one region's rim to the other's, leaving each
  along its normal on the side asked. On a two-sided sheet, the same side
  for both ends adds a handle; opposite sides make Dyck's loop, and the
  surface single-sided.
- ``hole``: the region opens into a new rim, bordered by a strip of quads.
- ``split``: a handle straight across between two regions that face each
  other (across a tunnel's inside: the tunnel splits into two branches).
- ``funnel``: the rim grows into a funnel that ends in a rim.
- ``bulb``: the rim grows into a closed bulb.

New rows of quads are about as long as the rim's edges (the paper's
"mostly quadrilaterals that all have about the same edge length").
"""

from dataclasses import dataclass

import numpy as np

from ..core.errors import listing
from ..core.mesh import HalfEdges, PolyMesh
from ..core.topology import classify, face_components
from . import tube as tubes
from .combine import Anchors


class SurgeryError(ValueError):
    """A selection the surgery cannot work on; the message says why and what to do."""


@dataclass
class Region:
    faces: np.ndarray
    #: the rim's vertices, in the direction the region's faces run along it
    rim: np.ndarray
    #: unit normal of the region, on the side the sheet's winding faces
    normal: np.ndarray
    #: mean length of the rim's edges
    edge: float


@dataclass
class Cut:
    #: faces of the sheet taken out
    remove: np.ndarray
    #: new free vertices
    points: np.ndarray
    #: new faces, indexing the sheet's vertices, then ``points``
    faces: list


def _submesh(mesh, faces):
    cv = np.concatenate([mesh.corner_verts[mesh.face_offsets[f]:mesh.face_offsets[f + 1]]
                         for f in faces])
    sizes = mesh.face_sizes[faces]
    return PolyMesh(mesh.vertices, cv, np.r_[0, np.cumsum(sizes)])


def regions(mesh: PolyMesh, selected, anchored=None) -> list[Region]:
    """The selected faces of ``mesh`` as regions (joined across edges), in the
    order of their lowest face. Raises ``SurgeryError`` for none selected, a
    region that is not a disk, or one whose rim runs along the sheet's border
    or touches another region. A border edge between two ``anchored``
    vertices (a mask) is no border: a feature's face is on its other side."""
    selected = np.unique(np.asarray(selected, dtype=np.int64))
    if not len(selected):
        raise SurgeryError("Select faces of the connector first (a patch of them per end)")
    he = HalfEdges.build(mesh)
    sheet = classify(he)
    label, n_groups = face_components(HalfEdges.build(_submesh(mesh, selected)))
    border = set(map(tuple, np.sort(he.edge_verts[he.edge_border], axis=1).tolist()))
    groups = [selected[label == k] for k in range(n_groups)]
    used = [set(np.unique(_submesh(mesh, g).corner_verts).tolist()) for g in groups]
    for i in range(len(groups)):
        for j in range(i + 1, len(groups)):
            if used[i] & used[j]:
                raise SurgeryError(f"The patches of faces {listing(groups[i])} and "
                                   f"{listing(groups[j])} touch: leave a face between them")
    out = []
    for faces in groups:
        own = classify(HalfEdges.build(_submesh(mesh, faces)))
        comp = own.components[0]
        if comp.borders != 1 or comp.euler != 1 or comp.sides != 2:
            raise SurgeryError(f"Faces {listing(faces)} are not a disk (b {comp.borders}, "
                               f"χ {comp.euler}): select a patch without holes")
        rim = np.asarray(comp.border_loops[0], dtype=np.int64)
        ends = np.sort(np.stack([rim, np.roll(rim, -1)], axis=1), axis=1).tolist()
        joined = np.zeros(len(rim), bool) if anchored is None else \
            anchored[rim] & anchored[np.roll(rim, -1)]
        if any(tuple(e) in border and not j for e, j in zip(ends, joined)):
            raise SurgeryError(f"Faces {listing(faces)} reach the connector's border: select "
                               "faces with connector faces all round them")
        out.append(_region(mesh, sheet, own.face_flip, faces, rim))
    inner = set(np.unique(_submesh(mesh, selected).corner_verts).tolist()) \
        - {v for r in out for v in r.rim.tolist()}
    others = np.setdiff1d(np.arange(mesh.n_faces), selected)
    if others.size and inner & set(np.unique(_submesh(mesh, others).corner_verts).tolist()):
        raise SurgeryError("A selected patch has a vertex inside it that other faces use "
                           "too: select a patch that only meets the rest along its rim")
    return out


def _region(mesh, sheet, local, faces, rim):
    """A region with its rim turned the way its faces run and its normal on
    the sheet's side (a two-sided sheet's winding, made consistent; ``local``:
    the faces to flip for the region's own)."""
    global_flip = sheet.face_flip[faces[0]] != local[0]
    sign = np.where(local != global_flip, -1.0, 1.0)
    normal = (mesh.vector_areas()[faces] * sign[:, None]).sum(axis=0)
    # a face along the rim's first edge: does it run rim[0] → rim[1], as turned?
    u, v = int(rim[0]), int(rim[1])
    for f, s in zip(faces.tolist(), sign.tolist()):
        ring = mesh.corner_verts[mesh.face_offsets[f]:mesh.face_offsets[f + 1]].tolist()
        if u not in ring:
            continue
        i = ring.index(u)
        if v in (ring[(i + 1) % len(ring)], ring[i - 1]):
            if (ring[(i + 1) % len(ring)] == v) != (s > 0):
                rim = rim[::-1].copy()
            break
    pts = mesh.vertices[rim]
    edge = float(np.linalg.norm(pts - np.roll(pts, -1, axis=0), axis=1).mean())
    length = np.linalg.norm(normal)
    if length < 1e-12:
        raise SurgeryError(f"Faces {listing(faces)} face no one way (their areas cancel): "
                           "select a flatter patch")
    return Region(faces, rim, normal / length, edge)


def _rows(length, edge):
    return max(1, int(round(abs(length) / max(edge, 1e-12))))


def _ring_faces(lo, hi):
    """Quads from ring ``lo`` to ring ``hi`` (index arrays of equal length),
    running along ``lo`` as a region's faces run along its rim."""
    n = len(lo)
    return [[int(lo[i]), int(lo[(i + 1) % n]), int(hi[(i + 1) % n]), int(hi[i])]
            for i in range(n)]


def _grow(mesh, region, shapes):
    """Rings of new vertices from the rim, ``shapes`` giving each ring's
    points from the rim's; returns the cut (the rings joined by quads) and
    the last ring's indices."""
    n_old = mesh.n_vertices
    rim = region.rim
    points, faces, lo = [], [], rim
    for k, shape in enumerate(shapes):
        ring = n_old + k * len(rim) + np.arange(len(rim))
        points.append(shape)
        faces += _ring_faces(lo, ring)
        lo = ring
    return Cut(region.faces, np.vstack(points), faces), lo


def hole(mesh: PolyMesh, selected, width: float = 0.3, anchored=None) -> Cut:
    """Open the region into a new rim inside a strip of quads, its width
    ``width`` of the way from the region's rim to its middle (b + 1)."""
    (region,) = _one(mesh, selected, "Punch Hole", anchored)
    pts = mesh.vertices[region.rim]
    middle = pts.mean(axis=0)
    cut, _ = _grow(mesh, region, [pts + width * (middle - pts)])
    return cut


def funnel(mesh: PolyMesh, selected, side: int = 1, length: float = 1.0,
           flare: float = 0.5, anchored=None) -> Cut:
    """Grow the region's rim along its normal (``side`` +1 or -1) by ``length``
    into a funnel whose open end is ``1 + flare`` times as wide (b + 1)."""
    (region,) = _one(mesh, selected, "Grow Funnel", anchored)
    pts = mesh.vertices[region.rim]
    middle = pts.mean(axis=0)
    rows = _rows(length, region.edge)
    way = side * length * region.normal
    shapes = [middle + (pts - middle) * (1 + flare * t) + t * way
              for t in np.arange(1, rows + 1) / rows]
    cut, _ = _grow(mesh, region, shapes)
    return cut


def bulb(mesh: PolyMesh, selected, side: int = 1, length: float = 1.0,
         radius: float = 1.5, anchored=None) -> Cut:
    """Grow the region's rim along its normal into a closed bulb ``length``
    high, widest at ``radius`` times the rim's width, capped by one face
    (the topology stays as it was)."""
    (region,) = _one(mesh, selected, "Grow Bulb", anchored)
    pts = mesh.vertices[region.rim]
    middle = pts.mean(axis=0)
    rows = max(2, _rows(length, region.edge))
    way = side * length * region.normal
    # the profile: a neck widening to ``radius``, closing towards the top
    ts = np.arange(1, rows + 1) / (rows + 1)
    shapes = [middle + (pts - middle) * (1 + (radius - 1) * np.sin(np.pi * t))
              * np.sqrt(1 - t ** 2) + t * way for t in ts]
    cut, last = _grow(mesh, region, shapes)
    cut.faces.append([int(v) for v in last])
    return cut


def handle(mesh: PolyMesh, selected, side_a: int = 1, side_b: int = 1,
           rows: int | None = None, anchored=None) -> Cut:
    """A tube from the first region's rim to the second's, leaving the first
    along its normal on ``side_a`` (+1 or -1) and entering the second from
    ``side_b``. The rims need as many vertices each. ``anchored``: see
    ``regions`` (so for every operation)."""
    found = regions(mesh, selected, anchored)
    if len(found) != 2:
        raise SurgeryError(f"Add Handle joins two patches of faces; {len(found)} are "
                           "selected: select two that do not touch")
    a, b = found
    if len(a.rim) != len(b.rim):
        raise SurgeryError(f"The patches' rims have {len(a.rim)} and {len(b.rim)} vertices: "
                           "select patches with rims of as many vertices")
    loop_a, loop_b = mesh.vertices[a.rim], mesh.vertices[b.rim]
    t = tubes.tube(loop_a, side_a * a.normal, loop_b, side_b * b.normal, rows=rows)
    # the tube's vertices: the first rim, the second in the order matched, then its own
    index = np.r_[a.rim, b.rim[t.order], mesh.n_vertices + np.arange(len(t.inner))]
    faces = [[int(index[v]) for v in f] for f in t.faces]
    return Cut(np.r_[a.faces, b.faces], t.inner.reshape(-1, 3), faces)


def split(mesh: PolyMesh, selected, rows: int | None = None, anchored=None) -> Cut:
    """Split a tunnel: a tube straight across from one region to the other,
    each end on the side that faces the other region. Two patches facing each
    other across a tunnel's inside make it two branches that recombine round
    the new tube (on a two-sided surface, a handle more)."""
    found = regions(mesh, selected, anchored)
    if len(found) != 2:
        raise SurgeryError(f"Split Tunnel joins two patches of faces facing each other across "
                           f"the tunnel; {len(found)} are selected apart: select two")
    a, b = found
    middle_a, middle_b = mesh.vertices[a.rim].mean(axis=0), mesh.vertices[b.rim].mean(axis=0)
    side_a = 1 if a.normal @ (middle_b - middle_a) >= 0 else -1
    side_b = 1 if b.normal @ (middle_a - middle_b) >= 0 else -1
    return handle(mesh, selected, side_a, side_b, rows, anchored)


def _one(mesh, selected, what, anchored):
    found = regions(mesh, selected, anchored)
    if len(found) != 1:
        raise SurgeryError(f"{what} works on one patch of faces; {len(found)} are selected "
                           "apart: select one")
    return found


def cut_sheet(sheet, cut: Cut):
    """The sheet (PolyMesh, Anchors) after ``cut``: its faces taken out, the
    new free vertices and faces added, vertices no face uses any more
    dropped. Returns (PolyMesh, Anchors)."""
    mesh, anchors = sheet
    keep = np.ones(mesh.n_faces, dtype=bool)
    keep[cut.remove] = False
    sizes = np.r_[mesh.face_sizes[keep], [len(f) for f in cut.faces]].astype(np.int64)
    corners = np.r_[mesh.corner_verts[np.repeat(keep, mesh.face_sizes)],
                    np.array([v for f in cut.faces for v in f], dtype=np.int64)]
    points = np.vstack([mesh.vertices, cut.points.reshape(-1, 3)])
    more = Anchors.free(len(cut.points))
    full = Anchors(np.r_[anchors.feature, more.feature], np.r_[anchors.port, more.port],
                   np.r_[anchors.fraction, more.fraction])
    used = np.zeros(len(points), dtype=bool)
    used[corners] = True
    new_index = np.cumsum(used) - 1
    return (PolyMesh(points[used], new_index[corners], np.r_[0, np.cumsum(sizes)]),
            Anchors(full.feature[used], full.port[used], full.fraction[used]))
