"""Seven Dyck disks in a circuit, each one's up stub joined to the next one's down stub: single-sided.

Section 8, Fig. 18d: the ring of ``dyck_ring_5`` with seven disks on a
wider circle, built the same way. Any
odd number of disks closes the loop flipped: single-sided.

Topology: seven disks (χ = -1, three borders each) and seven tubes
(annuli, χ = 0) glued along circles: χ = -7, b = 7 (the rims), s = 1, and
genus (2 - χ - b)/s = (2 + 7 - 7)/1 = 2, as for every odd ring.

Symmetry: D7, as ``dyck_ring_5`` has D5.
"""

from .dyck_ring_parts import RING_VIEW, odd_ring_topology, ring

TITLE = "Ring of seven Dyck disks"
SECTION = 8
FIGURE = "18d"
SYMMETRY = "D7"
DISKS = 7
EXPECT = odd_ring_topology(DISKS)
#: an odd loop of disks is single-sided (section 8)
PAPER = {"sides": 1}
LEVELS = 3
VIEW = RING_VIEW


def build():
    return ring("Dyck Ring 7", DISKS, 3.15, mm_per_unit=15.0, levels=LEVELS)
