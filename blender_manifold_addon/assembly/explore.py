"""The topology explorer (no bpy): the variants a sculpture's recorded
connections allow, each with its topology, grouped by (b, s, χ, genus).

A connection's choices: each end on its own port or on a port of the same
feature on the other side of its sheet (``moves.other_side``: a Dyck disk's
up and down stubs), and for a band, reversed or not (a half twist). A tube
has no reverse: it walks the second loop the way that does not wring it
(reversed, it would pass through itself). A variant in which two
connections share a port edge, or a connection joins a port to itself, is
no variant. A tube between a Dyck disk's two sides goes round its rim
(``moves.routed``). Variant 0 is the sculpture as it is; the others are numbered in
the order they are found, the same every time for the same sculpture.
"""

from dataclasses import dataclass
from itertools import product

from . import preview
from .connection import BAND, Connection, End, edges_used
from .combine import port_vertices
from .moves import MoveError, other_side, routed
from .rewire import Scene, rewired

#: the most variants the explorer lists (each is one assembly of the control mesh)
LIMIT = 2 ** 12


@dataclass
class Variant:
    number: int
    #: the connection records of the variant (those that differ from the sculpture's)
    changed: list
    shape: preview.Shape = None

    def key(self):
        s = self.shape
        return (s.borders, s.sides, s.euler, s.genus)

    def as_dict(self, scene):
        return {"variant": self.number, "borders": self.shape.borders,
                "sides": self.shape.sides, "euler": self.shape.euler,
                "genus": self.shape.genus, "changes": changes(scene, self.changed)}


def changes(scene: Scene, changed):
    """The variant's differences from the sculpture, in words."""
    out = []
    for c in changed:
        old = scene.connection(c.id)
        for which in ("a", "b"):
            if getattr(c, which) != getattr(old, which):
                f = scene.feature(getattr(c, which).uid)
                out.append(f"{c.kind} {c.id} end {which}: {f.name} {getattr(c, which).port}")
        if c.reverse != old.reverse:
            out.append(f"{c.kind} {c.id} {'reversed' if c.reverse else 'not reversed'}")
    return out


def _choices(scene: Scene, c: Connection):
    """Each way one connection can be made: (end a, end b, reverse)."""
    ends = [[e] + [End(e.uid, p) for p in other_side(scene, e)] for e in c.ends()]
    reverse = [c.reverse, not c.reverse] if c.kind == BAND else [c.reverse]
    return [(a, b, r) for a, b, r in product(ends[0], ends[1], reverse) if a != b]


def _length(scene, end):
    f = scene.feature(end.uid)
    return len(port_vertices(f.part, f.port_number(end.port)))


def variants(scene: Scene, limit=LIMIT):
    """Every variant (``Variant`` without its shape yet), the sculpture first.
    Raises ``MoveError`` beyond ``limit``."""
    conns = scene.connections
    if not conns:
        raise MoveError("The sculpture has no recorded connections: the explorer varies "
                        "bands and tubes made with Bridge Ports (or Sculpt.band/tube); "
                        "faces from an older file or made by hand are not recorded")
    ids = {c.id for c in conns}
    loose = {}  # port edges held by faces of no recorded connection

    def taken(end):
        if end not in loose:
            loose[end] = scene.used_edges(end, skip=ids)
        return loose[end]

    choices = [_choices(scene, c) for c in conns]
    found, used = [], {}

    def place(k, chosen):
        if len(found) > limit:
            return
        if k == len(conns):
            changed = [c for c in chosen if c != scene.connection(c.id)]
            found.append(Variant(len(found), changed))
            return
        c = conns[k]
        for a, b, r in choices[k]:
            new = c if (a, b, r) == (c.a, c.b, c.reverse) else routed(scene, Connection(
                c.id, c.kind, a, b, {**c.options, "reverse": r} if c.kind == BAND else c.options))
            edges = [(e, edges_used(new, w, _length(scene, e))) for w, e in (("a", a), ("b", b))]
            if any(used.get(e, set()) & s or taken(e) & s for e, s in edges):
                continue
            for e, s in edges:
                used[e] = used.get(e, set()) | s
            place(k + 1, chosen + [new])
            for e, s in edges:
                used[e] = used[e] - s
    place(0, [])
    if len(found) > limit:
        raise MoveError(f"The connections allow more than {limit} variants "
                        f"({len(conns)} connections, up to "
                        f"{max(len(ch) for ch in choices)} ways each): the explorer lists at "
                        f"most {limit}; explore a smaller part, or fix some connections first")
    return found


def explore(scene: Scene, limit=LIMIT):
    """Every variant with its topology: (variants, groups), a group being the
    variants of one (b, s, χ, genus), in the order first found."""
    found = variants(scene, limit)
    groups, made = {}, {}
    for v in found:
        v.shape = preview.shape(scene.edited(edit_of(scene, v, made)).combined().mesh)
        groups.setdefault(v.key(), []).append(v.number)
    return found, groups


def edit_of(scene: Scene, v: Variant, made=None):
    """The edit that makes variant ``v`` (``made``: see ``rewire.rewired``)."""
    return rewired(scene, f"variant {v.number}", v.changed, made=made)


def table(scene: Scene, found, groups):
    """The explorer's result as JSON-ready data."""
    return {"variants": [v.as_dict(scene) for v in found],
            "groups": [{"borders": k[0], "sides": k[1], "euler": k[2], "genus": k[3],
                        "count": len(vs), "variants": vs} for k, vs in groups.items()]}
