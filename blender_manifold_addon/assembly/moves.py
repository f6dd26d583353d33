"""The paper's two-sided → single-sided moves as edits of a ``rewire.Scene``
(no bpy): each returns an ``Edit`` the Blender layer applies to the real
objects, and whose topology ``predict`` tells before it is applied.

- ``flip_end``: re-route one end of a band or tube to a port on the other
  side of its feature's sheet (Fig. 20a → 20b); where another connection
  holds that port, the two swap ports.
- ``swap_rim``: a Möbius rim of the rim's size and place instead of a rim,
  the wall hung from it (section 7, Figs. 16–17; ``moebius_hang``).
- ``insert_dyck_disk``: a Dyck disk in the middle of a tube, the tube split
  in two through its stubs (section 8: an odd number of disks in a loop is
  single-sided).
- ``single_sided_moves``: the moves above that would make a two-sided
  sculpture single-sided, those at the back of a view first (section 10).
"""

from dataclasses import dataclass

import numpy as np

from ..generators import KINDS
from . import preview
from .combine import port_vertices
from .connection import TUBE, Connection, End, Piece, round_the_rim, tube_piece
from .moebius_hang import hang
from .rewire import Edit, NewFeature, Scene, feature_from_kind, rewired
from .tube import centre_line


class MoveError(ValueError):
    """A move that cannot apply here; the message says why and what to do."""


#: a port's side of its feature's sheet, by the end of its name (Dyck stubs)
SIDES = {"_up": 1, "_down": -1}
#: the features a Möbius rim can replace
RIM_KINDS = ("rim", "free_rim", "gabo", "twisted_rim")
#: the Möbius rim's shape by default, after *Single-Sided Interruption* (Fig. 17):
#: half-length over the rim's radius, stretch, undulation, lift over the radius
MOEBIUS_SIZE, MOEBIUS_STRETCH, MOEBIUS_UNDULATION, MOEBIUS_LIFT = 1.2, 3.5, 0.45, 0.64
DYCK_KINDS = ("dyck_disk", "dyck_disk4")


def side(port):
    for suffix, s in SIDES.items():
        if port.endswith(suffix):
            return s
    return 0


def predict(scene: Scene, edit: Edit) -> preview.Change:
    """What ``edit`` does to the control mesh's topology, from the faces alone."""
    return preview.compare(scene.combined().mesh, scene.edited(edit).combined().mesh)


def _name(scene, end: End):
    return f"{scene.feature(end.uid).name} {end.port}"


def describe(scene, c: Connection):
    return f"{c.kind} {c.id} ({_name(scene, c.a)} → {_name(scene, c.b)})"


# ---------------------------------------------------------------- flip end

def other_side(scene: Scene, end: End):
    """Ports of the end's feature on the other side of its sheet, with as many
    vertices, nearest first."""
    f = scene.feature(end.uid)
    s = side(end.port)
    if not s:
        return []
    here = f.port_end(end.port)
    out = [p for p in f.port_names() if side(p) == -s
           and len(port_vertices(f.part, f.port_number(p))) == len(here.loop)]
    return sorted(out, key=lambda p: np.linalg.norm(f.port_end(p).loop.mean(axis=0)
                                                    - here.loop.mean(axis=0)))


def routed(scene: Scene, c: Connection) -> Connection:
    """The tube ``c`` with its way: round the rim of its Dyck disk when it joins
    two stubs on opposite sides of it (the straight way would run through the
    disk, section 8's loop), else the straight one."""
    if c.kind != TUBE:
        return c
    f = scene.feature(c.a.uid)
    via = None
    if c.a.uid == c.b.uid and f.kind in DYCK_KINDS and side(c.a.port) * side(c.b.port) < 0:
        normal = f.matrix[:3, 2] / np.linalg.norm(f.matrix[:3, 2])
        centre = f.matrix[:3, 3]
        pa, pb = f.port_end(c.a.port), f.port_end(c.b.port)
        middle = 0.5 * (pa.loop.mean(axis=0) + pb.loop.mean(axis=0)) - centre
        middle -= (middle @ normal) * normal
        if np.linalg.norm(middle) < 1e-6 * f.params["disk_radius"]:
            across = pa.loop.mean(axis=0) - pb.loop.mean(axis=0)
            middle = np.cross(normal, across)
        radius = np.linalg.norm(pa.loop - pa.loop.mean(axis=0), axis=1).mean()
        reach = f.params["disk_radius"] + 2.5 * radius
        via = round_the_rim(centre + reach * middle / np.linalg.norm(middle),
                            side(c.b.port) * normal)
    return c if c.options.get("via") == via else c.with_options(via=via)


def holder(scene: Scene, end: End, skip=None):
    """The connection (not ``skip``) with an end at ``end``'s port, and which end."""
    for c in scene.connections:
        if c.id != skip:
            for which in ("a", "b"):
                if getattr(c, which) == end:
                    return c, which
    return None, None


def flip_end(scene: Scene, cid: int, which: str, target: str = None) -> Edit:
    """Re-route end ``which`` ("a" or "b") of connection ``cid`` to port
    ``target`` of the same feature on the other side of its sheet (by default
    the nearest); a connection already there takes the freed port."""
    c = scene.connection(cid)
    end = getattr(c, which)
    feature = scene.feature(end.uid)
    options = other_side(scene, end)
    if not options:
        raise MoveError(f"{feature.name} has no port on the other side of {end.port} with as "
                        f"many vertices (ports ending in _up and _down are the two sides "
                        f"of a Dyck disk's sheet)")
    target = target or options[0]
    if target not in options:
        raise MoveError(f"{feature.name} {target} is not on the other side of {end.port}: "
                        f"pick one of {', '.join(options)}")
    new_end = End(end.uid, target)
    other = getattr(c, "b" if which == "a" else "a")
    if other == new_end:
        raise MoveError(f"{describe(scene, c)} already has its other end at {target}")
    changed = [c.with_end(which, new_end)]
    d, d_which = holder(scene, new_end, skip=c.id)
    if d is not None:
        if not d.closed:
            raise MoveError(f"{describe(scene, d)} holds part of {feature.name} {target}: "
                            f"only a whole loop can swap ports")
        changed.append(d.with_end(d_which, end))
    elif scene.used_edges(new_end, skip={x.id for x in scene.connections}):
        raise MoveError(f"Connector faces made by hand run along {feature.name} {target}: "
                        f"delete them first")
    changed = [routed(scene, x) for x in changed]
    said = f"{describe(scene, c)}: end {which} to {target}"
    if d is not None:
        said += f", {describe(scene, d)} to {end.port}"
    return rewired(scene, said, changed)


# ---------------------------------------------------------------- Möbius rim

@dataclass
class RimShape:
    """A Möbius rim's parameters over the rim it replaces (None: from the rim)."""
    size: float = None
    stretch: float = MOEBIUS_STRETCH
    undulation: float = MOEBIUS_UNDULATION
    lift: float = None
    bridge: int = 1
    rows: int = 5
    notch_depth: float = 0.1
    #: rows of the wall under the rim taken away too (the rim's blend into the wall)
    rows_back: int = 2


def _border_ring(faces, candidates):
    """The one closed border loop of ``faces`` (lists of vertex indices)
    through the ``candidates`` vertices, in walking order; None if there is
    not exactly one."""
    count = {}
    for f in faces:
        for u, v in zip(f, f[1:] + f[:1]):
            key = (min(u, v), max(u, v))
            count[key] = count.get(key, 0) + 1
    nb = {}
    for (u, v), k in count.items():
        if k == 1 and u in candidates and v in candidates:
            nb.setdefault(u, []).append(v)
            nb.setdefault(v, []).append(u)
    if not nb or any(len(x) != 2 for x in nb.values()):
        return None
    start = min(nb)
    ring, prev, cur = [start], None, start
    while len(ring) <= len(nb):
        a, b = nb[cur]
        prev, cur = cur, (b if a == prev else a)
        if cur == start:
            break
        ring.append(cur)
    return ring if len(ring) == len(nb) else None


def swap_rim(scene: Scene, uid: int, shape: RimShape = RimShape()) -> Edit:
    """A Möbius rim instead of rim ``uid``: the connector faces on the rim go,
    the wall's ring below them hangs from the new rim (``moebius_hang``)."""
    rim = scene.feature(uid)
    if rim.kind not in RIM_KINDS:
        kinds = ", ".join(KINDS[k].label for k in RIM_KINDS)
        raise MoveError(f"{rim.name} is a {KINDS[rim.kind].label}, not a rim: Swap Rim for "
                        f"Möbius Rim replaces a {kinds}")
    mesh = scene.connector.mesh
    on_rim = scene.anchored_to(uid)
    corners = np.repeat(np.arange(mesh.n_faces), mesh.face_sizes)
    touching = np.zeros(mesh.n_faces, bool)
    touching[corners[on_rim[mesh.corner_verts]]] = True
    if not touching.any():
        raise MoveError(f"No connector face is anchored to {rim.name}: hang a wall from it "
                        f"first (the Möbius rim takes the wall's ring below it)")
    faces = [list(f) for f in mesh.faces()]
    free = scene.anchors.feature == 0
    ring = None
    for _ in range(shape.rows_back + 1):
        if ring is not None:  # one more row of the wall goes: the faces on the ring
            touching |= np.array([any(v in ring for v in f) for f in faces])
        kept = [f for f, t in zip(faces, touching) if not t]
        stays = {v for f in kept for v in f}
        ring = _border_ring(kept, {v for f, t in zip(faces, touching) if t for v in f
                                   if v in stays and free[v]})
        if ring is None:
            raise MoveError(f"The connector faces on {rim.name} do not rest on one ring of "
                            f"free wall vertices{' that many rows down' if _ else ''}: the "
                            f"Möbius rim hangs a wall from one ring")
    below = mesh.vertices[ring]
    axis = rim.matrix[:3, 2] / np.linalg.norm(rim.matrix[:3, 2])
    centre = rim.part.mesh.vertices.mean(axis=0)
    up = axis if axis @ (centre - below.mean(axis=0)) >= 0 else -axis
    radius = rim.params.get("radius", 0.5 * float(np.ptp(below, axis=0).max()))
    size = shape.size or MOEBIUS_SIZE * radius
    lift = MOEBIUS_LIFT * radius if shape.lift is None else shape.lift
    segments = len(ring) - 2 * shape.bridge
    kind = KINDS["moebius_rim"]
    params = {"size": size, "stretch": shape.stretch, "undulation": shape.undulation,
              "width": rim.params.get("width", kind.param("width").default),
              "segments": segments}
    place = np.eye(4)
    place[:3, 3] = rim.matrix[:3, 3] + lift * up
    turn = np.eye(4)
    turn[1:3, 1:3] = [[0.0, -1.0], [1.0, 0.0]]  # 90° about x: the figure-8 opens upwards
    matrix = place @ _frame(rim.matrix, up) @ turn
    new_uid = scene.new_uid()
    moebius = feature_from_kind(new_uid, "Möbius Rim", "moebius_rim", params, matrix)
    edge_number = moebius.port_number("edge")
    edge = moebius.part.mesh.vertices[port_vertices(moebius.part, edge_number)]
    if len(edge) != 2 * segments:
        raise MoveError(f"A Möbius rim of {segments} segments has {len(edge)} edge vertices, "
                        f"not {2 * segments}")
    try:
        hung = hang(below, edge, shape.bridge, shape.rows, shape.notch_depth, up)
    except ValueError as err:
        raise MoveError(str(err)) from None
    n, free = len(ring), hung.rings.reshape(-1, 3)
    points = np.vstack([below, free, edge[hung.slots]])
    k, m = len(free), len(hung.slots)
    piece = Piece(points, np.r_[np.zeros(n + k, np.int64), np.full(m, new_uid)],
                   np.r_[np.zeros(n + k, np.int64), np.full(m, edge_number)],
                   np.r_[np.zeros(n + k), hung.slots / len(edge)], hung.faces,
                   np.r_[ring, np.full(k + m, -1)].astype(np.int64))
    gone_ids = {int(t) for t in np.unique(scene.tags[touching]) if t}
    return Edit(f"Möbius rim instead of {rim.name}", remove_features=frozenset({uid}),
                add_features=[NewFeature("Möbius Rim", "moebius_rim", params, matrix, new_uid)],
                remove_faces=touching, pieces=[(piece, 0)],
                connections=[c for c in scene.connections if c.id not in gone_ids
                             and uid not in (c.a.uid, c.b.uid)],
                where=edge[hung.slots].mean(axis=0))


def _frame(matrix, up):
    """The rim's rotation, its z axis turned onto ``up``."""
    r = np.asarray(matrix, dtype=np.float64)[:3, :3]
    r = r / np.linalg.norm(r, axis=0)
    if r[:, 2] @ up < 0:
        r = r @ np.diag([1.0, -1.0, -1.0])
    out = np.eye(4)
    out[:3, :3] = r
    return out


# ---------------------------------------------------------------- Dyck disk

def _disk_params(scene, c, n, scale):
    """A Dyck disk like the tube's first Dyck-disk end (else the defaults,
    stubs of ``n`` vertices and of the first loop's radius), lengths × ``scale``."""
    kind = KINDS["dyck_disk"]
    like = [scene.feature(e.uid) for e in c.ends() if scene.feature(e.uid).kind in DYCK_KINDS]
    if like:
        params = {p.name: like[0].params[p.name] for p in kind.params}
    else:
        loop = scene.port_end(c.a).loop
        params = kind.values({"segments": n // 4, "stub_radius": float(
            np.linalg.norm(loop - loop.mean(axis=0), axis=1).mean())})
    for name in ("disk_radius", "stub_radius", "stub_length", "separation"):
        params[name] *= scale
    return params


def insert_dyck_disk(scene: Scene, cid: int, scale: float = 1.0, name="Dyck Disk") -> Edit:
    """A Dyck disk at the middle of tube ``cid``, facing along it: the tube
    becomes one from its first end into the disk's down stub and one from the
    disk's up stub to its second end."""
    c = scene.connection(cid)
    if c.kind != TUBE:
        raise MoveError(f"{describe(scene, c)} is a band: Insert Dyck Disk goes into a tube "
                        f"(Bridge Ports with Curved Tube)")
    pa, pb = scene.port_end(c.a), scene.port_end(c.b)
    n = len(pa.loop)
    if n % 4:
        raise MoveError(f"{describe(scene, c)} has {n} vertices round: a Dyck disk's stubs "
                        f"have a multiple of 4")
    out_a = pa.way if c.options.get("out_a") is None else np.asarray(c.options["out_a"])
    out_b = pb.way if c.options.get("out_b") is None else np.asarray(c.options["out_b"])
    curve = centre_line(pa.loop.mean(axis=0), out_a, pb.loop.mean(axis=0), out_b)
    mid = len(curve) // 2
    forward = curve[mid + 1] - curve[mid - 1]
    forward /= np.linalg.norm(forward)
    params = _disk_params(scene, c, n, scale)
    local = feature_from_kind(0, "", "dyck_disk", params, np.eye(4))
    up, down = local.port_end("stub_1_up"), local.port_end("stub_2_down")
    if len(up.loop) != n:
        raise MoveError(f"A Dyck disk with {params['segments']} segments has stubs of "
                        f"{len(up.loop)} vertices, the tube {n}")
    # the disk's own frame: its up stub's way, and the way from its up stub to its down one
    across = down.loop.mean(axis=0) - up.loop.mean(axis=0)
    local_frame = _orthonormal(up.way, across)
    # in the world: along the tube, the down stub on the first end's side
    offset = pa.loop.mean(axis=0) - pb.loop.mean(axis=0)
    world_frame = _orthonormal(forward, offset)
    matrix = np.eye(4)
    matrix[:3, :3] = world_frame @ local_frame.T
    matrix[:3, 3] = curve[mid] - matrix[:3, :3] @ (0.5 * (up.loop.mean(axis=0)
                                                           + down.loop.mean(axis=0)))
    uid = scene.new_uid()
    disk = feature_from_kind(uid, name, "dyck_disk", params, matrix)
    into = disk.port_end("stub_2_down")
    out = disk.port_end("stub_1_up")
    first = Connection(c.id, TUBE, c.a, End(uid, "stub_2_down"),
                       {**c.options, "out_b": None, "rows": None})
    second = Connection(scene.next_id(), TUBE, End(uid, "stub_1_up"), c.b,
                        {**c.options, "out_a": None, "rows": None})
    pieces = [(tube_piece(pa, into, **_tube_args(first)), first.id),
              (tube_piece(out, pb, **_tube_args(second)), second.id)]
    return Edit(f"Dyck disk into {describe(scene, c)}", add_features=[
        NewFeature(name, "dyck_disk", params, matrix, uid)],
        remove_faces=scene.tags == c.id, pieces=pieces,
        connections=[first if x.id == c.id else x for x in scene.connections] + [second],
        where=curve[mid])


def _tube_args(c):
    o = c.options
    return {"out_a": o.get("out_a"), "out_b": o.get("out_b"), "rows": o.get("rows"),
            "row_length": o.get("row_length", 1.0)}


def _orthonormal(z, towards):
    """Columns (x, y, z): z along ``z``, x along the part of ``towards`` across it."""
    z = z / np.linalg.norm(z)
    x = towards - (towards @ z) * z
    if np.linalg.norm(x) < 1e-9 * max(np.linalg.norm(towards), 1e-300):
        x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


# ---------------------------------------------------------------- Make Single-Sided

@dataclass
class Candidate:
    """A move (its ``kind`` and arguments) and what it gives."""
    kind: str
    args: dict
    edit: Edit
    change: preview.Change
    #: how far back the changed part sits along the view (larger: more hidden), or None
    depth: float = None

    def as_dict(self):
        a = self.change.after
        return {"move": self.kind, "args": self.args, "label": self.edit.label,
                "borders": a.borders, "sides": a.sides, "euler": a.euler, "genus": a.genus,
                "change": self.change.line(),
                "where": [round(float(x), 4) for x in self.edit.where],
                "depth": None if self.depth is None else round(self.depth, 4)}


def candidate_moves(scene: Scene):
    """Every move that applies: (kind, args, edit)."""
    out = []
    for c in scene.connections:
        for which in ("a", "b"):
            for target in other_side(scene, getattr(c, which)):
                args = {"connection": c.id, "end": which, "target": target}
                out.append(("flip_end", args, lambda a=args: flip_end(
                    scene, a["connection"], a["end"], a["target"])))
        if c.kind == TUBE:
            args = {"connection": c.id}
            out.append(("insert_dyck_disk", args, lambda a=args: insert_dyck_disk(
                scene, a["connection"])))
    for f in scene.features:
        if f.kind in RIM_KINDS:
            args = {"rim": f.uid}
            out.append(("swap_rim", args, lambda a=args: swap_rim(scene, a["rim"])))
    return out


def single_sided_moves(scene: Scene, view=None):
    """The moves that would make a two-sided sculpture single-sided, each with
    its topology; with a ``view`` direction (unit, from the eye into the
    scene) those whose change sits furthest back come first."""
    before = preview.shape(scene.combined().mesh)
    if before.sides == 1:
        raise MoveError("The sculpture is single-sided already")
    middle = scene.combined().mesh.vertices.mean(axis=0)
    found = []
    for kind, args, make in candidate_moves(scene):
        try:
            edit = make()
        except MoveError:
            continue
        change = predict(scene, edit)
        if change.after is not None and change.after.sides == 1:
            depth = None if view is None else float((edit.where - middle) @ np.asarray(view))
            found.append(Candidate(kind, args, edit, change, depth))
    if view is not None:
        found.sort(key=lambda c: -c.depth)
    return found

