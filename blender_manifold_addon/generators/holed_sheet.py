"""A sheet with round holes, made of rectangular patches that weld.

The sheet is a grid of ``columns`` × ``rows`` blocks, every block ``k``
quads a side (``k`` is a COUNT parameter); some blocks are holes. Each row of
blocks is cut at its holes into runs of open blocks, one patch per run, so
neighbouring patches meet along whole block borders and weld there.

Positions go through domain coordinates (a, b): the kind gives the block
edges as formulas of the parameters (so shape parameters slide the blocks
without changing any count) and a map from (a, b) to space. ``hole_point``
walks a hole's border ring with the very same formulas, so a tube whose
first row is that ring welds to the sheet vertex for vertex.

A hole is a block left out, but its ring is not left square: each ring
vertex moves in (a, b) straight towards the block's centre onto the largest
ellipse in the block that the map's stretch along a and along b at the
centre makes a circle (its shear is left), and every other vertex stays
where the grid puts it. The move only pulls ring vertices inwards, so no
quad around a hole turns over.

With ``periodic`` the a direction wraps around (a tube of blocks): block
edge ``columns`` is edge 0 one period on, and runs may cross the seam.
"""

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from .expr import MathBase, Point, Value
from .feature import Patch, Side

ALL_SIDES = ("u0", "u1", "v0", "v1")
#: how near (in blocks along a run, or in v) a vertex counts as on a ring
ON_RING = 1e-3


@dataclass(frozen=True)
class HoledSheet:
    columns: int
    rows: int
    #: (column, row) blocks left open
    holes: frozenset
    #: column_edges(m, p) -> columns + 1 increasing values of a
    column_edges: Callable[[MathBase, dict], Sequence]
    #: row_edges(m, p) -> rows + 1 increasing values of b
    row_edges: Callable[[MathBase, dict], Sequence]
    #: point(m, a, b, p) -> (x, y, z)
    point: Callable[[MathBase, Value, Value, dict], Point]
    #: the parameter giving the quads along a block side
    count: str = "segments"
    periodic: bool = False

    def runs(self) -> list[tuple[int, int, int]]:
        """(row, first column, number of blocks) of every patch, row by row;
        the runs of a periodic row start right after a hole."""
        out = []
        for r in range(self.rows):
            cut = sorted(c for c, row in self.holes if row == r)
            if not cut:
                out.append((r, 0, self.columns))
                continue
            if self.periodic:
                bounds = zip(cut, cut[1:] + [cut[0] + self.columns])
            else:
                bounds = zip([-1] + cut, cut + [self.columns])
            out += [(r, lo + 1, hi - lo - 1) for lo, hi in bounds if hi - lo > 1]
        return out

    def patches(self) -> list[Patch]:
        return [Patch(counts=self._counts(n), position=self._position(r, c, n), weld=ALL_SIDES)
                for r, c, n in self.runs()]

    def _counts(self, blocks):
        return lambda p: (blocks * p[self.count], p[self.count])

    def _edge(self, edges, index):
        """Edge ``index`` of a list, one period on past the end (periodic)."""
        if index < len(edges):
            return edges[index]
        return edges[index - self.columns] + (edges[-1] - edges[0])

    def _across(self, m, edges, first, blocks, t):
        """Domain coordinate at ``t`` blocks (0..blocks) from edge ``first``:
        linear inside each block, so a block's k quads share its width."""
        e = [self._edge(edges, first + n) for n in range(blocks + 1)]
        if blocks == 1:
            return e[0] + (e[1] - e[0]) * t
        out = e[0]
        for n in range(blocks):
            out = out + (e[n + 1] - e[n]) * m.clamp(t - n, 0.0, 1.0)
        return out

    def _position(self, row, first, blocks):
        rings = self._rings(row, first, blocks)

        def position(m, u, v, p):
            t = u * blocks
            a = self._across(m, self.column_edges(m, p), first, blocks, t)
            b = self._across(m, self.row_edges(m, p), row, 1, v)
            for hole, on in rings:
                a, b = self._round(m, hole, a, b, p, on(m, t, v))
            return self.point(m, a, b, p)
        return position

    def _rings(self, row, first, blocks):
        """The holes whose rings touch a run, each with on(m, t, v): 1 on
        that ring, else 0 (``t`` in blocks along the run, ``v`` across).
        In a periodic sheet a hole is also met a period on or back."""
        shifts = (-self.columns, 0, self.columns) if self.periodic else (0,)
        out = []
        for c, r in sorted(self.holes, key=lambda h: (h[1], h[0])):
            pieces = []
            for lo in (c - first + k for k in shifts):
                if r == row and lo in (-1, blocks):
                    pieces.append((max(lo, 0), max(lo, 0), None))
                elif abs(r - row) == 1 and -1 <= lo <= blocks:
                    pieces.append((max(lo, 0), min(lo + 1, blocks), float(r > row)))
            if pieces:
                out.append(((c, r), lambda m, t, v, pieces=pieces:
                            sum(_within(m, t, lo, hi) * (1.0 if side is None else
                                                         _within(m, v, side, side))
                                for lo, hi, side in pieces)))
        return out

    def _round(self, m, hole, a, b, p, on):
        """(a, b) moved, where ``on`` is 1, from the border of ``hole``'s
        block straight towards its centre onto the largest ellipse in the
        block that the map's stretch along a and b there makes a circle."""
        c, r = hole
        ce, re = self.column_edges(m, p), self.row_edges(m, p)
        half_a, half_b = 0.5 * (ce[c + 1] - ce[c]), 0.5 * (re[r + 1] - re[r])
        da, db = a - (ce[c] + half_a), b - (re[r] + half_b)
        if self.periodic:
            period = ce[-1] - ce[0]
            da = m.mod(da + 0.5 * period, period) - 0.5 * period
        # the squared lengths in space of a step along a and along b
        e, g = self._stretch(m, ce[c] + half_a, re[r] + half_b, half_a, half_b, p)
        fit = m.min(e * half_a * half_a, g * half_b * half_b)
        shrink = on * (m.sqrt(fit / (e * da * da + g * db * db)) - 1.0)
        return a + da * shrink, b + db * shrink

    def _stretch(self, m, a, b, half_a, half_b, p):
        """The squared lengths of the map's derivatives along a and along b
        at (a, b), by central differences over a hundredth of the block."""
        step_a, step_b = 0.01 * half_a, 0.01 * half_b
        ja = zip(self.point(m, a + step_a, b, p), self.point(m, a - step_a, b, p))
        jb = zip(self.point(m, a, b + step_b, p), self.point(m, a, b - step_b, p))
        return (sum(((x1 - x0) / (2.0 * step_a)) ** 2 for x1, x0 in ja),
                sum(((y1 - y0) / (2.0 * step_b)) ** 2 for y1, y0 in jb))

    def hole_point(self, m: MathBase, hole: tuple[int, int], t: Value, p: dict) -> Point:
        """The point at ``t`` (0..4, one unit a side) along a hole's ring:
        from its (low a, low b) corner, first along a, counterclockwise in
        (a, b). ``t = 4u`` on a tube of ``4k`` quads around."""
        c, r = hole
        ce, re = self.column_edges(m, p), self.row_edges(m, p)
        da = m.clamp(t, 0.0, 1.0) - m.clamp(t - 2.0, 0.0, 1.0)
        db = m.clamp(t - 1.0, 0.0, 1.0) - m.clamp(t - 3.0, 0.0, 1.0)
        a, b = self._round(m, hole, ce[c] + (ce[c + 1] - ce[c]) * da,
                           re[r] + (re[r + 1] - re[r]) * db, p, 1.0)
        return self.point(m, a, b, p)

    @staticmethod
    def ring_angle(m: MathBase, t: Value) -> Value:
        """The angle about a hole's centre matching ``t`` on its ring, in
        (a, b): the first corner at -135°, a quarter turn a side."""
        return 0.5 * m.pi * t - 0.75 * m.pi

    def hole_center(self, m: MathBase, hole: tuple[int, int], p: dict) -> Point:
        c, r = hole
        ce, re = self.column_edges(m, p), self.row_edges(m, p)
        return self.point(m, 0.5 * (ce[c] + ce[c + 1]), 0.5 * (re[r] + re[r + 1]), p)

    def tube_counts(self, rings: str) -> Callable[[dict], tuple[Value, Value]]:
        """(around, along) of a tube on a hole ring, ``rings`` a parameter."""
        return lambda p: (4 * p[self.count], p[rings])

    def rim(self) -> tuple[Side, ...]:
        """The outer border loop of a sheet that does not wrap, as patch
        sides: along the bottom row, up the right ends, back along the top
        row, down the left ends. Needs hole-free first and last rows."""
        runs = self.runs()
        first = [runs.index(next(x for x in runs if x[0] == r and x[1] == 0))
                 for r in range(self.rows)]
        last = [runs.index(next(x for x in runs if x[0] == r and x[1] + x[2] == self.columns))
                for r in range(self.rows)]
        assert first[0] == last[0] and first[-1] == last[-1], "holes in the first or last row"
        return ((Side(first[0], "v0"),) + tuple(Side(k, "u1") for k in last)
                + (Side(last[-1], "v1", True),)
                + tuple(Side(k, "u0", True) for k in reversed(first)))

    def rim_point(self, m: MathBase, t: Value, p: dict) -> Point:
        """The point at ``t`` (0 .. 2 (columns + rows), one unit a block)
        along ``rim()`` from its start, with the very formulas of the sheet's
        patches, so a tube of ``2 (columns + rows) k`` quads around whose first
        row this is welds to the rim vertex for vertex."""
        c, r = self.columns, self.rows
        along = m.clamp(t, 0.0, c) - m.clamp(t - (c + r), 0.0, c)
        up = m.clamp(t - c, 0.0, r) - m.clamp(t - (2 * c + r), 0.0, r)
        a = self._across(m, self.column_edges(m, p), 0, c, along)
        b = self._across(m, self.row_edges(m, p), 0, r, up)
        return self.point(m, a, b, p)

    def end_rows(self) -> tuple[tuple[Side], tuple[Side]]:
        """The bottom and the top border loops of a periodic sheet."""
        runs = self.runs()
        assert runs[0][2] == runs[-1][2] == self.columns, "holes in the first or last row"
        return (Side(0, "v0"),), (Side(len(runs) - 1, "v1"),)


def _within(m, x, lo, hi):
    """1 where lo <= x <= hi (give or take ON_RING), else 0."""
    return m.less(lo - ON_RING, x) * m.less(x, hi + ON_RING)
