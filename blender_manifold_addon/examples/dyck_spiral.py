"""Five Dyck disks, each 10% smaller than the last, on a logarithmic spiral through 300°, closed by a bulb: single-sided.

Section 8, Fig. 19: Hild avoids rigid symmetry, so the disks of
``dyck_ring_5`` shrink by 10% from one to the next and stand on a
logarithmic spiral (the whole chain is self-similar: each disk is the last
one scaled by 0.9 and turned 75° about the axis) that sweeps through 300°.
The remaining 60° hold a ``bulb``: the convenient way to join the last,
smallest disk's up stub to the first, largest disk's down stub, which have
rather different diameters. As the spiral shrinks, the last disk's up stub
points at the side of the first disk's down stub rather than at its end,
so the link between them is S-shaped: the bulb lies straight in the middle
of the curve a tube between the two stubs would follow, along it, and short
tubes join it to both stubs.

Topology: as for the ring, each disk is χ = -1 with three borders; the four
tubes between disks, the bulb and its two tubes are annuli (χ = 0) glued
along circles, so they only close stub ends. χ = -5, b = 5 (the rims). The
loop runs through five disks, entering each on the other side from the one
it left the last by, so it turns the surface over an odd number of times:
s = 1, genus (2 - χ - b)/s = (2 + 5 - 5)/1 = 2, the same surface as
``dyck_ring_5`` (the paper gives no numbers for it).
"""

import math

import numpy as np

from ..assembly.tube import centre_line
from ..modeling import Sculpt
from .dyck_ring_parts import ROW_LENGTH, chain, disk_shape, odd_ring_topology

TITLE = "Spiral of five Dyck disks"
SECTION = 8
FIGURE = "19"
SYMMETRY = "C1"
DISKS = 5
EXPECT = odd_ring_topology(DISKS)
LEVELS = 3
VIEW = {"elevation": 60.0, "azimuth": 15.0}
#: each disk is this times the one before
SHRINK = 0.9
#: each disk is turned this much from the one before: five disks sweep 300°,
#: the bulb fills the last 60° between the fifth and the first
STEP = math.radians(75.0)
#: the first disk's distance from the spiral's centre
START = 2.8
#: the bulb's length, as a fraction of the link it sits in the middle of
BULB_SHARE = 0.4


def spiral_placements():
    """(centre, forward, size) of each disk on r = START · SHRINK^(φ/STEP)."""
    b = math.log(SHRINK) / STEP
    out = []
    for k in range(DISKS):
        phi, r = k * STEP, START * SHRINK ** k
        c, s = math.cos(phi), math.sin(phi)
        out.append(((r * c, r * s, 0.0), (b * c - s, b * s + c, 0.0), SHRINK ** k))
    return out


def stub_end(s, obj, port):
    """Centre of a port's loop and the way out of the feature through it."""
    return s.port_points(obj, port).mean(axis=0), s.port_direction(obj, port)


def bulb_on_link(s, a, b, **params):
    """A straight bulb in the middle of the link from end ``a`` to end ``b``
    (the S-shaped curve leaving a and entering b along their ways out, as a
    tube between them would run), along the curve there."""
    (ca, na), (cb, nb) = a, b
    curve = centre_line(ca, na, cb, nb)
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))]
    half = int(np.searchsorted(arc, arc[-1] / 2))
    z = np.gradient(curve, axis=0)[half]
    z /= np.linalg.norm(z)
    x = np.cross(z, (0.0, 0.0, 1.0))
    x /= np.linalg.norm(x)
    length = BULB_SHARE * arc[-1]
    m = np.eye(4)
    m[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    m[:3, 3] = curve[half] - 0.5 * length * z
    return s.feature("bulb", name="Bulb", matrix=m, length=length, bend=0.0, **params)


def build():
    s = Sculpt("Dyck Spiral", levels=LEVELS, thickness_mm=1.6, mm_per_unit=16.0)
    disks = chain(s, spiral_placements())
    last, first = (disks[-1], "stub_1_up"), (disks[0], "stub_2_down")
    small, large = (disk_shape(SHRINK ** k)["stub_radius"] for k in (DISKS - 1, 0))
    bulb = bulb_on_link(s, stub_end(s, *last), stub_end(s, *first), end_radius_a=small,
                        end_radius_b=large, bulge_radius=0.5,
                        segments=s.port_length(*last), rings=12)
    s.tube(*last, bulb, "end_a", row_length=ROW_LENGTH)
    s.tube(bulb, "end_b", *first, row_length=ROW_LENGTH)
    return s.collection
