"""Clearance: walls that come too close, and passages too narrow to clear.

Both are measured on the air side of the surface, from points sampled over
it (per triangle the centres of a grid of cells no wider than the sampling
spacing, laid along the two edges at its squarest corner) and binned in a
uniform grid (``neighbours.CellGrid``; Blender has no scipy), whose cells
also know the spread of their normals, so that the queries below skip the
cells of the wall they start from (nothing there looks back at them):

- **gaps**: at every sample ``p`` with outward normal ``n`` a ball of radius
  ``min_gap`` touches the surface from outside, centred at ``p + n·min_gap``.
  The own surface stays outside that ball unless it bends tighter than the
  ball; another part of the wall that comes within it is closer than
  2·``min_gap``. Each sample in that ball counts when its triangle shares no
  vertex with ``p``'s (not neighbours on the surface), the two faces face each other
  (normals more than 90° apart), the exact closest point of that triangle
  lies on the air side of both, and the two are walls, not the sides of a
  concave crease (``apart``: head-on, or far apart along the surface): the
  gap is the exact distance from ``p`` to that triangle. Walls closer than
  ``min_gap`` would fuse (an error).
- **bores**: from each sample a ray runs along the outward normal across the
  air until it comes within one spacing of a sample on a face that looks
  back at it. It skips ahead through cells known to be empty (for every grid
  cell, how many cells away the nearest sample is, by dilation); near the
  surface it steps a spacing at a time, looking for such samples; the
  distance to that face's plane along the ray is the passage's width there,
  where the two are walls (``apart``, as for gaps, with a detour of 1.2) and
  the crossing lies beyond one spacing (nearer, the ray had crossed a wall
  before its first look).
  Through a tunnel, a stub or a funnel throat this is the bore; between two
  walls it is the gap between them (a passage as hard to clear of support).
  This is an approximation: the width is measured along normals only (exact
  for parallel walls and round bores, an over-estimate where the walls meet
  at an angle), passages narrower than two spacings are left to the gap check,
  and the spacing (``min_bore``/10) bounds the accuracy of curved walls.

Both reach no farther than they judge: gaps up to 2·``min_gap``, bores up
to ``min_bore``. The work is bounded: beyond ``MAX_SAMPLES`` the spacing grows until they
fit (or, for a mesh of more than half as many triangles, until there are
two samples per triangle), and a warning says how coarse it got; the bores' grid grows its cells
beyond ``MAX_CELLS``. What that needs is estimated before anything is
sampled, and a check that would need more memory than is free is refused
with the numbers (``budget.BudgetError``)."""

from dataclasses import dataclass

import numpy as np

from . import budget
from .detour import EdgeGraph, close_along
from .findings import WARNING, Finding, worst_per_region
from .neighbours import MAX_PAIRS, CellGrid, stable_order
from .printer import PrinterSettings
from .vectors import column_bounds, row_norms

MAX_SAMPLES = 2_000_000
#: cells of the grid the bores' rays skip through, at most (one byte each)
MAX_CELLS = 64_000_000
#: the grids' cells: the gap ball's radius, and the bores' sampling spacing times these
GAP_CELL = 1.5
BORE_CELL = 1.0
#: bytes held per sample at a check's peak (samples, grid, per-sample results), about,
#: and at most by the grids' cells (the dense look-up table, the bores' layers) and a
#: batch of candidate pairs (``neighbours.MAX_PAIRS``, twice, about 320 bytes a pair
#: with the closest points found for them)
BYTES_PER_SAMPLE = 250
BYTES_GRIDS = 4 * (1 << 24) + 3 * MAX_CELLS + 2 * MAX_PAIRS * 320
#: walls count when they face each other across air (the segment between the
#: two points leaves one surface outward and reaches the other from outside)
#: and either face each other head-on (normals more than about 154° apart:
#: their cosine below ``HEAD_ON``) or are far apart along the surface, the
#: surface between the two points longer than ``*_DETOUR`` times their straight
#: distance. The two sides of a concave crease are close along the surface too:
#: a V-groove of opening θ has a detour of 1/sin(θ/2), a fillet less, and faces
#: at 180° − θ. Both are measured from corner to corner (``detour``, no
#: legs), so that a crease never looks longer than it is. For gaps the detour
#: is 4: creases opening wider than 29° (35° on a coarse mesh, whose edges
#: zigzag) are never a gap; those narrower than 26° (head-on) are slits that
#: fuse, and so is a torus's hole narrower than the gap (head-on across it).
#: For bores 1.2: under the π/2 of a round bore (half way round it, against
#: straight across) and the (k/2 − 1)·tan(π/k) of a bore of k ≥ 8 flat sides,
#: corner to corner. The search is slow for wide passages; walls head-on need none.
HEAD_ON = -0.9
GAP_DETOUR = 4.0
BORE_DETOUR = 1.2
#: steps per ray, at most
MAX_STEPS = 64
#: gap queries looked up at once (their offset points and normals are made a slab at a time)
SLAB = 1 << 18


@dataclass
class Samples:
    points: np.ndarray
    face: np.ndarray
    spacing: float


def squarest_corner(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Per triangle, its corner (0, 1, 2) with the angle closest to a right
    angle (the two edges at it span the least parallelogram): where
    ``surface_samples`` lays its grids from, at any spacing."""
    p = vertices[triangles]
    sines = []
    for k in range(3):
        e0, e1 = p[:, (k + 1) % 3] - p[:, k], p[:, (k + 2) % 3] - p[:, k]
        sines.append(row_norms(np.cross(e0, e1))
                     / np.maximum(row_norms(e0) * row_norms(e1), 1e-300))
    return np.argmax(sines, axis=0).astype(np.int8)


def _cuts(widths: np.ndarray, spacing: float) -> np.ndarray:
    """Cuts along the first corner's two edges, ``widths`` (m, 2) being √2 times
    their lengths: cells of the grid they make are no wider than ``spacing`` (m, 2)."""
    return np.maximum(1, np.ceil(widths / spacing)).astype(np.int64)


def _grid(k1: int, k2: int) -> np.ndarray:
    """(u, v) of the cell centres of a k1 × k2 grid on the unit square that
    fall in the triangle u + v <= 1 (at least its centroid)."""
    u, v = np.meshgrid((np.arange(k1) + 0.5) / k1, (np.arange(k2) + 0.5) / k2, indexing="ij")
    uv = np.stack([u.ravel(), v.ravel()], 1)
    uv = uv[uv.sum(1) <= 1]
    return uv if len(uv) else np.array([[1 / 3, 1 / 3]])


def _shapes(cuts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The grid shapes (k, 2) of ``cuts`` in lexicographic order, and each
    triangle's shape (an index into them)."""
    key = cuts[:, 0] * (int(cuts[:, 1].max()) + 1) + cuts[:, 1] if len(cuts) else cuts[:, 0]
    _, first, which = np.unique(key, return_index=True, return_inverse=True)
    return cuts[first], which.ravel()


def _grid_count(k1: int, k2: int) -> int:
    """``len(_grid(k1, k2))`` without making the grid (a huge triangle's would
    not fit in memory): per row u, the v with u + v <= 1 are a prefix (the
    sum rounds monotonically), found by bisection and made exact at its end."""
    u, v = (np.arange(k1) + 0.5) / k1, (np.arange(k2) + 0.5) / k2
    c = np.searchsorted(v, 1 - u, side="right")
    for _ in range(3):  # the rounding of 1 - u moves the bisection by an element at most
        c -= (c > 0) & (u + v[np.maximum(c - 1, 0)] > 1)
        c += (c < k2) & (u + v[np.minimum(c, k2 - 1)] <= 1)
    return max(1, int(c.sum()))


def _count(cuts: np.ndarray) -> int:
    """The samples the cuts keep: per grid shape, the cell centres in the triangle."""
    shapes, which = _shapes(cuts)
    many = np.bincount(which, minlength=len(shapes))
    return int(sum(_grid_count(int(k1), int(k2)) * int(m) for (k1, k2), m in zip(shapes, many)))


def memory_need(n_samples: int) -> int:
    """Bytes a check of ``n_samples`` samples needs at its peak, at most."""
    return n_samples * BYTES_PER_SAMPLE + BYTES_GRIDS


def check_memory(n_samples: int, spacing: float, limit: int | None = None) -> None:
    """Raise ``budget.BudgetError`` if sampling up to ``n_samples`` points
    needs more than ``limit`` bytes (default: the memory available)."""
    need = memory_need(n_samples)
    where = "the limit given"
    if limit is None:
        limit, where = budget.available(), "the memory available"
    if limit is not None and need > limit:
        raise budget.BudgetError(
            f"the print checks would sample up to {n_samples:,} points every {spacing:.3g} mm and "
            f"need about {need / 1e9:.3g} GB, more than {where} ({limit / 1e9:.3g} GB): "
            f"raise the minimum gap and bore, or check a smaller print")


def surface_samples(vertices: np.ndarray, triangles: np.ndarray, spacing: float,
                    max_samples: int = MAX_SAMPLES, memory: int | None = None,
                    squarest: np.ndarray | None = None) -> Samples:
    """Samples at most about ``spacing`` apart (coarser if more than
    ``max_samples``): per triangle the cell centres of a grid along the two
    edges at its squarest corner, so a sliver gets a row, not a square.
    Every triangle keeps a sample, so a mesh of more than ``max_samples / 2``
    triangles may have twice as many samples as triangles (a budget of one
    per triangle would leave only the widest triangle's spacing, too coarse
    for the rest).
    ``memory`` bounds the bytes the check may use (``check_memory``);
    ``squarest``: ``squarest_corner(vertices, triangles)``, if already found."""
    if squarest is None:
        squarest = squarest_corner(vertices, triangles)
    # the corners, the squarest first
    turned = (squarest[:, None] + np.arange(3)) % 3
    p = vertices[np.take_along_axis(triangles, turned, axis=1)]
    widths = np.sqrt(2) * row_norms((p[:, 1:] - p[:, :1]).reshape(-1, 3)).reshape(-1, 2)
    most = max(max_samples, 2 * len(p))
    cuts = _cuts(widths, spacing)
    count = _count(cuts)
    while count > most:
        spacing *= 1.05 * np.sqrt(count / most)
        cuts = _cuts(widths, spacing)
        count = _count(cuts)
    check_memory(count, spacing, memory)
    pairs, which = _shapes(cuts)
    by_shape = stable_order(which)
    bounds = np.searchsorted(which[by_shape], np.arange(len(pairs) + 1))
    points, face = [], []
    for g, (k1, k2) in enumerate(pairs):  # one pass per grid shape
        rows = by_shape[bounds[g]:bounds[g + 1]]
        uv = _grid(int(k1), int(k2))
        a = p[rows, 0][:, None]
        points.append((a + uv[:, :1] * (p[rows, 1][:, None] - a)
                       + uv[:, 1:] * (p[rows, 2][:, None] - a)).reshape(-1, 3))
        face.append(np.repeat(rows, len(uv)))
    points, face = np.concatenate(points), np.concatenate(face)
    return Samples(points, face, float(spacing))


def closest_on_triangles(x: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """The point of each triangle ``corners[i]`` (3, 3) closest to ``x[i]``."""
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    e0, e1 = b - a, c - a
    n = np.cross(e0, e1)
    n /= row_norms(n)[:, None]
    q = x - np.einsum("ij,ij->i", x - a, n)[:, None] * n
    d = q - a
    g = np.einsum("ij,ij->i", e0, e0), np.einsum("ij,ij->i", e0, e1), np.einsum("ij,ij->i", e1, e1)
    h0, h1 = np.einsum("ij,ij->i", d, e0), np.einsum("ij,ij->i", d, e1)
    det = g[0] * g[2] - g[1] ** 2
    v, w = (g[2] * h0 - g[1] * h1) / det, (g[0] * h1 - g[1] * h0) / det
    inside = (v >= 0) & (w >= 0) & (v + w <= 1)
    best = np.where(inside[:, None], q, np.nan)
    dist = np.where(inside, row_norms(x - q), np.inf)
    for s, e in ((a, b), (b, c), (c, a)):
        t = np.clip(np.einsum("ij,ij->i", x - s, e - s) / np.einsum("ij,ij->i", e - s, e - s), 0, 1)
        y = s + t[:, None] * (e - s)
        dy = row_norms(x - y)
        closer = dy < dist
        best[closer], dist[closer] = y[closer], dy[closer]
    return best


def _neighbours(triangles: np.ndarray, fa: np.ndarray, fb: np.ndarray) -> np.ndarray:
    """Whether triangles ``fa[i]`` and ``fb[i]`` share a vertex."""
    ta, tb = triangles[fa], triangles[fb]
    out = np.zeros(len(fa), bool)
    for i in range(3):
        for j in range(3):
            out |= ta[:, i] == tb[:, j]
    return out


@dataclass
class Clearance:
    #: per sample: the width measured there (inf: nothing within reach)
    width: np.ndarray
    samples: Samples
    #: the face across of each measure (-1: none)
    other_face: np.ndarray
    #: the samples measured (sorted), and the far point of each measure
    measured: np.ndarray
    far_points: np.ndarray

    def other(self, j: np.ndarray) -> np.ndarray:
        """The far points of the measures at samples ``j`` (measured ones)."""
        return self.far_points[np.searchsorted(self.measured, j)]

    @property
    def narrowest(self) -> float | None:
        return float(self.width.min()) if np.isfinite(self.width).any() else None

    def findings(self, check: str, severity: str, limit: float, floor: float,
                 triangles: np.ndarray, message: str) -> list[Finding]:
        """One finding per region of faces where the width is in [floor, limit),
        the faces across joined to the region."""
        bad = np.flatnonzero((self.width < limit) & (self.width >= floor))
        if not len(bad):
            return []
        near, far = self.samples.face[bad], self.other_face[bad]
        face = np.r_[near, far]
        bad = np.r_[bad, bad]
        order = np.lexsort((self.width[bad], face))
        first = order[np.r_[True, face[order][1:] != face[order][:-1]]]
        faces, worst = face[first], bad[first]
        out = []
        for group, i in worst_per_region(triangles, faces, self.width[worst], (near, far)):
            j = worst[i]
            where = (0.5 * (self.samples.points[j] + self.other(j))).tolist()
            out.append(Finding(check, severity, message.format(width=self.width[j], limit=limit),
                               group, location=where, value=float(self.width[j])))
        return out


def coarse_finding(check: str, samples: Samples, wanted: float) -> list[Finding]:
    if samples.spacing <= wanted * (1 + 1e-9):
        return []
    return [Finding(check, WARNING, f"sampled every {samples.spacing:.3g} mm instead of "
                    f"{wanted:.3g} mm ({len(samples.points):,} samples; every {wanted:.3g} mm "
                    f"would take more than {MAX_SAMPLES:,}): narrow places may be missed",
                    element="none", value=samples.spacing)]


def apart(graph: EdgeGraph, p: np.ndarray, fa: np.ndarray, q: np.ndarray, fb: np.ndarray,
          normals: np.ndarray, width: np.ndarray, detour: float, legs: bool = True
          ) -> np.ndarray:
    """Which pairs of points ``p`` (on faces ``fa``) and ``q`` (on ``fb``),
    ``width`` apart and facing each other across air, are walls: head-on, or
    no path along the surface between them ``detour`` times as long as
    ``width`` or shorter (``detour.close_along``). Pairs of the same two faces
    are judged once, by the narrowest: the one a finding would name."""
    out = np.einsum("ij,ij->i", normals[fa], normals[fb]) < HEAD_ON
    ask = np.flatnonzero(~out)
    key = fa[ask] * len(normals) + fb[ask]
    order = np.lexsort((width[ask], key))
    first = np.r_[True, key[order][1:] != key[order][:-1]] if len(ask) else np.zeros(0, bool)
    one = ask[order[first]]
    verdict = ~close_along(graph, p[one], fa[one], q[one], fb[one], detour * width[one], legs)
    out[ask[order]] = verdict[np.cumsum(first) - 1]
    return out


def gaps(vertices: np.ndarray, triangles: np.ndarray, normals: np.ndarray,
         settings: PrinterSettings, max_samples: int = MAX_SAMPLES,
         memory: int | None = None, graph: EdgeGraph | None = None,
         squarest: np.ndarray | None = None) -> Clearance:
    """Gaps narrower than 2·``min_gap`` between walls facing each other
    across air, far apart along the surface (``GAP_DETOUR``); ``graph``, the
    mesh's edges, and ``squarest`` (``squarest_corner``), if already made."""
    graph = graph or EdgeGraph(vertices, triangles)
    r = settings.min_gap
    s = surface_samples(vertices, triangles, r / 2, max_samples, memory, squarest)
    grid = CellGrid(s.points, GAP_CELL * r, normals[s.face])
    n = len(s.points)
    width, other_face = np.full(n, np.inf), np.full(n, -1)
    hits, points = [], []  # where the width was set, and the point across, in that order
    # every sample inside the ball touching each sample from the air side, a slab of
    # queries and a batch of pairs at a time
    for lo in range(0, n, SLAB):
        nrm = normals[s.face[lo:lo + SLAB]]
        for i, j, _ in grid.batches(s.points[lo:lo + SLAB] + r * nrm, r * (1 - 1e-9), nrm):
            i = i + lo
            fa, fb = s.face[i], s.face[j]
            ok = ~_neighbours(triangles, fa, fb) & \
                (np.einsum("ij,ij->i", normals[fa], normals[fb]) < 0)
            i, fa, fb = i[ok], fa[ok], fb[ok]
            q = closest_on_triangles(s.points[i], vertices[triangles[fb]])
            step = q - s.points[i]
            air = (np.einsum("ij,ij->i", step, normals[fa]) > 0) & \
                  (np.einsum("ij,ij->i", step, normals[fb]) < 0)
            i, fa, fb, q, dist = i[air], fa[air], fb[air], q[air], row_norms(step[air])
            far = apart(graph, s.points[i], fa, q, fb, normals, dist, GAP_DETOUR, legs=False)
            i, fb, q, dist = i[far], fb[far], q[far], dist[far]
            order = np.lexsort((dist, i))
            first = order[np.r_[True, i[order][1:] != i[order][:-1]]] if len(i) else order
            i, fb, q, dist = i[first], fb[first], q[first], dist[first]
            closer = dist < width[i]
            i = i[closer]
            width[i], other_face[i] = dist[closer], fb[closer]
            hits.append(i)
            points.append(q[closer])
    return Clearance(width, s, other_face, *_last(hits, points))


def _last(hits: list, points: list) -> tuple[np.ndarray, np.ndarray]:
    """The samples given a width (sorted) and the point across of each, the
    last given of those set several times (each set only where narrower)."""
    i = np.concatenate([np.zeros(0, np.int64)] + hits)
    x = np.concatenate([np.zeros((0, 3))] + points)
    order = stable_order(i)  # (in the order given among the same sample)
    i, x = i[order], x[order]
    last = np.flatnonzero(np.r_[i[1:] != i[:-1], True]) if len(i) else np.zeros(0, np.int64)
    return i[last], x[last]


def clear_layers(grid: CellGrid, layers: int) -> np.ndarray:
    """Per cell of ``grid`` (dense, ``grid.dims``), how many cells away the
    nearest occupied one is (0: occupied; at most ``layers``), counting a step
    to any of the 26 cells around: a point in a cell ``k`` away is at least
    ``(k - 1)·cell`` from every point, a safe step for a ray.

    The occupied cells are grown by the 3×3×3 box ``layers - 1`` times, 64
    cells to a word along the last axis (an eighth of the bytes of a bool per
    cell, and each operation on 64 at once), and each cell counts the growths
    that have not yet reached it in binary, a bit plane per digit."""
    occupied = np.zeros(grid.n_cells, dtype=bool)
    occupied[grid.cells] = True
    grown, last = _packed(occupied.reshape(grid.dims))
    del occupied
    planes = [np.zeros_like(grown) for _ in range(int(layers).bit_length())]
    for k in range(1, layers + 1):
        _add_bits(planes, ~grown)
        if k < layers:
            grown = _grow(grown, last)
    # the counts, a slab of rows at a time (unpacking whole planes would take their
    # bytes twice over); the padding is counted too, and left out
    out = np.empty(grid.dims, np.uint8)
    for lo in range(0, grid.dims[0], 16):
        rows = slice(lo, lo + 16)
        out[rows] = sum(_unpacked(plane[rows], grid.dims[2]) << np.uint8(bit)
                        for bit, plane in enumerate(planes))
    return out


_ONE, _TOP = np.uint64(1), np.uint64(63)


def _packed(cells: np.ndarray) -> tuple[np.ndarray, np.uint64]:
    """A 3-D bool array as words (d0, d1, w) of 64 cells along the last axis,
    cell ``64·j + i`` at bit ``i`` of word ``j``; and the mask of the last
    word's bits that are cells (the rest are padding, kept 0)."""
    words = cells.shape[2] // 64 + 1  # (the last bit of a row always padding, for ``_grow``)
    bits = np.packbits(cells, axis=2, bitorder="little")
    padded = np.zeros(cells.shape[:2] + (8 * words,), np.uint8)
    padded[..., :bits.shape[2]] = bits
    return padded.view("<u8"), np.uint64((1 << (cells.shape[2] - 64 * (words - 1))) - 1)


def _unpacked(words: np.ndarray, length: int) -> np.ndarray:
    """The cells (d0, d1, ``length``) of words made by ``_packed``, as 0 and 1."""
    return np.unpackbits(words.view(np.uint8), axis=2, count=length, bitorder="little")


def _grow(words: np.ndarray, last: np.uint64) -> np.ndarray:
    """The cells of packed ``words`` grown by one cell all round (the 3×3×3
    box, one axis at a time)."""
    for axis in range(2):
        ahead = [slice(None)] * 3
        behind = [slice(None)] * 3
        ahead[axis], behind[axis] = slice(1, None), slice(None, -1)
        spread = words.copy()
        spread[tuple(ahead)] |= words[tuple(behind)]
        spread[tuple(behind)] |= words[tuple(ahead)]
        words = spread
    # along the last axis: each bit to its neighbours, across words at their ends (in
    # the flat array: from one row into the next only a padding bit, cleared after)
    spread = words | (words << _ONE) | (words >> _ONE)
    flat, into = words.reshape(-1), spread.reshape(-1)
    into[1:] |= flat[:-1] >> _TOP
    into[:-1] |= flat[1:] << _TOP
    spread[..., -1] &= last
    return spread


def _add_bits(planes: list[np.ndarray], bits: np.ndarray) -> None:
    """Add ``bits`` (0 or 1 per bit) to the binary counters held a bit plane
    per digit (least first), in place."""
    carry = bits
    for plane in planes:
        carry, plane[...] = plane & carry, plane ^ carry


class _Normals:
    """The samples' normals, looked up through their faces' (not copied whole)."""

    def __init__(self, normals: np.ndarray, face: np.ndarray):
        self.normals, self.face = normals, face

    def __getitem__(self, i: np.ndarray) -> np.ndarray:
        return self.normals[self.face[i]]


#: a sample ends a ray only if it looks back at it at least this much (the cosine):
#: the wall across a passage does; a wall the ray grazes, such as the thickness
#: strip along a rim beside the sheet it starts from, does not
LOOKS_BACK = -0.2


def _arrivals(grid: CellGrid, x: np.ndarray, rays: np.ndarray, nrm: "_Normals", h: float
              ) -> tuple[np.ndarray, np.ndarray]:
    """The rays (of ``rays``, at ``x``) that came within ``h`` of a sample
    looking back at them, and the nearest such sample of each."""
    nearest, sample = np.full(len(x), np.inf), np.full(len(x), -1)
    for q, j, d in grid.batches(x, h, nrm[rays]):
        back = (np.einsum("ij,ij->i", nrm[j], nrm[rays[q]]) < LOOKS_BACK) & (d < h)
        q, j, d = q[back], j[back], d[back]
        order = np.lexsort((d, q))
        first = order[np.r_[True, q[order][1:] != q[order][:-1]]] if len(q) else order
        q, j, d = q[first], j[first], d[first]
        closer = d < nearest[q]
        nearest[q[closer]], sample[q[closer]] = d[closer], j[closer]
    hit = np.flatnonzero(sample >= 0)
    return rays[hit], sample[hit]


def bores(vertices: np.ndarray, triangles: np.ndarray, normals: np.ndarray,
          settings: PrinterSettings, max_samples: int = MAX_SAMPLES,
          memory: int | None = None, graph: EdgeGraph | None = None,
          squarest: np.ndarray | None = None) -> Clearance:
    """Widths of passages, along normals, up to ``min_bore``, between
    walls far apart along the surface (``BORE_DETOUR``); ``graph`` and
    ``squarest`` as for ``gaps``."""
    graph = graph or EdgeGraph(vertices, triangles)
    reach = settings.min_bore
    s = surface_samples(vertices, triangles, settings.min_bore / 10, max_samples, memory,
                        squarest)
    h, n = s.spacing, len(s.points)
    lo, hi = column_bounds(s.points)
    # cells of two spacings, larger if the box would hold more than MAX_CELLS of them
    cell = max(BORE_CELL * h, float(np.prod(hi - lo + 4 * BORE_CELL * h) / MAX_CELLS) ** (1 / 3))
    nrm = _Normals(normals, s.face)
    grid = CellGrid(s.points, cell, normals[s.face])
    layers = int(np.ceil(reach / cell)) + 2
    far = clear_layers(grid, layers).ravel()
    width, other_face = np.full(n, np.inf), np.full(n, -1)
    hits, points = [], []  # where the width was set, and the point across
    depth = np.full(n, 2 * h)
    live = np.arange(n)
    for _ in range(MAX_STEPS):
        if not len(live):
            break
        x = s.points[live] + depth[live, None] * nrm[live]
        top = grid.origin + grid.dims * cell
        inside = np.ones(len(x), bool)
        for axis in range(3):
            inside &= (x[:, axis] >= grid.origin[axis]) & (x[:, axis] < top[axis])
        k = np.where(inside, far[grid.keys(x)], layers)
        near = np.flatnonzero(k <= 1)
        hit, j_hit = _arrivals(grid, x[near], live[near], nrm, h)
        arrived = np.zeros(n, dtype=bool)
        arrived[hit] = True
        fb = s.face[j_hit]
        facing = np.einsum("ij,ij->i", normals[fb], nrm[hit])
        good = ~_neighbours(triangles, s.face[hit], fb)
        hit, j_hit, facing = hit[good], j_hit[good], facing[good]
        along = np.einsum("ij,ij->i", s.points[j_hit] - s.points[hit], normals[s.face[j_hit]])
        plane = along / facing
        across = s.points[hit] + plane[:, None] * nrm[hit]
        walls = (plane >= h) & (plane < reach)
        walls[walls] = apart(graph, s.points[hit[walls]], s.face[hit[walls]], across[walls],
                             s.face[j_hit[walls]], normals, plane[walls], BORE_DETOUR, legs=False)
        hit, j_hit, plane, across = hit[walls], j_hit[walls], plane[walls], across[walls]
        width[hit] = plane
        other_face[hit] = s.face[j_hit]
        hits.append(hit)
        points.append(across)
        # away from the surface by the cells known empty; near it, by the ball known empty
        step = np.where(k <= 1, h, (k.astype(float) - 1) * cell)
        depth[live] += step
        live = live[~arrived[live] & inside]
        live = live[depth[live] < reach]
    return Clearance(width, s, other_face, *_last(hits, points))
