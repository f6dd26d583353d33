"""Six 4-stub Dyck disks at the edge midpoints of a tetrahedron, joined by three-tube rings round its corners: single-sided.

Section 9, Fig. 21a. Each disk stands in the plane of its edge and the
centre; round each of the four corners the three disks' stubs that point
towards the corner are joined pairwise into a ring of three tubes, "a
truncated corner" (see ``dyck_platonic_parts``).

Topology: N = 6 disks, 12 tubes: χ = -18, b = 6. Every corner has valence
3, odd, so the orientation cannot close round it: s = 1, and formula (1)
gives genus (2 + 18 - 6) / 1 = 14. The paper says the genus is one higher
than the number of disks, 7: it counts handles, (2 - χ - b) / 2.
"""

from . import dyck_platonic_parts as parts

TITLE = "Tetrahedral Dyck cluster"
SECTION = 9
FIGURE = "21a"
SYMMETRY = "T"
DISKS = 6
EXPECT = parts.expect(DISKS, sides=1)
#: the paper's genus counts handles, (2 - χ - b) / 2 = 7: half of EXPECT's,
#: as the surface is single-sided; it does not say the sidedness
PAPER = parts.paper(DISKS)
LEVELS = 3
CORNERS = [(2.0, 2.0, 2.0), (2.0, -2.0, -2.0), (-2.0, 2.0, -2.0), (-2.0, -2.0, 2.0)]


def build():
    return parts.cluster("Dyck Tetrahedral", CORNERS, levels=LEVELS, mm_per_unit=14.0,
                         disk_radius=1.35, stub_radius=0.25, separation=1.1, stub_length=0.6)
