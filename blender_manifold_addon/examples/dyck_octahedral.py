"""Twelve 4-stub Dyck disks at the edge midpoints of an octahedron, joined by four-tube rings round its corners: two-sided.

Section 9, Figs. 21b, c. Each disk stands in the plane of its edge and the
centre; round each of the six corners the four disks' stubs that point
towards the corner are joined pairwise into a ring of four tubes, "a
truncated valence-4 corner" (see ``dyck_platonic_parts``).

Topology: N = 12 disks, 24 tubes: χ = -36, b = 12. Every corner has
valence 4, so the orientation can alternate round each ring, and it does
round all of them at once: orient the disk on the edge from a corner on
axis i to one on axis i + 1 (mod 3, axes x, y, z) so that its normal turns
anticlockwise round the first corner, and so clockwise round the second.
Round a corner on axis i the four edges go to axes i + 1 and i - 1 in turn,
so the normals alternate as every tube needs: s = 2 (the core's classifier
agrees), and formula (1) gives genus (2 + 36 - 12) / 2 = 13, the paper's
"one higher than the number of disks".
"""

from . import dyck_platonic_parts as parts

TITLE = "Octahedral Dyck cluster"
SECTION = 9
FIGURE = "21b"
SYMMETRY = "O"
DISKS = 12
EXPECT = parts.expect(DISKS, sides=2)
#: two-sided, so the paper's count of handles is formula (1)'s genus
PAPER = parts.paper(DISKS)
LEVELS = 3
#: looking down onto a truncated valence-4 corner, as in Figs. 21b, c
VIEW = {"elevation": 75.0, "azimuth": 20.0}
CORNERS = [(4.0, 0.0, 0.0), (-4.0, 0.0, 0.0), (0.0, 4.0, 0.0), (0.0, -4.0, 0.0),
           (0.0, 0.0, 4.0), (0.0, 0.0, -4.0)]


def build():
    return parts.cluster("Dyck Octahedral", CORNERS, levels=LEVELS, mm_per_unit=15.0,
                         disk_radius=1.25, stub_radius=0.25, separation=1.0, stub_length=0.6)
