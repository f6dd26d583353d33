"""Hild's Interruption: a foot funnel, a vessel wall with three tunnels through it, and a bent oval rim.

Section 4, Figs. 7-8: Séquin places a funnel at the bottom, fits a bent oval
B-spline rim along the top and inserts three tunnels for the internal
passages, then fills the connecting mesh in between. Here the rim is the
``rim`` kind (an oval high at its long ends, low at its short ones), the
funnel stands on the table with its wide loop, and the wall between the
funnel's top loop and the rim's lower edge is a flattened vessel; three
tunnels join its front and back faces (two low, one high between them).

Topology: the features are annuli (χ = 0): funnel, rim and three tunnels.
The wall is a sphere with 2 + 2·3 = 8 holes (funnel top, rim edge, six
tunnel ends), χ = 2 − 8 = −6; gluing along circles adds nothing, so
χ = −6. The free borders are the funnel's foot and the rim's outer edge:
b = 2. All of it is consistently oriented: s = 2. Genus (2 − χ − b)/s =
(2 + 6 − 2)/2 = 3, one handle per tunnel.
"""

import numpy as np

from ..modeling import Sculpt
from .interruption_parts import (Sheet, block_border, block_cells, join_tunnel_end,
                                 matching_slots, round_border, superellipse)

TITLE = "Interruption"
SECTION = 4
EXPECT = {"borders": 2, "sides": 2, "euler": -6, "genus": 3}
LEVELS = 3
VIEW = {"elevation": 12.0, "azimuth": -20.0}

COLUMNS = 40          # quads around the wall (the rim's too); the neck has half
STEP = 0.24           # the wall's row spacing, about its column width
HOLE = 4              # cells across a tunnel's hole; its tunnel has 4·HOLE quads around
#: holes on the front face (+y): (first column, first row of the straight
#: part); the back face's are their mirror images (column c ↔ COLUMNS − c)
HOLES = ((4, 0), (12, 0), (8, 5))
STRAIGHT_FROM = 1.95  # height of the wall's first straight ring
STRAIGHT_ROWS = 10


def wall_rings():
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


def build():
    s = Sculpt("Interruption", levels=LEVELS, thickness_mm=2.0, mm_per_unit=22.0)
    funnel = s.feature("funnel", name="Foot", bottom_radius=1.4, top_radius=0.6, height=1.0,
                       flare=0.5, segments=COLUMNS // 2, rings=4)
    rim = s.feature("rim", name="Rim", location=(0.0, 0.0, 4.85), radius=1.65, width=0.5,
                    tilt=0.6, segments=COLUMNS)
    rings, first_straight = wall_rings()
    # a tunnel between each front hole and its mirror image on the back
    holes, skip = [], set()
    for number, (col, row) in enumerate(HOLES, 1):
        ends = []
        for c in (col, COLUMNS - col - HOLE):
            border = block_border(c, first_straight + row, HOLE, COLUMNS)
            ends.append((border, round_border(rings, border, pull=0.7)))
            skip |= block_cells(c, first_straight + row, HOLE, COLUMNS)
        (front, centre), (back, _) = ends
        tunnel = s.feature("tunnel", name=f"Tunnel {number}",
                           location=(centre[0], 0.0, centre[2]), rotation=(-90.0, 0.0, 0.0),
                           waist_radius=0.33, end_radius_a=0.43, end_radius_b=0.43,
                           length=2 * (centre[1] - 0.15), segments=4 * HOLE, rings=6)
        holes += [(front, tunnel, "end_b"), (back, tunnel, "end_a")]
    # the rim's lower edge is the top ring, with two rings blending into it
    edge = s.port_points(rim, "edge_a")
    rim_slots = matching_slots(rings[-1], edge)
    rings += [(1 - t) * rings[-1] + t * edge[rim_slots] for t in (1 / 3, 2 / 3)]

    sheet = Sheet(s)
    rows = ([sheet.port(funnel, "top", matching_slots(rings[0], s.port_points(funnel, "top")))]
            + [sheet.free(r) for r in rings] + [sheet.port(rim, "edge_a", rim_slots)])
    sheet.quads(rows[0], rows[1])
    sheet.quads(rows[1], rows[2])
    sheet.widen(rows[2], rows[3])
    for r in range(3, len(rows) - 1):
        # cells are numbered by the ring below them, rings from 0 above the neck
        sheet.quads(rows[r], rows[r + 1], skip={c for k, c in skip if k == r - 1})
    for border, tunnel, port in holes:
        join_tunnel_end(sheet, [rows[r + 1][c] for r, c in border], tunnel, port)
    sheet.build()
    return s.collection
