"""Gathering a sculpture's parts into one control mesh (no bpy).

Features bring their evaluated meshes and ports; the connecting mesh brings
its faces and, per vertex, an optional *anchor* (feature id, port, fraction
along the port). An anchored connector vertex *is* the feature vertex it
names, so the connecting mesh stays attached like a rubber sheet however the
feature moves or changes resolution; free vertices inside the sheet move
with it (``sheet.follow``), free border vertices keep their place. The
whole piece is then copied by each element of the symmetry group and the
copies are welded where their borders meet; a feature the group maps onto
itself (on the axis) is kept once, one that some elements map onto itself
(centred on a mirror, say) once per coset of those, and every copy of the
sheet joins it. A mirror's copy of the sheet is wound back, so that the
copies' windings agree along the seams.

Every vertex and face of the result remembers where it came from, so an
error in the combined mesh can be reported (and selected) on the artist's
own objects.
"""

from dataclasses import dataclass

import numpy as np

from ..core.errors import MeshError, listing
from ..core.mesh import PolyMesh
from ..core.weld import merge_targets
from .sheet import follow

#: symmetry seams weld within this fraction of the sculpture's size
SEAM_TOLERANCE = 1e-6


@dataclass
class Part:
    """One object's contribution, in world space."""
    name: str
    mesh: PolyMesh
    uid: int = 0
    port: np.ndarray = None
    port_index: np.ndarray = None


@dataclass
class Anchors:
    """Per connector vertex: feature uid (0 = free), port number, fraction."""
    feature: np.ndarray
    port: np.ndarray
    fraction: np.ndarray

    @classmethod
    def free(cls, n):
        """``n`` vertices anchored nowhere."""
        return cls(np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n))


class AnchorError(MeshError):
    """Connector vertices whose anchors cannot be resolved."""
    element = "vertex"

    def __init__(self, connector, vertices, why):
        self.object = connector
        super().__init__(f"{connector}: connector vertices {listing(vertices)} {why}", vertices)


@dataclass
class Assembly:
    mesh: PolyMesh
    #: per vertex / face: (part number, index in that part, symmetry copy)
    vertex_origin: np.ndarray
    face_origin: np.ndarray
    parts: list
    #: where each connector vertex is now: its feature vertex if anchored, else its own place
    connector_positions: np.ndarray = None

    def describe_vertices(self, indices):
        """Where combined vertices came from, for messages."""
        return [f"{self.parts[p].name} vertex {i}" + (f" (copy {c})" if c else "")
                for p, i, c in self.vertex_origin[np.asarray(indices, dtype=np.int64)]]

    def describe_faces(self, indices):
        return [f"{self.parts[p].name} face {i}" + (f" (copy {c})" if c else "")
                for p, i, c in self.face_origin[np.asarray(indices, dtype=np.int64)]]


def port_vertices(part, number):
    """The part's vertices on port ``number``, in port order."""
    on = np.flatnonzero(part.port == number)
    return on[np.argsort(part.port_index[on])]


def resolve_anchors(features, connector, anchors):
    """Index into the features' concatenated vertices for each connector vertex
    (-1 for free ones). Raises ``AnchorError`` naming the connector vertices
    whose feature or port is gone, or whose anchors collapsed onto one vertex."""
    offsets = np.cumsum([0] + [f.mesh.n_vertices for f in features])
    by_uid = {f.uid: k for k, f in enumerate(features)}
    target = np.full(connector.mesh.n_vertices, -1, dtype=np.int64)
    anchored = np.flatnonzero(anchors.feature != 0)
    lost = [v for v in anchored if int(anchors.feature[v]) not in by_uid]
    if lost:
        raise AnchorError(connector.name, lost, "are anchored to a feature that no longer exists")
    for uid in np.unique(anchors.feature[anchored]):
        k = by_uid[int(uid)]
        mine = anchored[anchors.feature[anchored] == uid]
        for number in np.unique(anchors.port[mine]):
            verts = mine[anchors.port[mine] == number]
            ring = port_vertices(features[k], number)
            if not len(ring):
                raise AnchorError(connector.name, verts,
                                  f"are anchored to port {int(number)} of {features[k].name}, "
                                  "which has no such port")
            # nearest vertex of the port at the same fraction of the way round
            slot = np.rint(anchors.fraction[verts] * len(ring)).astype(np.int64) % len(ring)
            target[verts] = offsets[k] + ring[slot]
    _check_collapsed_faces(connector, target)
    return target


def _check_collapsed_faces(connector, target):
    """Several connector vertices may share a feature vertex, but not within
    one face: that face would collapse (a feature lost segments, say)."""
    mesh = connector.mesh
    mapped = np.where(target >= 0, target, -1 - np.arange(mesh.n_vertices))[mesh.corner_verts]
    faces = mesh.corner_faces
    order = np.lexsort((mapped, faces))
    same = (faces[order][1:] == faces[order][:-1]) & (mapped[order][1:] == mapped[order][:-1])
    dup = order[1:][same]
    if len(dup):
        faces = np.unique(mesh.corner_faces[dup])
        verts = np.unique(mesh.corner_verts[np.isin(mesh.corner_faces, faces) & (target[
            mesh.corner_verts] >= 0)])
        raise AnchorError(connector.name, verts,
                          f"are anchored so that faces {listing(faces)} of the connector "
                          "collapse onto one feature vertex (did a feature lose segments?)")


def combine(features, connector=None, anchors=None, symmetry=(np.eye(3),), weld_features=False,
            gaps=False):
    """One PolyMesh from features, an anchored connector and symmetry copies.
    ``weld_features`` merges feature border vertices that coincide, so
    modules placed edge to edge become one surface (the paper's section 10).
    ``gaps`` lets free connector vertices lie on other border vertices
    unjoined (an error otherwise): the state a preview starts from before
    they are anchored."""
    parts = list(features) + ([connector] if connector is not None else [])
    n_feat = sum(f.mesh.n_vertices for f in features)
    points = [f.mesh.vertices for f in features]
    corners = []
    offsets = []
    vorigin, forigin = [], []
    base = 0
    for k, f in enumerate(features):
        corners.append(f.mesh.corner_verts + base)
        offsets.append(f.mesh.face_sizes)
        vorigin.append(np.stack([np.full(f.mesh.n_vertices, k), np.arange(f.mesh.n_vertices),
                                 np.zeros(f.mesh.n_vertices, np.int64)], axis=1))
        forigin.append(np.stack([np.full(f.mesh.n_faces, k), np.arange(f.mesh.n_faces),
                                 np.zeros(f.mesh.n_faces, np.int64)], axis=1))
        base += f.mesh.n_vertices
    if connector is not None:
        c = connector.mesh
        target = resolve_anchors(features, connector, anchors) if anchors is not None \
            else np.full(c.n_vertices, -1, np.int64)
        anchored = target >= 0
        free = np.flatnonzero(~anchored)
        # the sheet stretches with its anchors; with symmetry its free border
        # vertices may be seams where copies weld, so they stay put
        feature_points = np.concatenate(points) if points else np.zeros((0, 3))
        fixed = border_vertices(c) if len(symmetry) > 1 else np.zeros(c.n_vertices, bool)
        moves = follow(c, anchored, feature_points[target[anchored]] - c.vertices[anchored],
                       fixed)
        target[free] = n_feat + np.arange(len(free))
        points.append(c.vertices[free] + moves[free])
        connector_positions = np.concatenate(points)[target]
        corners.append(target[c.corner_verts])
        offsets.append(c.face_sizes)
        k = len(features)
        vorigin.append(np.stack([np.full(len(free), k), free, np.zeros(len(free), np.int64)],
                                axis=1))
        forigin.append(np.stack([np.full(c.n_faces, k), np.arange(c.n_faces),
                                 np.zeros(c.n_faces, np.int64)], axis=1))
    piece = PolyMesh(np.concatenate(points) if points else np.zeros((0, 3)),
                     np.concatenate(corners) if corners else np.zeros(0, np.int64),
                     np.concatenate([[0], np.cumsum(np.concatenate(offsets))])
                     if offsets else np.zeros(1, np.int64))
    vorigin = np.concatenate(vorigin) if vorigin else np.zeros((0, 3), np.int64)
    forigin = np.concatenate(forigin) if forigin else np.zeros((0, 3), np.int64)
    if connector is not None and not gaps:
        _check_gaps(piece, vorigin, len(features), connector.name)
    if weld_features:
        piece, vorigin = weld(piece, vorigin, border_vertices(piece) & (vorigin[:, 0] < len(features)))
    kept = {k: distinct_copies(f.mesh.vertices, symmetry) for k, f in enumerate(features)}
    mesh, vorigin, forigin = replicate(piece, vorigin, forigin, symmetry,
                                       {k: c for k, c in kept.items() if not c.all()})
    return Assembly(mesh, vorigin, forigin, parts,
                    connector_positions if connector is not None else None)


def _check_gaps(piece, vorigin, connector_part, name):
    """Free connector vertices on top of another border vertex: the artist
    meant them to be joined, but the surface would stay open there."""
    border = border_vertices(piece)
    size = max(np.ptp(piece.vertices, axis=0).max(), 1e-12) if piece.n_vertices else 1.0
    target = merge_targets(piece.vertices, border, SEAM_TOLERANCE * size)
    moved = np.flatnonzero(target != np.arange(piece.n_vertices))
    pairs = np.c_[moved, target[moved]]
    mine = (vorigin[pairs, 0] == connector_part).any(axis=1)
    if mine.any():
        verts = np.unique(vorigin[pairs[mine]][vorigin[pairs[mine], 0] == connector_part][:, 1])
        raise AnchorError(name, verts, "lie on a border of the surface but are not joined to "
                                       "it: the surface has a gap there (anchor them to the "
                                       "feature, or merge them)")


def border_vertices(mesh):
    """Vertices on an edge used by a single face (seams can only be there)."""
    nxt = mesh.next_corner()
    a, b = mesh.corner_verts, mesh.corner_verts[nxt]
    keys = np.minimum(a, b) * np.int64(max(mesh.n_vertices, 1)) + np.maximum(a, b)
    uniq, counts = np.unique(keys, return_counts=True)
    once = np.isin(keys, uniq[counts == 1])
    mask = np.zeros(mesh.n_vertices, dtype=bool)
    mask[a[once]] = True
    mask[b[once]] = True
    return mask


def weld(mesh, vorigin, selected):
    """Merge selected vertices that coincide (within SEAM_TOLERANCE of the
    mesh's size) into the lowest-numbered one."""
    size = max(np.ptp(mesh.vertices, axis=0).max(), 1e-12) if mesh.n_vertices else 1.0
    target = merge_targets(mesh.vertices, selected, SEAM_TOLERANCE * size)
    keep = target == np.arange(mesh.n_vertices)
    new_index = np.cumsum(keep) - 1
    return (PolyMesh(mesh.vertices[keep], new_index[target[mesh.corner_verts]],
                     mesh.face_offsets), vorigin[keep])


def stabilizer(points, symmetry):
    """Per element of the group, whether it maps these points onto themselves
    (a funnel on the axis of a C_n, a feature centred on a mirror)."""
    out = np.zeros(len(symmetry), bool)
    out[0] = True
    if not len(points):
        return out
    size = max(np.ptp(points, axis=0).max(), 1e-12)
    n = len(points)
    for k, g in enumerate(symmetry[1:], 1):
        both = np.concatenate([points, points @ np.asarray(g).T])
        target = merge_targets(both, np.ones(2 * n, bool), SEAM_TOLERANCE * size)
        out[k] = not (target[n:] >= n).any()
    return out


def distinct_copies(points, symmetry):
    """Per element g of the group, whether g's copy of these points is a new
    one: not the copy of an earlier element h (g = h·s with s in the
    points' stabilizer). A feature the whole group maps onto itself has one
    copy; one on a mirror of D_nh, say, half as many as the group's order."""
    stays = [np.asarray(s) for s, yes in zip(symmetry, stabilizer(points, symmetry)) if yes]
    if len(stays) == 1:
        return np.ones(len(symmetry), bool)
    mats = np.asarray(symmetry)
    out = np.zeros(len(symmetry), bool)
    for c, g in enumerate(mats):
        # g's coset g·S: the first element of the group in it makes the copy
        first = min(int(np.flatnonzero(np.abs(mats - g @ s).max(axis=(1, 2)) < 1e-9)[0])
                    for s in stays)
        out[c] = first == c
    return out


def replicate(piece, vorigin, forigin, symmetry, repeated=None):
    """The piece under every matrix in ``symmetry``, welded along shared
    borders; a copy by a mirror (determinant -1) has its faces wound back,
    so the copies' windings agree across their seams. ``repeated`` maps a
    part (a feature some elements map onto itself) to its copies to make
    (``distinct_copies``): the others' faces are dropped and their vertices
    welded onto the copy they repeat, where the connector's copies are
    anchored."""
    if len(symmetry) == 1:
        return piece, vorigin, forigin
    repeated = repeated or {}
    n, copies = piece.n_vertices, len(symmetry)
    points = np.concatenate([piece.vertices @ np.asarray(g).T for g in symmetry])
    keep_face = np.ones((copies, piece.n_faces), bool)
    for part, made in repeated.items():
        keep_face[~made] &= forigin[:, 0] != part
    sizes = piece.face_sizes
    reversed_corners = piece.face_offsets[1:].repeat(sizes) - 1 - (
        np.arange(len(piece.corner_verts)) - piece.face_offsets[:-1].repeat(sizes))
    corners = []
    for c, g in enumerate(symmetry):
        wound = piece.corner_verts[reversed_corners] if np.linalg.det(g) < 0 \
            else piece.corner_verts
        corners.append((wound + c * n)[np.repeat(keep_face[c], sizes)])
    kept = np.concatenate([sizes[keep_face[c]] for c in range(copies)])
    copies_mesh = PolyMesh(points, np.concatenate(corners), np.concatenate([[0], np.cumsum(kept)]))
    v = np.tile(vorigin, (copies, 1))
    v[:, 2] = np.repeat(np.arange(copies), n)
    f = np.tile(forigin, (copies, 1))
    f[:, 2] = np.repeat(np.arange(copies), piece.n_faces)
    selected = border_vertices(piece) | np.isin(vorigin[:, 0], list(repeated))
    mesh, v = weld(copies_mesh, v, np.tile(selected, copies))
    return mesh, v, f[keep_face.ravel()]


def with_faces(sheet, points, faces, added):
    """A connector sheet ``(PolyMesh, Anchors)`` (or None) with new vertices
    at ``points``, anchored as ``added``, and new ``faces``, which index the
    old vertices then the new ones."""
    if sheet is None:
        sheet = PolyMesh(np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(1, np.int64)), \
            Anchors.free(0)
    mesh, anchors = sheet
    faces = [list(f) for f in faces]
    sizes = np.array([len(f) for f in faces], dtype=np.int64)
    new = PolyMesh(np.vstack([mesh.vertices, np.asarray(points, np.float64).reshape(-1, 3)]),
                   np.concatenate([mesh.corner_verts,
                                   np.array([v for f in faces for v in f], np.int64)]),
                   np.concatenate([mesh.face_offsets, mesh.face_offsets[-1] + np.cumsum(sizes)]))
    return new, Anchors(*(np.concatenate([old, np.asarray(more, old.dtype)]) for old, more in
                          zip((anchors.feature, anchors.port, anchors.fraction),
                              (added.feature, added.port, added.fraction))))
