"""Shared construction of the rings of Dyck disks (section 8): upright disks
in a loop, each one's up stub joined to the next one's down stub by a tube
(``Sculpt.tube``) that curves smoothly out of one stub into the other.
"""

import math

import numpy as np

from ..modeling import Sculpt

#: the tubes' rows are this many times as long as their loops' edges
ROW_LENGTH = 1.5
#: the gallery's camera for a ring: from above, between two disks' planes
RING_VIEW = {"elevation": 50.0, "azimuth": 0.0}


def odd_ring_topology(disks):
    """EXPECT of a ring of an odd number of disks: χ = -n, b = n, s = 1, genus 2."""
    assert disks % 2
    return {"borders": disks, "sides": 1, "euler": -disks, "genus": 2}


def disk_frame(centre, forward):
    """A Dyck disk's 4×4 matrix: standing upright at ``centre`` facing along
    ``forward`` (its up stub points that way), its up stub above its down
    stub."""
    z = np.asarray(forward, dtype=np.float64)
    z = z / np.linalg.norm(z)
    # the up stub sits at the disk's local -x: local x points down
    x = np.array([0.0, 0.0, -1.0])
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, :3] = np.column_stack([x, y, z])
    m[:3, 3] = centre
    return m


def disk_shape(size):
    """A Dyck disk's parameters, ``size`` times the rings' proportions; two
    long rows along each stub keep its bend into the disk wider than the wall."""
    return {"disk_radius": 1.2 * size, "stub_radius": 0.24 * size,
            "stub_length": 0.7 * size, "separation": 0.8 * size, "rings": 2}


def disk(s, name, centre, forward, size=1.0):
    return s.feature("dyck_disk", name=name, matrix=disk_frame(centre, forward),
                     **disk_shape(size))


def chain(s, placements):
    """Disks ``Disk 1``, ``Disk 2``, ... at ``placements`` (centre, forward,
    size), each one's up stub joined by a tube to the next one's down stub."""
    disks = [disk(s, f"Disk {k + 1}", centre, forward, size)
             for k, (centre, forward, size) in enumerate(placements)]
    for a, b in zip(disks, disks[1:]):
        link(s, a, b)
    return disks


def link(s, a, b):
    s.tube(a, "stub_1_up", b, "stub_2_down", row_length=ROW_LENGTH)


def ring(name, count, radius, *, mm_per_unit, levels):
    """``count`` equal disks on a circle of ``radius``, facing along it, in a
    closed chain. Each disk is its own feature (not a symmetry copy) so that
    one can be changed alone, as Hild would break the symmetry."""
    s = Sculpt(name, levels=levels, thickness_mm=1.6, mm_per_unit=mm_per_unit)
    angles = [2 * math.pi * k / count for k in range(count)]
    disks = chain(s, [((radius * math.cos(a), radius * math.sin(a), 0.0),
                       (-math.sin(a), math.cos(a), 0.0), 1.0) for a in angles])
    link(s, disks[-1], disks[0])
    return s.collection
