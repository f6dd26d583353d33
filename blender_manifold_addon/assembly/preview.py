"""What a change of the assembled control mesh does to its topology, from
the faces alone (no subdivision, no bpy).

    change = compare(before, after)  # two PolyMesh, e.g. ``combine(...).mesh``
    change.before, change.after      # Shape: components, b, s, χ, genus, solid
    change.words()                   # ["adds a handle"]
    change.line()                    # "b 2 → 2, s 2 → 2, χ 0 → -2, genus 0 → 1: adds a
                                     #  handle"
    change.problem                   # why ``after`` is no 2-manifold, else None

``shape(mesh)`` alone classifies one mesh. The figures are those the build
reports at the top of its report (``Topology.summary``): sums over the
surface's pieces, sides 1 as soon as one piece is single-sided; ``solid``
is what the thickened wall must be (``shells.expected_shells``). Which rims
a change opens, closes, splits or joins is told by matching border loops of
the two meshes by their edges' places: the features' border vertices are
where they were, so a loop that is in both meshes is the same rim.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..core.shells import expected_shells
from ..core.errors import MeshError
from ..core.fans import corner_sides
from ..core.mesh import HalfEdges, PolyMesh
from ..core.topology import classify

#: places of border vertices match within this fraction of the mesh's size
PLACE_TOLERANCE = 1e-7


class Shape(NamedTuple):
    """One mesh's topology, as the build reports it."""
    components: int
    borders: int
    sides: int
    euler: int
    genus: int
    #: (shells, sum of their genera) the thickened solid must have
    solid: tuple

    def text(self) -> str:
        return f"b {self.borders}, s {self.sides}, χ {self.euler}, genus {self.genus}"


def _classified(mesh: PolyMesh):
    """(Topology, half-edges) of a mesh; raises ``MeshError`` where it is no
    2-manifold (an edge with three faces, a vertex where two fans meet)."""
    if not mesh.n_faces:
        return None, None
    he = HalfEdges.build(mesh)
    corner_sides(he)
    return classify(he), he


def _shape(topology) -> Shape:
    if topology is None:
        return Shape(0, 0, 2, 0, 0, (0, 0))
    s = topology.summary()
    shells = expected_shells(topology)
    return Shape(s["components"], s["borders"], s["sides"], s["euler"], s["genus"],
                 (sum(n for n, _ in shells), sum(n * g for n, g in shells)))


def shape(mesh: PolyMesh) -> Shape:
    """The topology of one control mesh (raises ``MeshError`` as ``compare``
    says in ``problem``)."""
    return _shape(_classified(mesh)[0])


def _loop_keys(mesh, topology, scale):
    """Each border loop as the set of its edges, each edge the (unordered)
    rounded places of its two ends."""
    if topology is None:
        return []
    places = [tuple(p) for p in np.rint(mesh.vertices / scale).astype(np.int64).tolist()]
    return [frozenset(frozenset((places[u], places[v])) for u, v in zip(loop, loop[1:] + loop[:1]))
            for c in topology.components for loop in c.border_loops]


def _rims(before, tb, after, ta):
    """(rims of ``before`` gone, rims of ``after`` new)."""
    both = [m.vertices for m in (before, after) if m.n_vertices]
    size = max(float(np.ptp(np.concatenate(both), axis=0).max()), 1e-12) if both else 1.0
    scale = PLACE_TOLERANCE * size
    old, new = _loop_keys(before, tb, scale), _loop_keys(after, ta, scale)
    gone = sum(1 for k in old if k not in new)
    return gone, sum(1 for k in new if k not in old)


NUMBERS = "zero one two three four five six seven eight nine ten".split()


def _number(n):
    """``n`` in words up to ten."""
    return NUMBERS[n] if 0 <= n < len(NUMBERS) else str(n)


def _count(n, one, many):
    """``one`` for 1, else ``many`` with # replaced by ``n`` (in words up to ten)."""
    return one if n == 1 else many.replace("#", _number(n))


def _rim_words(gone, new, b0, b1):
    if gone == 1 and new == 2:
        return ["splits a rim in two"]
    if gone == 2 and new == 1:
        return ["joins two rims into one"]
    if gone == 1 and new == 1:
        return ["reshapes a rim"]
    words = []
    if new and not gone:
        words.append(_count(new, "opens a new rim", "opens # new rims"))
    elif gone and not new:
        words.append(_count(gone, "closes a rim", "closes # rims"))
    elif gone or new:
        words.append(f"turns {_count(gone, 'one rim', '# rims')} into {_count(new, 'one', '#')}")
    if b1 - b0 != new - gone:  # places moved: say the counts only
        return [f"borders {b0} → {b1}"]
    return words


def _genus_words(a: Shape, b: Shape):
    dg = b.genus - a.genus
    if not dg or a.sides != b.sides or a.components != b.components:
        return []  # a change of sides or pieces says it; the figures show the rest
    if b.sides == 2:
        return [_count(dg, "adds a handle", "adds # handles") if dg > 0 else
                _count(-dg, "removes a handle", "removes # handles")]
    return [_count(dg, "adds a cross-cap", "adds # cross-caps") if dg > 0 else
            _count(-dg, "removes a cross-cap", "removes # cross-caps")]


@dataclass(frozen=True)
class Change:
    before: Shape
    after: Shape | None
    #: why the changed mesh is no 2-manifold (then ``after`` is None)
    problem: str | None = None
    #: border loops of ``before`` that are gone, and loops of ``after`` that are new
    rims_gone: int = 0
    rims_new: int = 0

    def words(self) -> list[str]:
        """What the change does, as short phrases (a problem is one phrase)."""
        a, b = self.before, self.after
        if b is None:
            return [f"makes no 2-manifold: {self.problem}"]
        words = []
        if b.components > a.components:
            words.append(_count(b.components - a.components, "adds a separate piece",
                                "adds # separate pieces"))
        elif b.components < a.components:
            words.append(_count(a.components - b.components, "joins two pieces into one",
                                f"joins {_number(a.components)} pieces into "
                                f"{_number(b.components)}"))
        if a.sides == 2 and b.sides == 1:
            words.append("makes the surface single-sided")
        elif a.sides == 1 and b.sides == 2:
            words.append("makes the surface two-sided")
        words += _genus_words(a, b)
        words += _rim_words(self.rims_gone, self.rims_new, a.borders, b.borders)
        return words or ["keeps the topology"]

    def line(self) -> str:
        """Before → after, then the words: one line for a redo panel or a report."""
        a, b = self.before, self.after
        if b is None:
            return f"{a.text()}; the change {self.words()[0]}"
        figures = ", ".join(f"{name} {x} → {y}" for name, x, y in (
            ("b", a.borders, b.borders), ("s", a.sides, b.sides), ("χ", a.euler, b.euler),
            ("genus", a.genus, b.genus)))
        return f"{figures}: {', '.join(self.words())}"


def compare(before: PolyMesh, after: PolyMesh) -> Change:
    """The topology of ``before`` and of ``after`` and what the change between
    them does. ``before`` must be a 2-manifold (raises ``MeshError``);
    ``after`` may not be one, which ``Change.problem`` says."""
    tb, _ = _classified(before)
    try:
        ta, _ = _classified(after)
    except MeshError as err:
        return Change(_shape(tb), None, str(err))
    gone, new = _rims(before, tb, after, ta)
    return Change(_shape(tb), _shape(ta), None, gone, new)
