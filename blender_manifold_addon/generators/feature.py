"""What a feature kind is, independent of Blender.

A kind is a list of *patches*. A patch is a grid of ``nu × nv`` quads with
vertices ``(i, j)``, ``u = i / nu``, ``v = j / nv``, placed by one formula
``position(m, u, v, p)`` written on a math namespace (see ``expr``). Borders
named in ``weld`` are merged with whatever vertex (of any patch) lands on the
same spot: that is how a patch closes into a tube, a Möbius band or a torus,
and how patches join. *Ports* are the border loops connecting meshes attach
to, listed as chains of patch sides so that every vertex knows its port and
its place along it.

The numpy evaluation here (``reference_mesh``) and the Geometry Nodes
evaluation (``nodes.py``) run the same formulas and the same welding rule
(the lower vertex index survives), so they give the same mesh, vertex for
vertex. This module must not import bpy.
"""

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import reduce

import numpy as np

from ..core.mesh import PolyMesh
from ..core.weld import merge_targets
from .expr import MathBase, NumpyMath, Point, Value

#: a patch's formula: position(m, u, v, p) -> (x, y, z)
Position = Callable[[MathBase, Value, Value, dict], Point]

#: relative distance (to the feature's size) under which weld borders merge
WELD_TOLERANCE = 1e-5


#: Blender's property subtype for each unit: a DISTANCE shows in the scene's
#: length unit (system, unit scale, length unit), an ANGLE in its rotation unit
#: (Blender has no subtype for a curvature: it shows per Blender unit, as a plain number)
SUBTYPES = {"LENGTH": "DISTANCE", "ANGLE": "ANGLE", "CURVATURE": "NONE", "FACTOR": "FACTOR",
            "NONE": "NONE"}


@dataclass(frozen=True)
class Param:
    name: str
    default: float
    min: float
    max: float
    #: LENGTH, ANGLE (radians), CURVATURE (1 / length), FACTOR, NONE (a plain
    #: number: a ratio) or COUNT (an integer)
    unit: str = "LENGTH"
    description: str = ""

    @property
    def integer(self) -> bool:
        return self.unit == "COUNT"

    @property
    def subtype(self) -> str | None:
        """Blender's subtype for the input (None for a count, an integer)."""
        return SUBTYPES.get(self.unit)

    @property
    def label(self) -> str:
        return self.name.replace("_", " ").title()

    def clamp(self, value: float) -> float:
        value = min(max(value, self.min), self.max)
        return int(round(value)) if self.integer else float(value)

    def as_dict(self) -> dict:
        return {"name": self.name, "default": self.default, "min": self.min, "max": self.max,
                "unit": self.unit, "description": self.description}


@dataclass(frozen=True)
class Side:
    """One side of a patch as a piece of a port: ``side`` is u0, u1, v0 or v1
    (the row or column at that end), walked forwards or ``reverse``."""
    patch: int
    side: str
    reverse: bool = False


@dataclass(frozen=True)
class Port:
    """A border loop: patch sides walked one after the other, back to the start."""
    name: str
    sides: tuple


#: the skeleton's colour classes, as the paper draws them (Figs. 8b–d, 17a):
#: rims red, funnels and bulbs blue, tunnels, stubs, collars and toroids
#: green, connecting mesh yellow
COLOURS = ("rim", "funnel", "tunnel", "connecting")


@dataclass
class Patch:
    #: (nu, nv) from the parameters (numbers, or node values in Blender)
    counts: Callable[[dict], tuple[Value, Value]]
    position: Position
    weld: tuple = ()
    #: the skeleton colour class of its faces, if not its kind's (``COLOURS``)
    colour: str | None = None


@dataclass
class Kind:
    name: str
    label: str
    description: str
    params: tuple
    patches: list
    ports: tuple = ()
    #: the skeleton colour class of its faces (``COLOURS``; a patch may say its own)
    colour: str = "tunnel"
    #: size(m, p): a length of the order of the whole feature; weld tolerance is relative to it
    size: Callable[[MathBase, dict], Value] | None = None
    #: wall of the feature's printable test piece, as a fraction of its size
    test_wall: float = 1 / 20
    #: what the classifier must say about the evaluated mesh: borders, sides, euler
    topology: dict = field(default_factory=dict)
    icon: str = "MESH_CYLINDER"
    #: check(values) -> why a feature with these values cannot be built, in
    #: words (empty when it can), for kinds whose ranges alone do not keep it valid
    check: Callable[[dict], Iterable[str]] | None = None
    #: evaluate(values) -> FeatureMesh, for a kind made otherwise than of
    #: patches (the sweep, from its path); then topology_of(values) is what
    #: the classifier must say of it, in place of ``topology``
    evaluate: "Callable[[dict], FeatureMesh] | None" = None
    topology_of: Callable[[dict], dict] | None = None

    def expected_topology(self, values: dict) -> dict:
        return self.topology_of(values) if self.topology_of is not None else self.topology

    def face_colours(self, values: dict) -> list[str]:
        """The colour class of each of its faces (in patch order, as the
        nodes and ``reference_mesh`` make them) for these parameter values."""
        p = self.values(values)
        out = []
        for patch in self.patches:
            nu, nv = (int(c) for c in patch.counts(p))
            out += [patch.colour or self.colour] * (nu * nv)
        return out

    def errors(self, values: dict) -> list[str]:
        return list(self.check(values)) if self.check is not None else []

    def test_thickness(self, values: dict) -> float:
        """Wall thickness of the feature printed alone (batch builds, docs)."""
        return float(self.size(NumpyMath(), values)) * self.test_wall

    def param(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)

    def parse(self, name: str, text: str) -> tuple[float, str | None]:
        """The clamped value of parameter ``name`` written as ``text`` (a
        command-line setting), and a warning if it was clamped; ValueError
        says what is wrong."""
        names = [p.name for p in self.params]
        if name not in names:
            raise ValueError(f"{self.name} has no parameter {name!r} (it has {', '.join(names)})")
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"{text!r} is not a number") from None
        if not np.isfinite(value):  # inf, nan, and 1e400, which reads as inf
            raise ValueError(f"{text!r} is not a finite number")
        param = self.param(name)
        if param.integer and value != int(value):
            raise ValueError(f"{name} takes a whole number")
        clamped = param.clamp(value)
        warning = None if clamped == value else \
            f"{name}={text} is outside {param.min}..{param.max}; using {clamped}"
        return clamped, warning

    def values(self, overrides: dict | None = None) -> dict:
        """Every parameter's value: defaults, then clamped overrides.
        Raises KeyError for an unknown name."""
        values = {p.name: p.default for p in self.params}
        for name, value in (overrides or {}).items():
            values[name] = self.param(name).clamp(value)
        return values


def tube_kind(position: Position, ends: tuple[str, str] = ("end_a", "end_b"), **fields: object) -> Kind:
    """A Kind of one tube: a grid of "segments" quads around (welded into a
    loop) by "rings" along, ``position(m, u, v, p)``, with a port at each
    end loop (named ``ends``) — an annulus. ``fields`` are the Kind's own."""
    patch = Patch(counts=lambda p: (p["segments"], p["rings"]), position=position,
                  weld=("u0", "u1"))
    return Kind(patches=[patch], ports=(Port(ends[0], (Side(0, "v0"),)),
                                        Port(ends[1], (Side(0, "v1"),))),
                topology={"borders": 2, "sides": 2, "euler": 0}, **fields)


#: the grid corners each side runs between, walking forwards
SIDE_ENDS = {"u0": ("00", "01"), "u1": ("10", "11"), "v0": ("00", "10"), "v1": ("01", "11")}


def side_mask(m: MathBase, side: str, i: Value, j: Value, nu: Value, nv: Value) -> Value:
    """1 on the grid row or column ``side``, else 0 (i, j exact integers)."""
    if side == "u0":
        return m.less(i, 0.5)
    if side == "u1":
        return 1.0 - m.less(i, nu - 0.5)
    if side == "v0":
        return m.less(j, 0.5)
    return 1.0 - m.less(j, nv - 0.5)


def _ends(piece):
    start, end = SIDE_ENDS[piece.side]
    return (end, start) if piece.reverse else (start, end)


def port_fields(m: MathBase, kind: Kind, patch: int, i: Value, j: Value,
                counts: list[tuple[Value, Value]]) -> tuple[Value, Value]:
    """(port number, index along the port) of the vertices (i, j) of one
    patch; 0 and -1 off the ports. Written on the math namespace so numpy
    and Geometry Nodes number ports identically.

    A side's last vertex is the next side's first. When that is the same grid
    vertex the next side numbers it; otherwise (the next side lies in another
    patch, or the loop closes over a weld) the last vertex carries the next
    side's first index, so welded twins agree. A twin off every port (a
    patch corner that only touches a port's corner) does not count: a welded
    vertex takes its port from its twins on ports."""
    nu, nv = counts[patch]
    number, index = 0.0, -1.0
    for n, port in enumerate(kind.ports, start=1):
        along = 0.0
        for k, piece in enumerate(port.sides):
            pnu, pnv = counts[piece.patch]
            run = pnv if piece.side in ("u0", "u1") else pnu
            nxt = port.sides[(k + 1) % len(port.sides)]
            last_is_next = nxt.patch == piece.patch and _ends(piece)[1] == _ends(nxt)[0]
            if piece.patch == patch:
                t = j if piece.side in ("u0", "u1") else i
                pos = (run - t) if piece.reverse else t
                on = side_mask(m, piece.side, i, j, nu, nv)
                body = on * m.less(pos, run - 0.5)
                number = number + body * n
                index = index + body * (along + pos + 1.0)
                if not last_is_next:
                    tail = on - body
                    following = 0.0 if k + 1 == len(port.sides) else along + run
                    number = number + tail * n
                    index = index + tail * (following + 1.0)
            along = along + run
    return number, index


def grid_faces(nu: int, nv: int) -> np.ndarray:
    """Quads of a grid in Blender's Grid node order (x-major vertices)."""
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a = (i * (nv + 1) + j).ravel()
    return np.stack([a, a + nv + 1, a + nv + 2, a + 1], axis=1)


@dataclass
class FeatureMesh:
    mesh: PolyMesh
    port: np.ndarray        # per vertex, 1-based port number or 0
    port_index: np.ndarray  # per vertex, place along its port or -1


def reference_mesh(kind: Kind, overrides: dict | None = None) -> FeatureMesh:
    """Evaluate a kind with numpy, welding like Blender's Merge by Distance
    (selected vertices within the tolerance merge into the lowest index)."""
    p = kind.values(overrides)
    if kind.evaluate is not None:
        return kind.evaluate(p)
    m = NumpyMath()
    counts = [tuple(int(c) for c in patch.counts(p)) for patch in kind.patches]
    points, faces, weld, ports, port_pos = [], [], [], [], []
    offset = 0
    for k, (patch, (nu, nv)) in enumerate(zip(kind.patches, counts)):
        i, j = np.meshgrid(np.arange(nu + 1.0), np.arange(nv + 1.0), indexing="ij")
        i, j = i.ravel(), j.ravel()
        x, y, z = patch.position(m, i / nu, j / nv, p)
        ids, pos = port_fields(m, kind, k, i, j, counts)
        n = (nu + 1) * (nv + 1)
        points.append(np.stack(np.broadcast_arrays(x, y, z), axis=1).reshape(n, 3))
        faces.append(grid_faces(nu, nv) + offset)
        weld.append(reduce(np.maximum, [side_mask(m, s, i, j, nu, nv) for s in patch.weld],
                           np.zeros(n)) > 0)
        ports.append(np.broadcast_to(ids, n).astype(np.int64))
        port_pos.append(np.broadcast_to(pos, n).astype(np.int64))
        offset += n
    return weld_grid(np.concatenate(points), np.concatenate(faces), np.concatenate(weld),
                     np.concatenate(ports), np.concatenate(port_pos),
                     WELD_TOLERANCE * float(kind.size(m, p)))


def weld_grid(pts: np.ndarray, faces: np.ndarray, weld: np.ndarray, ports: np.ndarray,
              port_pos: np.ndarray, tolerance: float) -> FeatureMesh:
    """Quads ``faces`` over ``pts`` with the ``weld`` vertices merged within
    ``tolerance``, like Blender's Merge by Distance (selected vertices merge
    into the lowest index), and the port numbers and indices of the survivors."""
    target = merge_targets(pts, weld, tolerance)
    keep = target == np.arange(len(pts))
    new_index = np.cumsum(keep) - 1
    corners = new_index[target[faces.ravel()]]
    mesh = PolyMesh(pts[keep], corners, np.arange(0, len(corners) + 1, 4))
    # twins on a port agree and outrank those off it (0 and -1)
    survivor = new_index[target]
    port = np.zeros(mesh.n_vertices, np.int64)
    np.maximum.at(port, survivor, ports)
    port_index = np.full(mesh.n_vertices, -1, np.int64)
    np.maximum.at(port_index, survivor, port_pos)
    return FeatureMesh(mesh, port, port_index)
