"""Five Dyck disks in a circuit, each one's up stub joined to the next one's down stub: single-sided.

Section 8: a Dyck disk is a disk with two tubular stubs on opposite sides.
Joining the stubs of a ring of disks, up to down all the way round, makes
every tube turn the surface over once; with an odd number of disks the
surface comes back to itself flipped: single-sided.

Topology: each disk is a planar domain with χ = -1 and three borders (its
rim and two stub ends); each tube is an annulus (χ = 0) glued along two
circles, which closes two stub ends. n disks: χ = -n, b = n (the rims), and
genus (2 - χ - b)/s = 2 with s = 1 — for any odd n.
"""

import math

from ..modeling import Sculpt

TITLE = "Ring of five Dyck disks"
SECTION = 8
DISKS = 5
EXPECT = {"borders": DISKS, "sides": 1, "euler": -DISKS, "genus": 2}
LEVELS = 3


def ring(name, count, radius):
    s = Sculpt(name, levels=LEVELS, thickness_mm=1.5, mm_per_unit=20.0)
    disks = []
    for k in range(count):
        angle = 360.0 * k / count
        t = math.radians(angle)
        # the disk stands upright, facing along the circle: its up stub
        # points to the next disk; its stub axis (local x) is vertical
        disks.append(s.feature("dyck_disk", name=f"Disk {k + 1}",
                               location=(radius * math.cos(t), radius * math.sin(t), 0.0),
                               rotation=(0.0, 90.0, 90.0 + angle), stub_length=0.5))
    for k in range(count):
        s.band(disks[k], "stub_1_up", disks[(k + 1) % count], "stub_2_down", rows=4)
    return s.collection


def build():
    return ring("Dyck Ring 5", DISKS, 3.2)
