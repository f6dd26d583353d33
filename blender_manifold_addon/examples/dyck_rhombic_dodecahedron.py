"""Twenty-four 4-stub Dyck disks on the edges of a rhombic dodecahedron, joined by tube rings round its corners: single-sided.

Section 9, Fig. 22b. The rhombic dodecahedron has 24 edges, each from one of
its 8 three-valent corners (a cube's) to one of its 6 four-valent corners
(an octahedron's). Each disk stands on its edge, in the plane of the edge
and the centre; round each corner the disks' stubs that point towards it
are joined pairwise into a ring of three or four tubes (see
``dyck_platonic_parts``). The paper places the disks "perpendicularly to
the edges"; read as a disk facing along its edge, one side to each end,
every tube would join two sides facing the same corner, which keeps the
orientation (Fig. 20a), and on this bipartite edge graph the surface would
be two-sided, not single-sided as the paper says. So here, as in the other
clusters, a disk stands across the polyhedron's surface instead.

Topology: N = 24 disks, 48 tubes: χ = -72, b = 24. The three-valent corners
are odd, so the orientation cannot close round them: s = 1, and formula (1)
gives genus (2 + 72 - 24) / 1 = 50. The paper's "single-sided surface of
genus 25 with 24 punctures" counts handles, (2 - χ - b) / 2 = 25; its
punctures are the disks' rims.
"""

import itertools

from . import dyck_platonic_parts as parts

TITLE = "Rhombic dodecahedral Dyck cluster"
SECTION = 9
FIGURE = "22b"
SYMMETRY = "O"
DISKS = 24
EXPECT = parts.expect(DISKS, sides=1)
#: the paper's genus counts handles, (2 - χ - b) / 2 = 25: half of EXPECT's
PAPER = parts.paper(DISKS, sides=1)
#: the gallery builds it like the others, at 3 (about 1.5 GB, 20 s); tests at 1
LEVELS = 3
TEST_LEVELS = 1
SIZE = 2.6
CORNERS = ([tuple(SIZE * c for c in p) for p in itertools.product((1.0, -1.0), repeat=3)]
           + [tuple(2 * SIZE * sign * (axis == k) for k in range(3))
              for axis in range(3) for sign in (1.0, -1.0)])


def build():
    return parts.cluster("Dyck Rhombic Dodecahedron", CORNERS, levels=LEVELS,
                         mm_per_unit=14.0, disk_radius=1.3, stub_radius=0.25, separation=1.05,
                         stub_length=0.6)
