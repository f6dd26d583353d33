"""One 4-stub Dyck disk, each up stub joined to the neighbouring down stub by a loop round its rim: single-sided.

Section 9, Fig. 20b: "if, instead, loops are formed between stubs emerging
from opposite sides, a non-orientable surface results".

Construction: a ``dyck_disk4`` standing upright (its up stubs on one
diagonal of the square of holes, its down stubs on the other) and two loops
(``dyck_loop_parts.rim_loop``): the lower two stubs, one up and one down,
are joined round the rim below the disk, the upper two round the rim above
it. The half-turn about z, in the disk, swaps the stubs of each loop and
maps each loop onto itself; the half-turn about y, the disk's axis, swaps
the two loops; with their product, the half-turn about x: D2.

Topology: the disk is χ = -3 with five borders (its rim and four stub
ends); each loop is an annulus (χ = 0) glued along two stub ends (χ = 0),
so χ = -3 and b = 1, the rim. Each loop leaves the disk's upper side and
enters it from the lower side, so an orientation carried round it comes
back reversed: s = 1, and genus (2 + 3 - 1)/1 = 4.
"""

from .dyck_loop_parts import looped_disk

TITLE = "A 4-stub Dyck disk, opposite-side stubs joined"
SECTION = 9
FIGURE = "20b"
SYMMETRY = "D2"
EXPECT = {"borders": 1, "sides": 1, "euler": -3, "genus": 4}
#: "a non-orientable surface results"
PAPER = {"sides": 1}
LEVELS = 3
VIEW = {"elevation": 20.0, "azimuth": 30.0}


def build():
    # the disk's rows of holes become heights: stubs 1 and 2 low, 3 and 4 high
    return looped_disk("Dyck Disk Opposite Sides", "dyck_disk4",
                       [("stub_1_up", "stub_2_down", -1), ("stub_4_up", "stub_3_down", 1)],
                       levels=LEVELS)
