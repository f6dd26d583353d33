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

Symmetry: D5. The turns by 72° about z map each disk onto the next; the
half-turn about the radial line through a disk's centre maps that disk
onto itself, its up stub onto its down stub, and each tube onto the one
on the disk's other side (a tube runs from an up stub round to a down stub
alike at both ends). The tubes are meshed from their up stubs, so a
half-turn's image lies on the surface but not on its vertices (within
3e-4 of the size at level 1).
"""

from .dyck_ring_parts import RING_VIEW, odd_ring_topology, ring

TITLE = "Ring of five Dyck disks"
SECTION = 8
FIGURE = "18c"
SYMMETRY = "D5"
DISKS = 5
EXPECT = odd_ring_topology(DISKS)
#: "any such loop formed by an odd number of disks will result in a single-sided
#: 2-manifold"
PAPER = {"sides": 1}
LEVELS = 3
VIEW = RING_VIEW


def build():
    return ring("Dyck Ring 5", DISKS, 2.35, mm_per_unit=16.0, levels=LEVELS)
