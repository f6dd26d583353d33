"""Four 4-stub Dyck disks round a square, each one's up stubs joined to the next one's down stubs: two-sided.

Section 9, Fig. 20c: "four disks have been connected in a symmetrical
manner to form an orientable, two-sided surface".

Construction: four ``dyck_disk4`` stand upright on the sides of a square
round z, like the rings of section 8, each facing the next one round z with
its up side. Each disk's two up stubs, one low and out, one high and in,
are joined to the next disk's two down stubs facing back, one high and out,
one low and in: the outer pair by a tube that rises round the corner, the
inner pair by one that falls, so the two never meet. The quarter-turn about
z maps each disk and its tubes onto the next; the half-turns about the
horizontal lines through the disks' centres, and between them, swap each
disk's up and down stubs and map the tubes onto each other: D4. The tubes
are meshed from their up stubs, so a half-turn's image lies on the surface
but not on its vertices (within 3e-4 of the size at level 1).

Topology: each disk is χ = -3 with five borders (its rim and four stub
ends); the eight tubes are annuli (χ = 0) closing all sixteen stub ends: χ
= -12, b = 4 (the rims). As in the odd rings of section 8, a tube from one
disk's up side to the next one's down side turns the surface over; round
four disks it is turned over four times, an even number, and both tubes
between two disks agree: s = 2, genus (2 + 12 - 4)/2 = 5.
"""

import math

import numpy as np

from ..modeling import Sculpt

TITLE = "Four 4-stub Dyck disks, two-sided"
SECTION = 9
FIGURE = "20c"
SYMMETRY = "D4"
EXPECT = {"borders": 4, "sides": 2, "euler": -12, "genus": 5}
#: "an orientable, two-sided surface"
PAPER = {"sides": 2}
LEVELS = 3
VIEW = {"elevation": 35.0, "azimuth": 20.0}

DISKS = 4
#: the disks' centres' distance from z
SPREAD = 2.4
#: the tubes' rows are this many times as long as their loops' edges
ROW_LENGTH = 1.5


def disk_frame(angle):
    """A disk's 4×4 matrix: at ``angle`` round z, its local x pointing in
    to z, y up, its up side (local z) facing along the turn round z."""
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(4)
    m[:3, :3] = np.column_stack([(-c, -s, 0.0), (0.0, 0.0, 1.0), (-s, c, 0.0)])
    m[:3, 3] = SPREAD * c, SPREAD * s, 0.0
    return m


def build():
    s = Sculpt("Dyck Four Disks", levels=LEVELS, thickness_mm=1.6, mm_per_unit=16.0)
    disks = [s.feature("dyck_disk4", name=f"Disk {k + 1}",
                       matrix=disk_frame(2 * math.pi * k / DISKS)) for k in range(DISKS)]
    # stubs at local (x, y): 1 up (-, -), 2 down (+, -), 3 down (-, +), 4 up (+, +)
    for a, b in zip(disks, disks[1:] + disks[:1]):
        s.tube(a, "stub_1_up", b, "stub_3_down", row_length=ROW_LENGTH)
        s.tube(a, "stub_4_up", b, "stub_2_down", row_length=ROW_LENGTH)
    return s.collection
