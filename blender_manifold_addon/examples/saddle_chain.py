"""A chain of three saddle elements joined at their open ends by two tunnels; orientable, genus 1, one border.

Section 6, Fig. 15b: saddles whose two principal curvatures are set
independently (Fig. 15a), "the gluing operations can be done between the
four open ends of two adjacent saddles", which gives smooth transitions;
this is the chain of three elements that *Wholly* is built from.

Construction, up the z axis: three ``saddle`` features in the planes
z = -1, 0, 1, square, each bending the opposite way to its neighbour, their
sides along the diagonals of the xy plane. The lower tunnel is two arches of
quads between the lower and the middle saddle's sides facing (1, 1, 0) and
(-1, -1, 0), the upper one between the middle and the upper saddle's sides
facing (1, -1, 0) and (-1, 1, 0), as in ``wholly.tunnel``. The mirrors in
the two diagonal vertical planes map every saddle and arch onto itself or
its twin; the half-turns about x and y swap the lower and upper saddles and
the two tunnels (the upper saddle bends like the lower, and the middle one's
height field is odd under the quarter turn that the half-turn brings about):
D2d.

Topology: three saddles are disks, χ = 3; each of the four arches is a
disk glued along two arcs, 1 - 2 = -1: χ = -1. The free border runs along
the arches' open sides, one chain per corner of the saddles, linked at the
lower saddle across its two free sides and at the upper saddle across its
two; as for the tunnel chain with an even number of tunnels they close into
one loop: b = 1. Two-sided (each wall's two sides continue into different
tunnels), genus (2 + 1 - 1)/2 = 1.
"""

import numpy as np

from ..modeling import Sculpt
from .wholly import BEND, SEGMENTS, SPACING, tunnel

TITLE = "A chain of three saddle elements"
SECTION = 6
FIGURE = "15b"
SYMMETRY = "D2d"
EXPECT = {"borders": 1, "sides": 2, "euler": -1, "genus": 1}
LEVELS = 3
VIEW = {"elevation": 25.0, "azimuth": 20.0}
#: a saddle's side, in spacings
SIZE = 1.1
#: a saddle's sides face these ways: across and up in its plane
ACROSS = np.array([1.0, -1.0, 0.0]) / np.sqrt(2.0)
UP = np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)


def build():
    s = Sculpt("Saddle Chain", levels=LEVELS, thickness_mm=1.6, mm_per_unit=20.0)
    frame = np.column_stack([ACROSS, UP, [0.0, 0.0, 1.0]])
    saddles = []
    for k in range(3):
        bend = BEND if k % 2 else -BEND
        saddles.append(s.feature("saddle", name=f"Saddle {k + 1}", matrix=frame,
                                 location=(0.0, 0.0, (k - 1) * SPACING),
                                 size_x=SIZE * SPACING, size_y=SIZE * SPACING,
                                 curvature_1=bend, curvature_2=-bend,
                                 segments_x=SEGMENTS, segments_y=SEGMENTS))
    tunnel(s, saddles[0], UP, saddles[1], UP)
    tunnel(s, saddles[1], ACROSS, saddles[2], ACROSS)
    return s.collection
