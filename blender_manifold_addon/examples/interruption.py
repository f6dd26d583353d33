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
from .interruption_parts import COLUMNS, matching_slots, tunnelled_vessel

TITLE = "Interruption"
SECTION = 4
FIGURE = "8"
SYMMETRY = "C2v"
EXPECT = {"borders": 2, "sides": 2, "euler": -6, "genus": 3}
#: Hild's sculptures "are all double-sided" (section 3)
PAPER = {"sides": 2}
LEVELS = 3
VIEW = {"elevation": 12.0, "azimuth": -20.0}
#: the stages of the modelling its figures show (Figs. 8b, 8c; ``--stage``)
STAGES = ("features", "quads")


def build():
    s = Sculpt("Interruption", levels=LEVELS, thickness_mm=2.0, mm_per_unit=22.0)
    sheet, last = tunnelled_vessel(s)
    rim = s.feature("rim", name="Rim", location=(0.0, 0.0, 4.85), radius=1.65, width=0.5,
                    tilt=0.6, segments=COLUMNS)
    # the rim's lower edge is the top ring, with two rings blending into it
    below = np.array([sheet.points[i] for i in last])
    edge = s.port_points(rim, "edge_a")
    slots = matching_slots(below, edge)
    rows = [last] + [sheet.free((1 - t) * below + t * edge[slots]) for t in (1 / 3, 2 / 3)]
    rows.append(sheet.port(rim, "edge_a", slots))
    for a, b in zip(rows, rows[1:]):
        sheet.quads(a, b)
    sheet.build()
    return s.collection
