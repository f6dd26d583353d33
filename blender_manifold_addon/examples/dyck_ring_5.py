"""Five Dyck disks in a circuit, each one's up stub joined to the next one's down stub: single-sided.

Section 8, Fig. 18c: a Dyck disk is a disk with two tubular stubs on
opposite sides. Five large disks stand upright on a circle, facing along it;
a tube curves out of each disk's up stub into the next disk's down stub
(``dyck_ring_parts.tube``: a Hermite curve along both stub axes). Every tube
leaves one side of a disk and enters the other side of the next, so it turns
the surface over once; with an odd number of disks the surface comes back to
itself flipped: single-sided.

Topology: each disk is a planar domain with χ = -1 and three borders (its
rim and two stub ends); each tube is an annulus (χ = 0) glued along two
circles, which closes two stub ends. n disks: χ = -n, b = n (the rims), and
genus (2 - χ - b)/s = 2 with s = 1 — for any odd n. The paper states only
that an odd ring is single-sided, which it is.
"""

from .dyck_ring_parts import RING_VIEW, odd_ring_topology, ring

TITLE = "Ring of five Dyck disks"
SECTION = 8
FIGURE = "18c"
SYMMETRY = "C5"
DISKS = 5
EXPECT = odd_ring_topology(DISKS)
#: "any such loop formed by an odd number of disks will result in a single-sided
#: 2-manifold"
PAPER = {"sides": 1}
LEVELS = 3
VIEW = RING_VIEW


def build():
    return ring("Dyck Ring 5", DISKS, 2.35, mm_per_unit=16.0, levels=LEVELS)
