"""Twelve 4-stub Dyck disks at the edge midpoints of a cube, joined by three-tube rings round its corners: single-sided.

Section 9, Fig. 22a. Each disk stands in the plane of its edge and the
centre; round each of the eight corners the three disks' stubs that point
towards the corner are joined pairwise into a ring of three tubes (see
``dyck_platonic_parts``).

Topology: N = 12 disks, 24 tubes: χ = -36, b = 12. Every corner has
valence 3, odd, so the orientation cannot close round it: s = 1, and
formula (1) gives genus (2 + 36 - 12) / 1 = 26. The paper says the genus is
one higher than the number of disks, 13: it counts handles, (2 - χ - b) / 2.
"""

import itertools

from . import dyck_platonic_parts as parts

TITLE = "Cubic Dyck cluster"
SECTION = 9
FIGURE = "22a"
SYMMETRY = "O"
DISKS = 12
EXPECT = parts.expect(DISKS, sides=1)
#: the paper's genus counts handles, (2 - χ - b) / 2 = 13: half of EXPECT's,
#: as the surface is single-sided; it does not say the sidedness
PAPER = parts.paper(DISKS)
LEVELS = 3
#: looking at one of the cube's faces, as in Fig. 22a
VIEW = {"elevation": 10.0, "azimuth": 80.0}
CORNERS = list(itertools.product((2.0, -2.0), repeat=3))


def build():
    return parts.cluster("Dyck Cube", CORNERS, levels=LEVELS, mm_per_unit=15.0,
                         disk_radius=1.35, stub_radius=0.25, separation=1.1, stub_length=0.6)
