"""Séquin and Collins's Heptoroid: a seven-storey Scherk tower bent into a twisted loop; single-sided, one knotted border.

Section 2, Fig. 3c: "a generalization of a 6- or 7-story Scherk-Tower bent
into a closed, possibly twisted loop … a non-orientable, single-sided
surface with a heavily knotted border".

Construction: one connecting patch. A Scherk tower's cross-section is, at
each storey's saddle, an X of four arms (to the flange tips NE, NW, SW, SE
of a square frame) and, between two saddles, two curves pairing the arms:
NE–NW with SW–SE ("=") or NW–SW with SE–NE ("||"), alternating storey by
storey. Per storey: ``ARM`` vertices along each arm of the saddle, the first
four the corners of a small square in the middle (a saddle vertex of
valence 8 would have walls too thin to print), and ``ARM`` along each arm of
each of the two curves; quads join each curve to the saddle below and the
saddle above it, one of them across the square's side. The tower's axis is
bent round a circle of radius ``RING`` in the xz plane while its
cross-section turns by ``TWIST`` = 3 quarter turns in all: after seven
storeys (an odd number) the pairing above the last saddle is the one the
first saddle has above it, and a quarter turn (mod a half turn) swaps the
pairings, so the loop closes onto itself with the arm d of the last frame
welded to the arm d + 3 of the first.

Symmetry: the half-turn about the ring's radius through the middle of the
first storey (the z axis) maps the loop onto itself, storey 1 + j onto
storey 1 − j; there the frame has turned by a multiple of 90°, so the
half-turn's reflection of the cross-section maps each pairing onto itself,
and at the far end of the axis (the saddle of storey 5) the 270° of twist
turn it into the pairing the saddle has on its other side. No other: the
twist makes the loop chiral and no rotation about the ring's axis maps a
storey onto the next (the frame there has turned by 270°/7): C2.

Topology: a storey of the loop has 8·ARM vertices, 8·ARM − 3 faces (its
saddle's square and 4·(2·ARM − 1) quads) and 16·ARM − 2 edges (the faces'
32·ARM − 12 sides, all shared by two faces but the 8 along the flange
tips): χ = −1 per storey, −7 for the loop, one per saddle. Border: the
flange tips, one curve per arm direction; the quarter turn (mod a half) of
twist joins them into one loop, b = 1, which
goes four times round the ring while turning three times round its core:
a (4, 3) torus knot. Single-sided: the two sides of a straight Scherk tower
face the N and S sectors of the frame on one side and the E and W sectors
on the other, and the quarter turn welds an N–S side to an E–W one: s = 1.
Genus (2 − χ − b)/s = (2 + 7 − 1)/1 = 8.
"""

import numpy as np

from ..modeling import Sculpt

TITLE = "Heptoroid"
SECTION = 2
FIGURE = "3c"
SYMMETRY = "C2"
EXPECT = {"borders": 1, "sides": 1, "euler": -7, "genus": 8}
#: "a non-orientable, single-sided surface with a heavily knotted border"
PAPER = {"sides": 1, "borders": 1}
LEVELS = 3
TEST_LEVELS = 2
VIEW = {"elevation": 15.0, "azimuth": 20.0}

STOREYS = 7
#: the cross-section's turn over the whole loop, in quarter turns (odd)
TWIST = 3
ARM = 2          # vertices along an arm, from the saddle's square to the flange tip
CORE = 0.25      # the saddle's square: its corners' distance from the tower's axis
FLANGE = 1.0     # the flange tips' distance from the tower's axis
RING = 2.3       # the radius of the circle the axis is bent round
#: how far a pairing curve's innermost vertices stand off the saddle's
#: square, towards the sector the curve bounds
GAP = 0.4


def direction(d):
    """The cross-section's arm d (0..3: NE, NW, SW, SE) as a unit vector."""
    a = np.pi / 4 + np.pi / 2 * d
    return np.array([np.cos(a), np.sin(a)])


def place(storeys, p):
    """A cross-section point ``p`` at ``storeys`` along the loop (the first
    storey's middle at 0.5, on the z axis), in space."""
    psi = 2 * np.pi * (storeys - 0.5) / STOREYS
    turn = np.pi / 2 * TWIST * (storeys - 0.5) / STOREYS
    c, s = np.cos(turn), np.sin(turn)
    rho, zeta = c * p[0] - s * p[1], s * p[0] + c * p[1]
    radial = np.array([np.sin(psi), 0.0, np.cos(psi)])
    return (RING + rho) * radial + np.array([0.0, zeta, 0.0])


def mesh():
    """The loop's points and faces."""
    points = []

    def add(storeys, p):
        points.append(place(storeys, p))
        return len(points) - 1

    # the saddles: a square in the middle, its corners the arms' first vertices
    arms = [[[add(k, (CORE + (FLANGE - CORE) * i / (ARM - 1)) * direction(d))
              for i in range(ARM)] for d in range(4)] for k in range(STOREYS)]
    faces = [[arms[k][d][0] for d in range(4)] for k in range(STOREYS)]

    def arm(level, d):
        """Arm d of saddle ``level``; the saddle after the last is the first,
        its arms turned by TWIST quarter turns."""
        return arms[0][(d + TWIST) % 4] if level == STOREYS else arms[level][d]

    for k in range(STOREYS):
        for first in (k % 2, k % 2 + 2):  # the pairing: arms (0, 1), (2, 3) or (1, 2), (3, 0)
            pair = (first, (first + 1) % 4)
            toward = (direction(pair[0]) + direction(pair[1])) / np.sqrt(2)
            curve = [[add(k + 0.5, (CORE + (FLANGE - CORE) * i / (ARM - 1)) * direction(d)
                          + GAP * (ARM - 1 - i) / (ARM - 1) * toward) for i in range(ARM)]
                     for d in pair]
            for level in (k, k + 1):
                (a, b), (u, w) = (arm(level, d) for d in pair), curve
                faces.append([a[0], u[0], w[0], b[0]])
                faces += [[x[i], x[i + 1], y[i + 1], y[i]] for x, y in ((a, u), (w, b))
                          for i in range(ARM - 1)]
    return points, faces


def build():
    s = Sculpt("Heptoroid", levels=LEVELS, thickness_mm=2.0, mm_per_unit=25.0)
    s.patch(*mesh())
    return s.collection
