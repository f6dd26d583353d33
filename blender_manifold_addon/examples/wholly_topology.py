"""The 72-vertex topology model of Wholly: nine octagons joined by eight tunnels of two flat arches each.

Section 6, Fig. 12b: "a simple polyhedral model that yields the proper
topology for Wholly … all 72 vertices of this model": an orientable surface
of genus 4 with a single border, a chain of eight side-by-side tunnels
separated by seven saddle walls. This is that coarse control mesh, before
any of the modelling of ``wholly`` (Fig. 13) that shapes it.

Construction: one connecting patch along z. Nine cross-sections, each an
octagonal face on the 8 vertices round a square (its corners and the middle
of its sides): 9 × 8 = 72 vertices, and no others. Tunnel k (k = 1..8)
joins sections k and k + 1 by two arches, each two quads from one side of
section k (3 vertices) to the same side of section k + 1; odd tunnels join
the two sides across one diagonal of the picture (``SIDES[0]``), even ones
the other two, so each middle section has one tunnel on each of its four
sides, two towards each neighbour: a saddle wall. A side's middle vertex is
moved ``BULGE`` towards the section its arch goes to, so the walls are
saddles before subdivision too.

Symmetry: the mirrors through the chain's axis and each pair of opposite
sides' middles keep every tunnel; the quarter turn about the axis followed
by the mirror across the middle section (an S4 rotoreflection) maps section
k to section 10 − k and tunnel k, across one diagonal, to tunnel 9 − k,
across the other. The squares are turned by 45° so those mirrors are the
ones D2d has between its two-fold axes x and y: D2d. No C4 (odd and even
tunnels differ) and no mirror across the middle section (it maps tunnel 1
onto tunnel 8, across the other diagonal).

Topology: each section a disk (χ = 1), each arch a disk glued to the
sections along two arcs (χ − 2 = −1): χ = 9 − 16 = −7. Counted: the
sections' 72 edges and 3 rungs per arch, E = 72 + 16·3 = 120, F = 9 + 32 =
41, χ = 72 − 120 + 41 = −7. The free border is every arch's two outer
rungs and the ends' unused sides, one loop through every section corner, as
in ``wholly`` (an even number of tunnels): b = 1.
Two-sided (each wall's two faces continue into the tunnels on its two
sides): s = 2, genus (2 − χ − b)/s = (2 + 7 − 1)/2 = 4, the paper's.
"""

import numpy as np

from ..modeling import Sculpt

TITLE = "Wholly: the topology model"
SECTION = 6
FIGURE = "12b"
SYMMETRY = "D2d"
EXPECT = {"borders": 1, "sides": 2, "euler": -7, "genus": 4}
#: "an orientable surface of genus 4 with a single border … all 72 vertices"
PAPER = {"genus": 4, "borders": 1, "sides": 2}
#: the paper's vertex count
VERTICES = 72
LEVELS = 3
VIEW = {"elevation": 30.0, "azimuth": -35.0}

SECTIONS = 9
SPACING = 1.0
HALF = 0.6       # half the squares' side
BULGE = 0.15     # a side's middle moved towards its arch's other section (of SPACING)
#: the squares' ring: (along e1, along e2) in half sides, a side every two
RING = ((1, -1), (1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1))
#: the ring slots of each side: +e1, +e2, -e1, -e2
SIDE_SLOTS = ((0, 1, 2), (2, 3, 4), (4, 5, 6), (6, 7, 0))
#: the two sides an odd tunnel joins (+e2, -e2), an even one (+e1, -e1)
SIDES = ((1, 3), (0, 2))
#: the squares' axes, at 45° to x and y
E1 = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
E2 = np.array([-1.0, 1.0, 0.0]) / np.sqrt(2)


def tunnel_sides(tunnel):
    """The sides tunnel ``tunnel`` (from 0, between sections ``tunnel`` and
    ``tunnel`` + 1) joins."""
    return SIDES[tunnel % 2]


def mesh():
    """The model's 72 points and 41 faces."""
    points = []
    for k in range(SECTIONS):
        z = (k - (SECTIONS - 1) / 2) * SPACING
        for slot, (a, b) in enumerate(RING):
            shift = 0.0
            if 0 in (a, b):  # a side's middle: towards the section its arch goes to
                side = next(s for s, slots in enumerate(SIDE_SLOTS) if slots[1] == slot)
                if k > 0 and side in tunnel_sides(k - 1):
                    shift = -BULGE
                elif k < SECTIONS - 1 and side in tunnel_sides(k):
                    shift = BULGE
            points.append(HALF * (a * E1 + b * E2) + np.array([0.0, 0.0, z + shift * SPACING]))
    faces = [[k * len(RING) + i for i in range(len(RING))] for k in range(SECTIONS)]
    for t in range(SECTIONS - 1):
        for side in tunnel_sides(t):
            a = [t * len(RING) + i for i in SIDE_SLOTS[side]]
            b = [(t + 1) * len(RING) + i for i in SIDE_SLOTS[side]]
            faces += [[a[i], a[i + 1], b[i + 1], b[i]] for i in range(2)]
    return points, faces


def build():
    s = Sculpt("Wholly Topology", levels=LEVELS, thickness_mm=2.0, mm_per_unit=20.0)
    s.patch(*mesh())
    return s.collection
