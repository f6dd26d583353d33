"""Connections between feature ports (bands and tubes) as records, and the
connector faces each one makes (no bpy).

A record says which ports a connection joins and with which options, so a
move can re-make it from another port, or the other way round, and the
topology explorer can list what each choice gives. The faces come from
``bridge`` (a band) or ``tube`` (a curved tube) over the two ports' loops.
"""

from dataclasses import dataclass, field, replace

import numpy as np

from . import tube as tubes
from .bridge import arc, bridge, inner_points

BAND, TUBE = "band", "tube"


@dataclass(frozen=True)
class End:
    """One end of a connection: a feature (by its uid) and a port (by name)."""
    uid: int
    port: str


@dataclass(frozen=True)
class Connection:
    """``options`` are ``bridge``'s (band: twist, reverse, arc_a, arc_b, rows)
    or ``tube``'s (tube: out_a, out_b, rows, row_length), JSON values."""
    id: int
    kind: str
    a: End
    b: End
    options: dict = field(default_factory=dict, hash=False, compare=True)

    def ends(self):
        return (self.a, self.b)

    def with_end(self, which, end):
        return replace(self, **{which: end})

    def with_options(self, **options):
        return replace(self, options={**self.options, **options})

    @property
    def closed(self):
        return self.options.get("arc_a") is None and self.options.get("arc_b") is None

    @property
    def reverse(self):
        return bool(self.options.get("reverse", False))

    def as_dict(self):
        return {"id": self.id, "kind": self.kind, "a": [self.a.uid, self.a.port],
                "b": [self.b.uid, self.b.port], "options": self.options}

    @classmethod
    def from_dict(cls, d):
        if d.get("kind") not in (BAND, TUBE):
            raise ValueError(f"a connection is a {BAND} or a {TUBE}, not {d.get('kind')!r}")
        return cls(int(d["id"]), d["kind"], End(int(d["a"][0]), str(d["a"][1])),
                   End(int(d["b"][0]), str(d["b"][1])), dict(d.get("options", {})))


def band_options(twist=0, reverse=False, arc_a=None, arc_b=None, rows=1):
    """A band's options as recorded (arcs as [start, count] lists)."""
    return {"twist": int(twist), "reverse": bool(reverse),
            "arc_a": None if arc_a is None else [int(x) for x in arc_a],
            "arc_b": None if arc_b is None else [int(x) for x in arc_b], "rows": int(rows)}


def tube_options(out_a=None, out_b=None, rows=None, row_length=1.0):
    """A tube's options as recorded (directions as lists, None for the port's own)."""
    return {"out_a": None if out_a is None else [float(x) for x in out_a],
            "out_b": None if out_b is None else [float(x) for x in out_b],
            "rows": None if rows is None else int(rows), "row_length": float(row_length)}


def round_the_rim(centre, direction):
    """A tube's ``via`` option, as recorded."""
    return [[float(x) for x in centre], [float(x) for x in direction]]


@dataclass
class Piece:
    """New connector faces: per point its world position and anchor (uid 0
    for a free vertex; port number; fraction of the way round the port), or,
    where ``existing`` is 0 or more, that connector vertex instead of a new
    one; ``faces`` index the points."""
    points: np.ndarray
    uid: np.ndarray
    port: np.ndarray
    fraction: np.ndarray
    faces: list
    existing: np.ndarray = None

    def __post_init__(self):
        if self.existing is None:
            self.existing = np.full(len(self.points), -1, np.int64)


@dataclass
class PortEnd:
    """What a connection needs of a port: its loop (world, port order), its
    way out of the feature, the feature's uid and the port's number."""
    loop: np.ndarray
    way: np.ndarray
    uid: int
    number: int


def band_piece(pa: PortEnd, pb: PortEnd, *, twist=0, reverse=False, arc_a=None, arc_b=None,
               rows=1) -> Piece:
    """A band of faces from one port's loop (or an arc of it) to another's,
    every loop vertex anchored; see ``bridge``."""
    loop_a, loop_b = pa.loop, pb.loop
    closed = arc_a is None and arc_b is None
    band = bridge(arc(len(loop_a), *(arc_a or ())), arc(len(loop_b), *(arc_b or ())),
                  closed=closed, twist=twist, reverse=reverse, rows=rows)
    on_a = band.side == 0
    points = np.where(on_a[:, None], loop_a[band.slot % len(loop_a)],
                      loop_b[band.slot % len(loop_b)])
    uid = np.where(on_a, pa.uid, pb.uid).astype(np.int64)
    port = np.where(on_a, pa.number, pb.number).astype(np.int64)
    fraction = np.where(on_a, band.slot / len(loop_a), band.slot / len(loop_b))
    if band.inner_t is not None:
        n = int(on_a.sum())
        inner = inner_points(points[:n], points[n:], band.inner_t, band.inner_pair)
        points = np.vstack([points, inner])
        uid, port = np.r_[uid, np.zeros(len(inner), np.int64)], np.r_[port, np.zeros(len(inner),
                                                                                      np.int64)]
        fraction = np.r_[fraction, np.zeros(len(inner))]
    return Piece(points, uid, port, fraction, band.faces)


def tube_piece(pa: PortEnd, pb: PortEnd, *, out_a=None, out_b=None, rows=None,
               row_length=1.0, via=None) -> Piece:
    """A curved tube from one port to another (loops of equal length),
    leaving and entering each along its way out unless ``out_a``/``out_b``
    say otherwise; see ``tube``. ``via`` = (point, direction) passes it
    through a ring of free vertices there, crossing along the direction (a
    loop round a sheet's rim)."""
    out_a = pa.way if out_a is None else np.asarray(out_a, float)
    out_b = pb.way if out_b is None else np.asarray(out_b, float)
    n = len(pa.loop)
    if via is None:
        t = tubes.tube(pa.loop, out_a, pb.loop, out_b, rows=rows, row_length=row_length)
        points = np.vstack([pa.loop, pb.loop[t.order], t.inner])
        order_b, faces = t.order, t.faces
    else:
        mid = _ring(pa.loop, *via)
        half = tubes.tube(pa.loop, out_a, mid, -np.asarray(via[1], float), rows=rows,
                          row_length=row_length)
        mid = mid[half.order]
        rest = tubes.tube(mid, np.asarray(via[1], float), pb.loop, out_b, rows=rows,
                          row_length=row_length)
        k1 = len(half.inner)
        # points: loop a, loop b (matched), the middle ring, each half's inner rows
        first = np.r_[np.arange(n), 2 * n + np.arange(n), 3 * n + np.arange(k1)]
        second = np.r_[2 * n + np.arange(n), n + np.arange(n), 3 * n + k1 + np.arange(
            len(rest.inner))]
        points = np.vstack([pa.loop, pb.loop[rest.order], mid, half.inner, rest.inner])
        order_b = rest.order
        faces = [[int(first[v]) for v in f] for f in half.faces] + \
            [[int(second[v]) for v in f] for f in rest.faces]
    k = len(points) - 2 * n
    uid = np.r_[np.full(n, pa.uid), np.full(n, pb.uid), np.zeros(k, np.int64)].astype(np.int64)
    port = np.r_[np.full(n, pa.number), np.full(n, pb.number), np.zeros(k, np.int64)]
    fraction = np.r_[np.arange(n) / n, order_b / n, np.zeros(k)]
    return Piece(points, uid, port.astype(np.int64), fraction, faces)


def _ring(loop, centre, direction):
    """A circle of as many points as ``loop``, of its mean radius, about
    ``centre`` across the unit ``direction``."""
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    u = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(d, u)
    radius = np.linalg.norm(loop - loop.mean(axis=0), axis=1).mean()
    a = 2 * np.pi * np.arange(len(loop)) / len(loop)
    return np.asarray(centre, float) + radius * (np.outer(np.cos(a), u) + np.outer(np.sin(a), v))


def piece(connection: Connection, pa: PortEnd, pb: PortEnd) -> Piece:
    """The faces a recorded connection makes between its two ports."""
    o = connection.options
    if connection.kind == BAND:
        return band_piece(pa, pb, twist=o.get("twist", 0), reverse=o.get("reverse", False),
                          arc_a=o.get("arc_a"), arc_b=o.get("arc_b"), rows=o.get("rows", 1))
    return tube_piece(pa, pb, out_a=o.get("out_a"), out_b=o.get("out_b"), rows=o.get("rows"),
                      row_length=o.get("row_length", 1.0), via=o.get("via"))


def edges_used(connection: Connection, which, length):
    """The edges (slot pairs, smaller first) of a port loop of ``length`` that
    end ``which`` ("a" or "b") of a connection runs along."""
    part = connection.options.get(f"arc_{which}")
    start, count = part if part is not None else (0, length)
    slots = arc(length, start, min(count, length)).tolist()
    pairs = zip(slots, slots[1:] + slots[:1]) if connection.closed else zip(slots[:-1], slots[1:])
    return {(min(a, b), max(a, b)) for a, b in pairs}
