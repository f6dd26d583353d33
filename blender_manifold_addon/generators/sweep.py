"""Sweep: a cross-section swept along a path, SLIDE's progressive sweep.

The path is a Blender curve object, the feature's child (``sweep_curve``):
any spline type, open or cyclic, any number of points, with its own tilt and
radius. Blender evaluates it (Bézier handles, NURBS weights) and resamples it
evenly by length into ``segments + 1`` samples (open) or ``segments`` samples
(cyclic), with tilt and radius interpolated; the numpy twin does the same on
a polyline (``resample``, Blender's Resample Curve by count), so a path given
as points — ``Sculpt.sweep``, the tests — is one the feature can be made from.

Everything after the samples is one formula on the math namespace, evaluated
on the path's samples first (the frame) and then on the grid (the profile),
so Geometry Nodes and numpy give the same mesh:

* the tangent T_k is the direction from sample k − 1 to k + 1 (one-sided at
  an open path's ends);
* the *minimal-rotation frame* (parallel transport) carries a normal from
  sample to sample by the least rotation taking T_{k−1} to T_k. It is held as
  an angle θ_k from a reference normal R_k (any normal at right angles to
  T_k): each step's angle γ_k is local, θ_k = γ_1 + … + γ_k a running sum
  (Geometry Nodes' Accumulate Field), so the frame never flips at a sharp
  turn. On a cyclic path the transported frame comes back turned by the
  path's holonomy Θ; θ_k − (k/n)·wrap(Θ) closes it with the least correction,
  spread evenly (as Blender's Minimum Twist does);
* instead of it the normal may point along a fixed up-vector (+Z of the
  feature) or away from the feature's origin (a path on a sphere centred
  there: the ribbon lies on the sphere, *Viae Globi*);
* the curve's tilt and the ``roll`` turn the frame about the tangent, and the
  ``twist`` turns it progressively, twist·u at u = row / segments;
* the profile, scaled by the width (``width`` at the start to ``width_end``
  at the end; on a cyclic path ``width_end`` halfway, back at the start) and
  the curve's radius, sits in the frame: the side S across, the normal N up.

Profiles: a ribbon (open: v from one edge to the other, arched by ``arch``
along N) or a tube (closed: an ellipse of ``aspect`` height over width,
squared towards a rounded rectangle by ``squareness``).

Topology (grid of segments × segments_across quads; cyclic rows weld row
``segments`` to row 0, a tube welds its last column to its first):

=============  =========  ==========================  =====  ==  ==  ===
path           profile    twist                       b      s   χ   ports
=============  =========  ==========================  =====  ==  ==  ===
open           ribbon     any                         1      2   1   border
open           tube       any                         2      2   0   end_a, end_b
cyclic         ribbon     even number of half-turns   2      2   0   edge_a, edge_b
cyclic         ribbon     odd number of half-turns    1      1   0   edge
cyclic         tube       whole symmetry turns        0      2   0   (none)
=============  =========  ==========================  =====  ==  ==  ===

An open sweep is a disk (ribbon) or annulus (tube) whatever the twist. On a
cyclic path the ribbon's row ``segments`` lands on row 0 turned by the twist:
an even number of half-turns keeps v on v (an annulus, two edges), an odd
one puts v on 1 − v (a Möbius band: the edge runs twice round, one loop,
single-sided); V − E + F = nu(nv + 1) − (nu(nv + 1) + nu·nv) + nu·nv = 0 for
both. A tube on a cyclic path is a torus (χ = 0, no border, two-sided: a turn
of the cross-section keeps its inside in). A twist on a cyclic path must land
the profile on itself: a multiple of a half-turn for a ribbon, an ellipse or
a rounded rectangle (with an even number of segments across, for a tube) and
of 1/segments_across of a turn for a circle; ``path_problems`` says so.
"""

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .expr import MathBase, NumpyMath, Point, Value
from .feature import Kind, Param, Port
from .feature import WELD_TOLERANCE, FeatureMesh, grid_faces, weld_grid
from .ribbon import add, cross, dot, scale

RIBBON, TUBE = 0, 1
MINIMAL, UP, RADIAL = 0, 1, 2
#: port names, numbered 1.. in this order; each configuration uses some (see the table)
PORT_NAMES = ("end_a", "end_b", "edge_a", "edge_b", "edge", "border")
#: how close (radians) a cyclic path's twist must be to a whole symmetry turn
TWIST_SLACK = 1e-4
#: a sine or cosine this close to 0 is taken as 0 (Geometry Nodes computes in float32)
ROUNDING = 1e-5


@dataclass
class Path:
    """A path as a polyline: points (n, 3), cyclic or not, and the curve's
    tilt (radians) and radius at each point (0 and 1 when not given)."""
    points: np.ndarray
    cyclic: bool = False
    tilt: np.ndarray = None
    radius: np.ndarray = None

    def __post_init__(self):
        self.points = np.asarray(self.points, dtype=np.float64)
        if self.points.ndim != 2 or self.points.shape[1] != 3:
            raise ValueError(f"a path's points are (x, y, z) rows, not an array of shape "
                             f"{self.points.shape}")
        n = len(self.points)
        self.tilt = np.zeros(n) if self.tilt is None else np.asarray(self.tilt, np.float64)
        self.radius = np.ones(n) if self.radius is None else np.asarray(self.radius,
                                                                         np.float64)
        for name in ("tilt", "radius"):
            if getattr(self, name).shape != (n,):
                raise ValueError(f"the path has {n} points and {getattr(self, name).size} "
                                 f"{name} values: give one a point")


#: the path of a new sweep: a rising arc a little over half round the z axis
DEFAULT_POINTS = tuple((1.5 * math.cos(a), 1.5 * math.sin(a), 0.25 * a)
                       for a in np.linspace(-0.55 * math.pi, 0.55 * math.pi, 25))


def default_path() -> Path:
    return Path(DEFAULT_POINTS)


def sample_count(segments: int, cyclic: bool) -> int:
    """Samples of the path: one per row, the last row of a cyclic one being the first."""
    return int(segments) + (0 if cyclic else 1)


def resample(path: Path, count: int) -> Path:
    """``count`` samples evenly spaced by length along ``path``'s polyline
    (closed if cyclic), tilt and radius interpolated: Blender's Resample Curve
    by count. Returns a Path of the samples."""
    pts = path.points
    loop = np.vstack([pts, pts[:1]]) if path.cyclic else pts
    tilt = np.append(path.tilt, path.tilt[:1]) if path.cyclic else path.tilt
    radius = np.append(path.radius, path.radius[:1]) if path.cyclic else path.radius
    lengths = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(loop, axis=0), axis=1))])
    total = lengths[-1]
    at = total * np.arange(count) / (count if path.cyclic else max(count - 1, 1))
    seg = np.clip(np.searchsorted(lengths, at, side="right") - 1, 0, len(loop) - 2)
    span = lengths[seg + 1] - lengths[seg]
    f = np.where(span > 0, (at - lengths[seg]) / np.where(span > 0, span, 1.0), 0.0)

    def mix(a):
        a = np.asarray(a)
        w = f.reshape(-1, *([1] * (a.ndim - 1)))
        return a[seg] * (1 - w) + a[seg + 1] * w
    return Path(mix(loop), path.cyclic, mix(tilt), mix(radius))


def _normalized(m, a):
    return scale(a, 1.0 / m.max(m.sqrt(dot(a, a)), 1e-12))


def _angle_about(m, a, b, axis):
    """The angle turning unit ``a`` to ``b``'s direction about ``axis`` (both
    at right angles to it)."""
    return m.atan2(dot(cross(a, b), axis), dot(a, b))


def _project(m, a, t):
    """``a`` with its part along unit ``t`` taken out."""
    return add(a, scale(t, -dot(a, t)))


def _eq(m, a, b):
    """1 where integers a and b are equal, else 0."""
    return m.less(m.abs(a - b), 0.5)


def _neighbour(m, k, step, n, cyclic):
    """Index k + step, wrapping round a cyclic path, held at an open one's ends."""
    return m.select(cyclic, m.mod(k + step, n), m.clamp(k + step, 0.0, n - 1.0))


class Samples(Protocol):
    """A resampled path's fields as ``path_frame`` reads them, on ``m``
    (``_NumpyPath`` here, ``sweep_nodes._NodePath`` in Blender)."""
    x: Value
    y: Value
    z: Value
    tilt: Value
    radius: Value
    cyclic: Value
    count: Value
    index: Value


class Take(Protocol):
    """``take(field, sample)``: a per-sample value at a sample index, and the
    ``path_frame`` and radii it reads from (``_NumpyTake``, ``sweep_nodes._NodeTake``)."""
    frame: tuple[Point, Point, Point]
    radius: Value

    def __call__(self, field: Value, sample: Value) -> Value: ...


def path_frame(m: MathBase, path: Samples, p: dict) -> tuple[Point, Point, Point]:
    """Per sample of the path: its point, side S0 and normal N0 (roll, tilt
    and frame mode in, twist not yet). ``path`` has fields x, y, z, tilt,
    radius, cyclic (0/1), count and index (the sample's), on ``m``."""
    n, k, cyc = path.count, path.index, path.cyclic
    here = (path.x, path.y, path.z)
    before, after = _neighbour(m, k, -1.0, n, cyc), _neighbour(m, k, 1.0, n, cyc)
    ahead = tuple(m.at(c, after) for c in here)
    behind = tuple(m.at(c, before) for c in here)
    t = _normalized(m, add(ahead, scale(behind, -1.0)))
    # the reference normal: +Z off the tangent, or +X where the tangent is near vertical
    steep = m.less(0.9, m.abs(t[2]))
    ref = _normalized(m, _project(m, (steep, 0.0, 1.0 - steep), t))
    # minimal rotation: the previous reference normal carried onto this tangent
    t0 = tuple(m.at(c, before) for c in t)
    r0 = tuple(m.at(c, before) for c in ref)
    c = dot(t0, t)
    both = add(t0, t)
    carried = add(r0, scale(both, -dot(t, r0) / m.max(1.0 + c, 1e-6)))
    step = _angle_about(m, ref, carried, t)
    theta = m.accumulate(step) - m.at(step, 0.0)
    turn = m.total(step)
    closing = turn - 2.0 * m.pi * m.floor(turn / (2.0 * m.pi) + 0.5)
    theta = theta - cyc * closing * k / n
    up = _angle_about(m, ref, _project(m, (0.0, 0.0, 1.0), t), t)
    out = _angle_about(m, ref, _project(m, here, t), t)
    mode = p["frame"]
    angle = (_eq(m, mode, MINIMAL) * theta + _eq(m, mode, UP) * up
             + _eq(m, mode, RADIAL) * out + path.tilt + p["roll"])
    b = cross(t, ref)
    cos, sin = m.cos(angle), m.sin(angle)
    normal = add(scale(ref, cos), scale(b, sin))
    side = add(scale(b, cos), scale(ref, -sin))
    return here, side, normal


def profile(m: MathBase, v: Value, width: Value, p: dict) -> tuple[Value, Value]:
    """(across, up) of the profile point at v in [0, 1], for the width here."""
    ribbon = ((v - 0.5) * width, p["arch"] * width * 4.0 * v * (1.0 - v))
    t = 2.0 * m.pi * v
    e = 1.0 - p["squareness"]
    c, s = m.cos(t), m.sin(t)
    sign_c, sign_s = 1.0 - 2.0 * m.less(c, 0.0), 1.0 - 2.0 * m.less(s, 0.0)
    # |cos|^e with cos a rounding off 0 (at a quarter turn) is far off 0 for a
    # small e: values within ROUNDING of 0 count as 0
    c, s = (m.max(m.abs(a) - ROUNDING, 0.0) / (1.0 - ROUNDING) for a in (c, s))
    tube = (0.5 * width * sign_c * c ** e, 0.5 * width * p["aspect"] * sign_s * s ** e)
    closed = _eq(m, p["profile"], TUBE)
    return tuple(m.select(closed, a, b) for a, b in zip(tube, ribbon))


def grid_point(m: MathBase, take: Take, i: Value, j: Value, p: dict, cyclic: Value) -> Point:
    """Position of grid vertex (i, j): row i of segments, column j of
    segments_across. ``take(field, sample)`` reads a per-sample value of
    ``path_frame`` at a sample index."""
    nu, nv = p["segments"], p["segments_across"]
    u, v = i / nu, j / nv
    sample = m.mod(i, nu + 1.0 - cyclic)
    centre, side, normal = (tuple(take(c, sample) for c in vec) for vec in take.frame)
    radius = take(take.radius, sample)
    along = m.select(cyclic, 0.5 - 0.5 * m.cos(2.0 * m.pi * u), u)
    width = m.mix(p["width"], p["width_end"], along) * radius
    twist = p["twist"] * u
    cos, sin = m.cos(twist), m.sin(twist)
    s = add(scale(side, cos), scale(normal, sin))
    n = add(scale(normal, cos), scale(side, -sin))
    across, up = profile(m, v, width, p)
    return add(centre, add(scale(s, across), scale(n, up)))


def half_turns(m: MathBase, p: dict) -> Value:
    return m.floor(p["twist"] / m.pi + 0.5)


def port_and_weld(m: MathBase, i: Value, j: Value, p: dict,
                  cyclic: Value) -> tuple[Value, Value, Value]:
    """(port number, index along it, weld flag) of grid vertex (i, j), as in
    the module's table; twins across a weld get equal numbers and indices."""
    nu, nv = p["segments"], p["segments_across"]
    closed = _eq(m, p["profile"], TUBE)
    first, last = _eq(m, i, 0.0), _eq(m, i, nu)
    lo, hi = _eq(m, j, 0.0), _eq(m, j, nv)
    odd = m.mod(half_turns(m, p), 2.0)
    open_path = 1.0 - cyclic
    ring = m.mod(j, nv)
    number = (open_path * closed * (first + 2.0 * last)
              + cyclic * (1.0 - closed) * (1.0 - odd) * (3.0 * lo + 4.0 * hi)
              + cyclic * (1.0 - closed) * odd * 5.0 * m.max(lo, hi)
              + open_path * (1.0 - closed) * 6.0 * m.max(m.max(first, last), m.max(lo, hi)))
    # the strip's border: the start, edge v1, the end backwards, edge v0 backwards
    border = m.select(first, j, m.select(hi, nv + i, m.select(last, 2.0 * nv + nu - j,
                                                               2.0 * (nv + nu) - i)))
    index = (open_path * closed * ring
             + cyclic * (1.0 - closed) * (1.0 - odd) * m.mod(i, nu)
             + cyclic * (1.0 - closed) * odd * m.select(lo, i, m.mod(nu + i, 2.0 * nu))
             + open_path * (1.0 - closed) * border)
    index = m.select(m.min(number, 1.0), index, -1.0)
    weld = m.min(cyclic * (first + last) + closed * (lo + hi), 1.0)
    return number, index, weld


class _NumpyPath:
    """A resampled Path's fields as ``path_frame`` reads them."""

    def __init__(self, samples):
        self.x, self.y, self.z = samples.points.T
        self.tilt, self.radius = samples.tilt, samples.radius
        self.cyclic = 1.0 if samples.cyclic else 0.0
        self.count = float(len(samples.points))
        self.index = np.arange(len(samples.points), dtype=np.float64)


class _NumpyTake:
    def __init__(self, frame, radius):
        self.frame, self.radius = frame, radius

    def __call__(self, field, sample):
        return field[sample.astype(np.int64)] if np.ndim(field) else field


def size(m: MathBase, p: dict) -> Value:
    return m.max(p["width"], p["width_end"])


def reference_mesh(values: dict, path: Path | None = None) -> FeatureMesh:
    """The sweep of ``path`` (a Path; the default arc if None) with every
    parameter's value in ``values``, evaluated with numpy: a FeatureMesh."""
    path = path or default_path()
    p = dict(values)
    m = NumpyMath()
    nu, nv = int(p["segments"]), int(p["segments_across"])
    cyclic = 1.0 if path.cyclic else 0.0
    samples = resample(path, sample_count(nu, path.cyclic))
    frame = path_frame(m, _NumpyPath(samples), p)
    take = _NumpyTake(frame, samples.radius)
    i, j = np.meshgrid(np.arange(nu + 1.0), np.arange(nv + 1.0), indexing="ij")
    i, j = i.ravel(), j.ravel()
    points = np.stack(np.broadcast_arrays(*grid_point(m, take, i, j, p, cyclic)), axis=1)
    number, index, weld = (np.broadcast_to(a, len(i)) for a in port_and_weld(m, i, j, p, cyclic))
    return weld_grid(points, grid_faces(nu, nv), weld > 0, number.astype(np.int64),
                     index.astype(np.int64), WELD_TOLERANCE * float(size(m, p)))


def topology(values: dict, cyclic: bool) -> dict[str, int]:
    """(borders, sides, euler) the sweep must have, from the module's table."""
    tube = int(values["profile"]) == TUBE
    if not cyclic:
        return {"borders": 2, "sides": 2, "euler": 0} if tube else \
            {"borders": 1, "sides": 2, "euler": 1}
    if tube:
        return {"borders": 0, "sides": 2, "euler": 0}
    odd = int(math.floor(values["twist"] / math.pi + 0.5)) % 2
    return {"borders": 1, "sides": 1, "euler": 0} if odd else \
        {"borders": 2, "sides": 2, "euler": 0}


def port_names(values: dict, cyclic: bool) -> list[str]:
    """The ports the sweep has, of ``PORT_NAMES``."""
    tube = int(values["profile"]) == TUBE
    if not cyclic:
        return ["end_a", "end_b"] if tube else ["border"]
    if tube:
        return []
    return ["edge"] if topology(values, cyclic)["borders"] == 1 else ["edge_a", "edge_b"]


def _where(path, k):
    """Sample ``k`` of a resampled path in words: how far along, and where."""
    n = len(path.points)
    x, y, z = path.points[k]
    along = k / (n if path.cyclic else max(n - 1, 1))
    return f"{100 * along:.0f}% along the path, at ({x:.3g}, {y:.3g}, {z:.3g})"


def extent(values: dict) -> float:
    """How far the profile reaches from the path, at its widest (before the curve's radius)."""
    w = max(values["width"], values["width_end"])
    if int(values["profile"]) == TUBE:
        return 0.5 * w * max(1.0, values["aspect"]) * math.sqrt(2.0)
    return math.hypot(0.5 * w, values["arch"] * w)


def symmetry(values: dict) -> float:
    """The least turn (radians) that lands the profile on itself, as its vertices."""
    nv = int(values["segments_across"])
    if int(values["profile"]) == RIBBON:
        return 2.0 * math.pi if values["arch"] != 0.0 else math.pi
    if values["aspect"] == 1.0 and values["squareness"] == 0.0:
        return 2.0 * math.pi / nv
    return math.pi if nv % 2 == 0 else 2.0 * math.pi


def path_problems(values: dict, path: Path) -> list[str]:
    """Why the sweep of ``path`` (a Path, in the feature's space) with
    ``values`` cannot be built, in words naming where; empty when it can."""
    out = []
    if len(path.points) < 2:
        return [f"its path has {len(path.points)} point(s); a sweep needs at least 2"]
    if path.cyclic and len(path.points) < 3:
        return ["its cyclic path has 2 points; a closed path needs at least 3"]
    if not np.isfinite(path.points).all():
        return ["its path has a point that is not a finite number"]
    nu = int(values["segments"])
    s = resample(path, sample_count(nu, path.cyclic))
    pts, n = s.points, len(s.points)
    seg = np.linalg.norm((np.roll(pts, -1, axis=0) - pts) if path.cyclic else np.diff(pts, axis=0),
                         axis=1)
    if seg.max() <= 0.0:
        return ["its path has no length: every point is at the same place"]
    if path.cyclic:
        sym = symmetry(values)
        turns = values["twist"] / sym
        if abs(turns - round(turns)) * sym > TWIST_SLACK:
            what = ("an arched ribbon" if int(values["profile"]) == RIBBON and values["arch"]
                    else "a ribbon" if int(values["profile"]) == RIBBON else "this tube")
            twist, nearest = math.degrees(values["twist"]), math.degrees(round(turns) * sym)
            out.append(f"its path is closed and its twist of {twist:.4g}° does not close up: "
                       f"{what} lands on itself only after a multiple of "
                       f"{math.degrees(sym):.4g}° (nearest: {nearest:.4g}°)")
    reach = extent(values) * float(np.max(s.radius))
    # the path's bend at each sample: the turn between the chords to the samples a
    # reach away on either side, over their length (so a polyline's corner counts
    # as the bend of the stretch around it, which is what the profile spans)
    w = max(1, int(math.ceil(reach / max(float(np.median(seg)), 1e-300))))
    w = w if path.cyclic else min(w, (n - 1) // 2)
    at = np.arange(n) if path.cyclic else np.arange(w, n - w)
    back, ahead = pts[at] - pts[(at - w) % n], pts[(at + w) % n] - pts[at]
    lb, la = np.linalg.norm(back, axis=1), np.linalg.norm(ahead, axis=1)
    cos = (back * ahead).sum(axis=1) / np.maximum(lb * la, 1e-300)
    bend = np.arccos(np.clip(cos, -1.0, 1.0)) / np.maximum(0.5 * (lb + la), 1e-300)
    if w < 1:
        bend = bend[:0]
    if len(bend) and bend.max() * reach >= 1.0:
        k = int(at[int(np.argmax(bend))])
        out.append(f"its profile, reaching {reach:.3g} from the path, is too wide for the bend "
                   f"{_where(s, k)} (radius of curvature {1.0 / bend.max():.3g}): the sweep "
                   "would fold there; narrow it or smooth the path")
    if int(values["frame"]) in (UP, RADIAL):
        t = np.roll(pts, -1, axis=0) - np.roll(pts, 1, axis=0) if path.cyclic else \
            np.gradient(pts, axis=0)
        t = t / np.maximum(np.linalg.norm(t, axis=1), 1e-300)[:, None]
        up = np.array([0.0, 0.0, 1.0]) if int(values["frame"]) == UP else pts
        up = np.broadcast_to(up, pts.shape)
        off = np.linalg.norm(up - (up * t).sum(axis=1)[:, None] * t, axis=1)
        k = int(np.argmin(off / np.maximum(np.linalg.norm(up, axis=1), 1e-300)))
        if off[k] <= 1e-6 * max(float(np.linalg.norm(up[k])), 1e-300):
            what = "the up-vector (+Z)" if int(values["frame"]) == UP else \
                "the direction from the feature's origin"
            out.append(f"its path runs along {what} {_where(s, k)}, where that frame has no "
                       "normal: take the minimal-rotation frame")
    # two stretches of path closer than the profile's width, that are not neighbours along it
    along = np.concatenate([[0.0], np.cumsum(seg)])[:n]
    total = float(seg.sum())
    gap = np.abs(along[:, None] - along[None, :])
    if path.cyclic:
        gap = np.minimum(gap, total - gap)
    near = np.linalg.norm(pts[:, None] - pts[None, :], axis=2)
    close = (near < 2.0 * reach) & (gap > math.pi * reach)
    if close.any():
        a, b = np.unravel_index(np.argmin(np.where(close, near, np.inf)), near.shape)
        out.append(f"its path comes within {near[a, b]:.3g} of itself, {_where(s, min(a, b))} "
                   f"and {_where(s, max(a, b))}, closer than the profile's width "
                   f"{2.0 * reach:.3g}: the sweep would run into itself")
    return out


KIND = Kind(
    name="sweep",
    colour="rim",
    label="Sweep",
    description="A cross-section (ribbon or tube) swept along a curve you edit as a curve "
                "object, with progressive width and twist",
    params=(
        Param("profile", RIBBON, RIBBON, TUBE, "COUNT",
              description="Cross-section: 0 a ribbon (open, with edges), 1 a tube (closed)"),
        Param("width", 0.4, 0.01, 10.0, description="Width of the cross-section at the start"),
        Param("width_end", 0.4, 0.01, 10.0,
              description="Width at the end (on a closed path: halfway, back at the start)"),
        Param("arch", 0.0, -1.0, 1.0, "NONE",
              description="Ribbon: height of its arch, relative to its width (0 straight)"),
        Param("aspect", 1.0, 0.1, 10.0, "NONE",
              description="Tube: height over width (1 a circle)"),
        Param("squareness", 0.0, 0.0, 0.95, "FACTOR",
              description="Tube: 0 an ellipse, towards 1 a rounded rectangle"),
        Param("twist", math.pi, -8.0 * math.pi, 8.0 * math.pi, "ANGLE",
              description="Turn of the cross-section about the path from start to end; on a "
                          "closed path an odd number of half-turns makes a ribbon a Möbius band"),
        Param("roll", 0.0, -math.pi, math.pi, "ANGLE",
              description="Turn of the cross-section about the path everywhere, on top of the "
                          "curve's tilt"),
        Param("frame", MINIMAL, MINIMAL, RADIAL, "COUNT",
              description="Which way is up for the cross-section: 0 minimal rotation (never "
                          "flips), 1 the feature's +Z, 2 away from the feature's origin"),
        Param("segments", 48, 4, 512, "COUNT", description="Quads along the path"),
        Param("segments_across", 4, 3, 64, "COUNT",
              description="Quads across (around, for a tube)"),
    ),
    patches=[],
    ports=tuple(Port(name, ()) for name in PORT_NAMES),
    size=size,
    test_wall=1 / 10,
    icon="CURVE_PATH",
    evaluate=reference_mesh,
    topology_of=lambda values: topology(values, cyclic=False),
)
