"""One Dyck disk whose up stub is joined to its down stub by a loop round its rim: single-sided.

Section 8, Fig. 18b: "if these two stubs are joined together with a
toroidal loop, one obtains a single-sided 2-manifold".

Construction: a ``dyck_disk`` standing upright and one loop below it
(``dyck_loop_parts.rim_loop``): a tube arches out of the up stub into a
short upright tunnel beyond the rim, and another out of the down stub, on
the disk's other side, into the tunnel's other end. The half-turn about z, which
lies in the disk, swaps the stubs and maps the loop onto itself: C2.

Topology: the disk is χ = -1 with three borders (its rim and two stub
ends); the loop is an annulus (χ = 0) glued along the stub ends (χ = 0), so
χ = -1 and b = 1, the rim. The loop leaves the disk's upper side and enters
it from the lower side: an orientation carried round it comes back
reversed, s = 1, and genus (2 + 1 - 1)/1 = 2.
"""

from .dyck_loop_parts import looped_disk

TITLE = "A Dyck disk with a loop round its rim"
SECTION = 8
FIGURE = "18b"
SYMMETRY = "C2"
EXPECT = {"borders": 1, "sides": 1, "euler": -1, "genus": 2}
#: "one obtains a single-sided 2-manifold"
PAPER = {"sides": 1}
LEVELS = 3
VIEW = {"elevation": 20.0, "azimuth": 30.0}


def build():
    return looped_disk("Dyck Disk Loop", "dyck_disk", [("stub_1_up", "stub_2_down", -1)],
                       levels=LEVELS)
