"""One 4-stub Dyck disk, its two up stubs joined by an arch above it and its two down stubs by one below: two-sided.

Section 9, Fig. 20a: "a single Dyck disk with its stubs emerging from the
same side connected to one another yields a two-sided surface".

Construction: a ``dyck_disk4`` (its up stubs on one diagonal of the square
of holes, its down stubs on the other) and two tubes, each leaving one stub
along its way out and entering the other, so they arch over and under the
disk crosswise without meeting. The disk stands upright; the half-turn
about the vertical axis through its centre, which lies in the disk, maps
the disk onto itself and the arch on one side onto the other: C2. (The
stubs' places alone would allow D2d; the disk's grid and the tubes keep
only the half-turn.)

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
SYMMETRY = "C2"
EXPECT = {"borders": 1, "sides": 2, "euler": -3, "genus": 2}
LEVELS = 3
VIEW = {"elevation": 20.0, "azimuth": 30.0}


def build():
    s = Sculpt("Dyck Disk Same Side", levels=LEVELS, thickness_mm=1.6, mm_per_unit=20.0)
    # standing, so that the half-turn that swaps the arches is about z
    disk = s.feature("dyck_disk4", name="Disk", rotation=(90.0, 0.0, 0.0))
    s.tube(disk, "stub_1_up", disk, "stub_4_up", row_length=1.5)
    s.tube(disk, "stub_2_down", disk, "stub_3_down", row_length=1.5)
    return s.collection
