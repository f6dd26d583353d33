"""A Möbius rim on a vessel with a foot funnel: one single-sided surface with two borders.

Section 7, Fig. 16c-d: Séquin relaxes the round rim of a Sudanese Möbius
band into a loopy 3D figure-8 (the ``moebius_rim`` kind, a ribbon with one
half-twist) and stands it on a bottom funnel. Here the rim is turned 90°
about x, so seen from above its figure-8 opens into an oval with a saddle
(it is a figure-8 seen from the front), and a vessel wall rises from the
funnel's top loop to it. The wall hangs from half of the ribbon's one edge
loop (``moebius_hang.attached_half``): the ribbon stands up from the
wall at the oval's ends, curls inwards on one side and flares outwards on the
other, and where it has turned by half a turn it crosses over a notch in the
wall as a free bridge.

Topology: the ribbon is a Möbius band (χ = 0, one border loop), the funnel
an annulus (χ = 0). The wall is an annulus (χ = 0) glued to the funnel
along a circle (adds nothing) and to the ribbon along an arc, half of its
edge (subtracts χ(arc) = 1): χ = −1. Borders: the funnel's foot, and one
loop made of the ribbon's free half-edge and the notch: b = 2. The Möbius
band makes it single-sided: s = 1. Genus (2 − χ − b)/s = (2 + 1 − 2)/1 = 1:
the Sudanese band's one cross-cap (a Möbius band is a projective plane with
a hole), with a second hole for the foot.
"""

import numpy as np

from ..assembly.moebius_hang import attached_half, matching_slots
from ..modeling import Sculpt
from .interruption_parts import Sheet, hang_from_moebius_rim

TITLE = "Möbius rim sculpture"
SECTION = 7
FIGURE = "16c"
SYMMETRY = "C1"
EXPECT = {"borders": 2, "sides": 1, "euler": -1, "genus": 1}
#: "the resulting smooth, single-sided surface" (Fig. 16d)
PAPER = {"sides": 1}
LEVELS = 3
VIEW = {"elevation": 25.0, "azimuth": 150.0}

SEGMENTS = 32    # quads along the rim
BRIDGE = 1       # rim segments on each side of u = 1/2 left free over the notch
COLUMNS = 34     # quads around the wall: the rim's attached half, and 3 under the bridge
RIM_HEIGHT = 2.5


def build():
    s = Sculpt("Möbius Rim Sculpture", levels=LEVELS, thickness_mm=2.0, mm_per_unit=30.0)
    funnel = s.feature("funnel", name="Foot", bottom_radius=1.3, top_radius=0.6, height=0.9,
                       flare=0.5, segments=COLUMNS // 2, rings=3)
    rim = s.feature("moebius_rim", name="Möbius Rim", location=(0.0, 0.0, RIM_HEIGHT),
                    rotation=(90.0, 0.0, 0.0), size=1.5, stretch=3.0, undulation=0.6,
                    width=0.5, segments=SEGMENTS)
    # the wall's first ring, just above the funnel, at the angles of the rim
    # half it rises to (spread by length along it, so the columns lean little)
    _, arc, _ = attached_half(s.port_points(rim, "edge"), BRIDGE)
    gap = np.linalg.norm(np.diff(arc, axis=0), axis=1)
    along = np.r_[0.0, np.cumsum(gap)]
    closing = np.linalg.norm(arc[-1] - arc[0])
    notch = along[-1] + closing * np.arange(1, COLUMNS - len(arc) + 1) / (COLUMNS - len(arc) + 1)
    around = np.unwrap(np.arctan2(arc[:, 1], arc[:, 0]))
    angle = around[0] + np.sign(around[-1] - around[0]) * 2 * np.pi * np.r_[along, notch] / (
        along[-1] + closing)
    ring = np.stack([0.72 * np.cos(angle), 0.72 * np.sin(angle), np.full(COLUMNS, 1.02)], axis=1)

    sheet = Sheet(s)
    lower = sheet.free(ring)
    neck = matching_slots(ring[::2], s.port_points(funnel, "top"))
    sheet.widen(sheet.port(funnel, "top", neck), lower)
    hang_from_moebius_rim(sheet, lower, rim, BRIDGE, rows=5, notch_depth=0.1)
    sheet.build()
    return s.collection
