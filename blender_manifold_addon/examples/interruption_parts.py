"""Shared construction of the *Interruption* family (section 4 and 7): a
foot funnel, a vessel wall rising from it to a rim, and tunnels through the
wall, all joined by one connecting patch.

The wall is a grid of rings (rows) from the funnel's top loop to the rim's
lower edge. Rows are closed loops of free vertices, spaced evenly by arc
length, so the grid's quads are about equally long all round. Where a tunnel
ends on the wall a square block of cells is left out, and the block's border
(4k vertices) is joined to the tunnel's end loop (4k vertices) by one row of
quads: Séquin's "first quad faces" (Fig. 8c) around each passage.

A Möbius rim is hung on as ``assembly.moebius_hang`` says: the wall rises
to half of the ribbon's one edge loop, and the ribbon bridges a notch.
"""

import numpy as np

from ..assembly.moebius_hang import hang, matching_slots
from ..modeling import Sculpt


def superellipse(half_x, half_y, power, count, z):
    """``count`` points spaced evenly along |x/a|^p + |y/b|^p = 1 at height
    ``z``, the first on +x, going counter-clockwise (as feature ports do)."""
    t = np.linspace(0.0, 2.0 * np.pi, 721)
    c, s = np.cos(t), np.sin(t)
    dense = np.stack([half_x * np.sign(c) * np.abs(c) ** (2.0 / power),
                      half_y * np.sign(s) * np.abs(s) ** (2.0 / power)], axis=1)
    length = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))]
    at = np.linspace(0.0, length[-1], count, endpoint=False)
    x, y = np.interp(at, length, dense[:, 0]), np.interp(at, length, dense[:, 1])
    return np.stack([x, y, np.full(count, float(z))], axis=1)


class Sheet:
    """One connecting patch being assembled: points (free positions or port
    vertices) and faces over their indices."""

    def __init__(self, sculpt):
        self.sculpt = sculpt
        self.points = []
        self.faces = []

    def free(self, positions):
        first = len(self.points)
        self.points += [tuple(map(float, p)) for p in positions]
        return np.arange(first, len(self.points))

    def port(self, obj, port, slots=None):
        """Indices of a feature port's vertices (all of them, or ``slots``)."""
        if slots is None:
            slots = range(self.sculpt.port_length(obj, port))
        first = len(self.points)
        self.points += [Sculpt.on_port(obj, port, int(k)) for k in slots]
        return np.arange(first, len(self.points))

    def quads(self, lower, upper, skip=()):
        """Quads between two rings of equal length, column by column."""
        n = len(lower)
        for j in range(n):
            if j not in skip:
                self.faces.append([lower[j], lower[(j + 1) % n], upper[(j + 1) % n], upper[j]])

    def widen(self, lower, upper):
        """A ring of pentagons from ``lower`` to a ring twice as long: each
        lower edge meets two upper edges."""
        n = len(lower)
        for j in range(n):
            self.faces.append([lower[j], lower[(j + 1) % n], upper[(2 * j + 2) % (2 * n)],
                               upper[2 * j + 1], upper[2 * j]])

    def build(self):
        """The patch, without the points of the cells skipped for holes (no face
        uses them, and a connector vertex without a face is only warned about)."""
        used = sorted({v for face in self.faces for v in face})
        index = {v: i for i, v in enumerate(used)}
        self.sculpt.patch([self.points[v] for v in used],
                          [[index[v] for v in face] for face in self.faces])


def block_border(col, row, size, n):
    """(ring, column) of the border vertices of the ``size``² block of cells
    whose lower left corner is (``col``, ``row``) on rings of ``n``, in
    cyclic order."""
    ring = [(row, col + k) for k in range(size)]
    ring += [(row + k, col + size) for k in range(size)]
    ring += [(row + size, col + size - k) for k in range(size)]
    ring += [(row + size - k, col) for k in range(size)]
    return [(r, c % n) for r, c in ring]


def block_cells(col, row, size, n):
    """(ring, column) of every cell of a block, columns wrapped."""
    return {(row + i, (col + j) % n) for i in range(size) for j in range(size)}


def round_border(rings, border):
    """Move a hole's border (in ``rings``, in place) from its square onto a
    circle about its centre (of the vertices' mean distance from it), in its
    best-fitting plane, so that the hole opens round."""
    points = np.array([rings[r][c] for r, c in border])
    centre = points.mean(axis=0)
    offset = points - centre
    normal = np.linalg.svd(offset)[2][2]
    along = offset @ normal
    flat = offset - np.outer(along, normal)
    length = np.linalg.norm(flat, axis=1)
    scale = length.mean() / length
    for (r, c), a, f in zip(border, along, flat * scale[:, None]):
        rings[r][c] = centre + f + a * normal
    return centre


def join_tunnel_end(sheet, border, tunnel, port):
    """One row of quads from a hole's border to a tunnel's end loop."""
    positions = np.array([sheet.points[i] for i in border])
    slots = matching_slots(positions, sheet.sculpt.port_points(tunnel, port))
    sheet.quads(border, sheet.port(tunnel, port, slots))


def hang_from_moebius_rim(sheet, lower, rim, bridge, rows, notch_depth):
    """Rows of free vertices from the ring ``lower`` (sheet indices of a
    wall ring heading upwards) up to a Möbius rim, and their faces
    (``moebius_hang.hang``)."""
    below = np.array([sheet.points[i] for i in lower])
    hung = hang(below, sheet.sculpt.port_points(rim, "edge"), bridge, rows, notch_depth)
    index = np.r_[lower, *[sheet.free(r) for r in hung.rings], sheet.port(rim, "edge", hung.slots)]
    sheet.faces += [[index[v] for v in face] for face in hung.faces]


#: the vessel of *Interruption*: quads around its wall (the neck has half)
COLUMNS = 40
STEP = 0.24           # the wall's row spacing, about its column width
HOLE = 4              # cells across a tunnel's hole; its tunnel has 4·HOLE quads around
#: holes on the front face (+y): (first column, first row of the straight
#: part); the back face's are their mirror images (column c ↔ COLUMNS − c)
HOLES = ((4, 0), (12, 0), (8, 5))
STRAIGHT_FROM = 1.95  # height of the wall's first straight ring
STRAIGHT_ROWS = 10


def vessel_rings():
    """The wall's rings from above the neck up to its last straight one (a
    flattened vessel, bulging a little at mid-height), and the index of the
    first straight one; the first two have the neck's count."""
    bottom = [(1.15, 0.8, 0.75, 2.0), (1.35, 1.05, 0.8, 2.2)]
    widening = [(1.6, 1.45, 0.82, 2.5), (STRAIGHT_FROM - STEP, 1.65, 0.78, 2.8)]
    straight = [(STRAIGHT_FROM + STEP * k, 1.7 + 0.1 * np.sin(np.pi * k / (STRAIGHT_ROWS - 1)),
                 0.75, 3.0) for k in range(STRAIGHT_ROWS)]
    rings = [superellipse(a, b, p, COLUMNS // 2, z) for z, a, b, p in bottom]
    rings += [superellipse(a, b, p, COLUMNS, z) for z, a, b, p in widening + straight]
    return rings, len(bottom) + len(widening)


def tunnelled_vessel(sculpt):
    """*Interruption*'s foot funnel and flattened vessel with three tunnels
    joining its front and back faces (two low, one high between them), as
    the start of a connecting sheet. Returns the sheet and the sheet indices
    of the vessel's last ring, for a rim to be joined on."""
    funnel = sculpt.feature("funnel", name="Foot", bottom_radius=1.4, top_radius=0.6,
                            height=1.0, flare=0.5, segments=COLUMNS // 2, rings=4)
    rings, first_straight = vessel_rings()
    holes, skip = [], set()
    for number, (col, row) in enumerate(HOLES, 1):
        ends = []
        for c in (col, COLUMNS - col - HOLE):
            border = block_border(c, first_straight + row, HOLE, COLUMNS)
            ends.append((border, round_border(rings, border)))
            skip |= block_cells(c, first_straight + row, HOLE, COLUMNS)
        (front, centre), (back, _) = ends
        tunnel = sculpt.feature("tunnel", name=f"Tunnel {number}",
                                location=(centre[0], 0.0, centre[2]), rotation=(-90.0, 0.0, 0.0),
                                waist_radius=0.33, end_radius_a=0.43, end_radius_b=0.43,
                                length=2 * (centre[1] - 0.15), segments=4 * HOLE, rings=6)
        holes += [(front, tunnel, "end_b"), (back, tunnel, "end_a")]
    sheet = Sheet(sculpt)
    neck = matching_slots(rings[0], sculpt.port_points(funnel, "top"))
    rows = [sheet.port(funnel, "top", neck)] + [sheet.free(r) for r in rings]
    sheet.quads(rows[0], rows[1])
    sheet.quads(rows[1], rows[2])
    sheet.widen(rows[2], rows[3])
    for r in range(3, len(rows) - 1):
        # cells are numbered by the ring below them, rings from 0 above the neck
        sheet.quads(rows[r], rows[r + 1], skip={c for k, c in skip if k == r - 1})
    for border, tunnel, port in holes:
        join_tunnel_end(sheet, [rows[r + 1][c] for r, c in border], tunnel, port)
    return sheet, rows[-1]
