"""One 4-stub Dyck disk, its two up stubs joined by an arch above it and its two down stubs by one below: two-sided.

Section 9, Fig. 20a: "a single Dyck disk with its stubs emerging from the
same side connected to one another yields a two-sided surface".

Construction: a ``dyck_disk4`` (its up stubs on one diagonal of the square
of holes, its down stubs on the other) and two tubes, each leaving one stub
along its way out and entering the other, so they arch over and under the
disk crosswise without meeting. The disk lies in the xy plane: the
half-turns about x and y map it onto itself and the arch above onto the
one below; the half-turn about z maps each arch onto itself, and so do the
mirrors through z and a diagonal of the holes; their products, the
quarter-turns about z with the mirror in the disk, swap the arches: D2d.
The tubes are meshed from one of their stubs, so an element's image lies
on the surface but not always on its vertices (within 1.3e-3 of the size
at level 1).

Topology: the disk is χ = -3 with five borders (its rim and four stub
ends); the tubes are annuli (χ = 0) glued along the stub ends (χ = 0), so
χ = -3 and b = 1, the rim. Each tube leaves the disk's upper side and comes
back to it (or the lower side to the lower), so the two sides stay apart:
s = 2, genus (2 + 3 - 1)/2 = 2, a handle per tube.
"""

from ..modeling import Sculpt

TITLE = "A 4-stub Dyck disk, same-side stubs joined"
SECTION = 9
FIGURE = "20a"
SYMMETRY = "D2d"
EXPECT = {"borders": 1, "sides": 2, "euler": -3, "genus": 2}
LEVELS = 3
VIEW = {"elevation": 20.0, "azimuth": 30.0}


def build():
    s = Sculpt("Dyck Disk Same Side", levels=LEVELS, thickness_mm=1.6, mm_per_unit=20.0)
    # lying in the xy plane, so that its S4 axis is z (``SYMMETRY``)
    disk = s.feature("dyck_disk4", name="Disk")
    s.tube(disk, "stub_1_up", disk, "stub_4_up", row_length=1.5)
    s.tube(disk, "stub_2_down", disk, "stub_3_down", row_length=1.5)
    return s.collection
