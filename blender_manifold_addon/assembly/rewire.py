"""A sculpture as plain data, and edits of it that add or remove features and
connector faces (no bpy).

The Blender layer reads a sculpture into a ``Scene`` (its evaluated
features, its anchored connector with the connection of every face, its
symmetry) and applies an ``Edit`` to the real objects; here the same edit is
applied to the data, so the topology an edit gives is known before it is
made: ``Scene.edited(edit).combined()`` is the control mesh the next build
subdivides. New features are evaluated with ``reference_mesh``, the numpy
twin of their Geometry Nodes.
"""

import json
from dataclasses import dataclass, field, replace

import numpy as np

from ..core.mesh import PolyMesh
from ..generators import KINDS
from ..generators.feature import reference_mesh
from . import tube as tubes
from .combine import Anchors, Part, combine, port_vertices
from .connection import Connection, End, PortEnd, edges_used, piece


@dataclass
class Feature:
    uid: int
    name: str
    kind: str
    params: dict
    #: 4×4 world matrix
    matrix: np.ndarray
    #: its evaluated mesh and ports, in world space
    part: Part

    def port_number(self, port):
        names = [p.name for p in KINDS[self.kind].ports]
        if port not in names:
            raise ValueError(f"{self.name} ({KINDS[self.kind].label}) has no port {port!r}: it "
                             f"has {', '.join(names)}")
        return names.index(port) + 1

    def port_names(self):
        return [p.name for p in KINDS[self.kind].ports]

    def port_end(self, port) -> PortEnd:
        """A port's loop and its way out of the feature: the loop's normal,
        turned away from the middle of all the feature's ports."""
        number = self.port_number(port)
        mesh = self.part.mesh
        loop = mesh.vertices[port_vertices(self.part, number)]
        return PortEnd(loop, tubes.outward(loop, mesh.vertices[self.part.port > 0].mean(axis=0)),
                       self.uid, number)


def feature_from_kind(uid, name, kind, params, matrix):
    """A feature not made yet, evaluated with numpy at ``matrix``."""
    fm = reference_mesh(KINDS[kind], params)
    m = np.asarray(matrix, dtype=np.float64)
    world = PolyMesh(fm.mesh.vertices @ m[:3, :3].T + m[:3, 3], fm.mesh.corner_verts,
                     fm.mesh.face_offsets)
    return Feature(uid, name, kind, KINDS[kind].values(params), m,
                   Part(name, world, uid, fm.port, fm.port_index))


@dataclass
class NewFeature:
    """A feature an edit adds (its uid chosen by the edit, so pieces can anchor to it)."""
    name: str
    kind: str
    params: dict
    matrix: np.ndarray
    uid: int


@dataclass
class Edit:
    """What a move does: features out and in, connector faces out (a mask over
    the connector's faces) and in (pieces, each with the connection id of its
    faces, 0 for none), and the connection records afterwards."""
    label: str
    remove_features: frozenset = frozenset()
    add_features: list = field(default_factory=list)
    remove_faces: np.ndarray = None
    pieces: list = field(default_factory=list)
    connections: list = None
    #: where the move changes the surface (world), for Make Single-Sided's choice
    where: np.ndarray = None


@dataclass
class Scene:
    features: list
    connector: Part
    anchors: Anchors
    #: per connector face: the id of the connection that made it (0: none)
    tags: np.ndarray
    connections: list
    symmetry: tuple = (np.eye(3),)
    weld: bool = False

    def feature(self, uid) -> Feature:
        for f in self.features:
            if f.uid == uid:
                return f
        raise KeyError(uid)

    def port_end(self, end: End) -> PortEnd:
        return self.feature(end.uid).port_end(end.port)

    def connection(self, cid) -> Connection:
        for c in self.connections:
            if c.id == cid:
                return c
        raise KeyError(cid)

    def next_id(self):
        return max([c.id for c in self.connections] + [0]) + 1

    def new_uid(self, taken=()):
        """A feature uid no feature has (deterministic: the next free number)."""
        used = {f.uid for f in self.features} | set(taken)
        uid = max(used | {0}) + 1
        return uid if uid < 2 ** 31 - 1 else min(set(range(1, len(used) + 2)) - used)

    def combined(self):
        """The control mesh a build would subdivide (``combine``'s Assembly)."""
        has = self.connector is not None and self.connector.mesh.n_vertices
        return combine([f.part for f in self.features], self.connector if has else None,
                       self.anchors if has else None, self.symmetry, self.weld)

    def anchored_to(self, uid):
        """Connector vertices anchored to feature ``uid``."""
        return self.anchors.feature == uid

    def used_edges(self, end: End, skip=()):
        """Port edges (slot pairs) of ``end`` that connector faces run along,
        leaving out the faces of the connections in ``skip``."""
        f = self.feature(end.uid)
        number = f.port_number(end.port)
        length = len(port_vertices(f.part, number))
        used = set()
        for c in self.connections:
            if c.id in skip:
                continue
            for which, e in (("a", c.a), ("b", c.b)):
                if e == end:
                    used |= edges_used(c, which, length)
        mesh, a = self.connector.mesh, self.anchors
        on = (a.feature == end.uid) & (a.port == number)
        slot = np.rint(a.fraction * length).astype(np.int64) % length
        loose = self.tags == 0  # faces of no recorded connection
        for fi in np.flatnonzero(loose):
            ring = mesh.corner_verts[mesh.face_offsets[fi]:mesh.face_offsets[fi + 1]].tolist()
            for u, v in zip(ring, ring[1:] + ring[:1]):
                if on[u] and on[v] and (slot[u] - slot[v]) % length in (1, length - 1):
                    used.add((min(slot[u], slot[v]), max(slot[u], slot[v])))
        return used

    def edited(self, edit: Edit) -> "Scene":
        """The sculpture after ``edit``."""
        feats = [f for f in self.features if f.uid not in edit.remove_features]
        feats += [feature_from_kind(n.uid, n.name, n.kind, n.params, n.matrix)
                  for n in edit.add_features]
        mesh = self.connector.mesh
        keep = np.ones(mesh.n_faces, bool) if edit.remove_faces is None else ~edit.remove_faces
        faces = [f for f, k in zip(mesh.faces(), keep) if k]
        used = np.zeros(mesh.n_vertices, bool)
        for f in faces:
            used[f] = True
        for p, _ in edit.pieces:
            used[p.existing[p.existing >= 0]] = True
        new_index = np.cumsum(used) - 1
        points = [mesh.vertices[used]]
        uid, port, frac = [self.anchors.feature[used]], [self.anchors.port[used]], \
            [self.anchors.fraction[used]]
        faces = [new_index[f].tolist() for f in faces]
        tags = [self.tags[keep]]
        count = int(used.sum())
        for p, tag in edit.pieces:
            fresh = p.existing < 0
            index = count + np.cumsum(fresh) - 1
            index[~fresh] = new_index[p.existing[~fresh]]
            points.append(p.points[fresh])
            uid.append(p.uid[fresh])
            port.append(p.port[fresh])
            frac.append(p.fraction[fresh])
            faces += [index[f].tolist() for f in p.faces]
            tags.append(np.full(len(p.faces), tag, np.int64))
            count += int(fresh.sum())
        connector = Part(self.connector.name, PolyMesh.from_faces(np.concatenate(points), faces))
        anchors = Anchors(np.concatenate(uid).astype(np.int64),
                          np.concatenate(port).astype(np.int64), np.concatenate(frac))
        return replace(self, features=feats, connector=connector, anchors=anchors,
                       tags=np.concatenate(tags).astype(np.int64),
                       connections=self.connections if edit.connections is None
                       else list(edit.connections))


def rewired(scene: Scene, label, changed: list, where=None, made=None) -> Edit:
    """The edit that re-makes the connections ``changed`` (new records with
    the ids of the ones they replace) from their records. ``made`` (a dict)
    keeps the faces of each connection made, for the next call on the same
    scene (the explorer makes the same connection for many variants)."""
    made = {} if made is None else made
    ids = {c.id for c in changed}
    by_id = {c.id: c for c in changed}
    pieces = []
    for c in changed:
        key = json.dumps({**c.as_dict(), "id": 0}, sort_keys=True)
        if key not in made:
            made[key] = piece(c, scene.port_end(c.a), scene.port_end(c.b))
        pieces.append((made[key], c.id))
    if where is None and pieces:
        where = np.concatenate([p.points for p, _ in pieces]).mean(axis=0)
    return Edit(label, remove_faces=np.isin(scene.tags, list(ids)), pieces=pieces,
                connections=[by_id.get(c.id, c) for c in scene.connections], where=where)


def bare(features, symmetry=(np.eye(3),), weld=False) -> Scene:
    """A scene of features and an empty connector."""
    return Scene(list(features), Part("Connector", PolyMesh(np.zeros((0, 3)), np.zeros(0, np.int64),
                                                            np.zeros(1, np.int64))),
                 Anchors.free(0),
                 np.zeros(0, np.int64), [], symmetry, weld)


def connected(scene: Scene, connections) -> Scene:
    """The scene with the faces and records of more ``connections`` (ids new)."""
    pieces = [(piece(c, scene.port_end(c.a), scene.port_end(c.b)), c.id) for c in connections]
    return scene.edited(Edit("connect", pieces=pieces,
                             connections=scene.connections + list(connections)))
