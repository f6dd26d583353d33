"""A ring of four Dyck disks (two-sided) made a ring of five (single-sided) with one move: Insert Dyck Disk.

Section 8: "any such loop formed by an odd number of disks will result in
a single-sided 2-manifold". Four disks stand where five would
(``dyck_ring_5``'s circle, every fifth of it), the fourth's tube reaching
over the empty place to the first; Insert Dyck Disk (Single-Sided Moves in
the sidebar) puts a disk like the first into the middle of that tube,
facing along it, and splits the tube through the new disk's two stubs.

Topology, before → after: n disks in a loop have χ = −n and b = n (the
disks' rims). Four is even: every tube turns the surface over once and four
turns bring it back, s = 2, genus (2 + 4 − 4)/2 = 1. The new disk takes one
from χ and adds a rim, χ = −5 and b = 5, and one more turn: s = 1, genus
(2 + 5 − 5)/1 = 2 — what ``dyck_ring_5`` has.
"""

import math

import bpy

from blender_manifold_addon.examples.dyck_ring_parts import RING_VIEW, chain, link, odd_ring_topology
from blender_manifold_addon.modeling import Sculpt

TITLE = "A ring of four Dyck disks, one disk more"
SECTION = 8
FIGURE = "18c"
BEFORE = {"borders": 4, "sides": 2, "euler": -4, "genus": 1}
EXPECT = odd_ring_topology(5)
LEVELS = 3
VIEW = RING_VIEW
RADIUS = 2.35


def ring_of_four():
    """Four disks on the circle of a ring of five, the fifth place empty."""
    s = Sculpt("Dyck Ring 4", levels=LEVELS, thickness_mm=1.6, mm_per_unit=16.0)
    angles = [2 * math.pi * k / 5 for k in range(4)]
    disks = chain(s, [((RADIUS * math.cos(a), RADIUS * math.sin(a), 0.0),
                       (-math.sin(a), math.cos(a), 0.0), 1.0) for a in angles])
    link(s, disks[-1], disks[0])
    return s


def build():
    s = ring_of_four()
    change = s.insert_dyck_disk(bpy.data.objects["Disk 4"], "stub_1_up", name="Disk 5")
    assert [{k: getattr(t, k) for k in EXPECT} for t in (change.before, change.after)] \
        == [BEFORE, EXPECT], change.line()
    return s.collection
