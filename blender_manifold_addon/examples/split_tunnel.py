"""A tunnel that splits into two branches and recombines: two branching tunnels joined branch to branch, two-sided, genus 1.

Section 10: "Tunnels may split into two or more branches and then recombine
in different ways" (the paper describes it in words; no figure shows it).

Construction: a ``branching_tunnel`` standing on its trunk, and its mirror
image above it (the same feature turned upside down), their junctions 2 × 1.6
apart. Each lower branch is joined to the upper branch above it by a curved
tube that leaves one branch and enters the other along their ways out (its
rows placed symmetrically about the middle), so the two tubes bow outwards
round an open eye in the middle. The trunks' ends
are the sculpture's two rims, the lower one its stand. The mirrors in the xz
and yz planes map every part onto itself or its twin, and so does the mirror
in the horizontal plane, which swaps the two halves: D2h.

Topology: a branching tunnel is χ = -1 with three borders; two of them are
χ = -2 with six; the two tubes are annuli (χ = 0) glued along the four
branch ends (circles, χ = 0), so χ = -2 and b = 2, the trunks' ends. The
tubes join the same side of each branch to the same side of the other
(inside to inside): two-sided, s = 2, genus (2 + 2 - 2)/2 = 1: the handle
is the eye round which the tunnel splits and recombines.
"""

import numpy as np

from ..assembly.tube import reach
from ..modeling import Sculpt

TITLE = "A tunnel that splits and recombines"
SECTION = 10
FIGURE = "—"
SYMMETRY = "D2h"
EXPECT = {"borders": 2, "sides": 2, "euler": -2, "genus": 1}
LEVELS = 3
VIEW = {"elevation": 10.0, "azimuth": 25.0}
#: the junctions' height above and below the middle
HALF = 1.6
ANGLE = 0.5
BRANCH = {"junction_radius": 1.0, "dome": 0.5, "trunk_radius": 1.4, "trunk_length": 0.8,
          "branch_a_radius": 0.42, "branch_a_length": 0.8, "branch_a_angle": ANGLE,
          "branch_b_radius": 0.42, "branch_b_length": 0.8, "branch_b_angle": ANGLE,
          "segments": 2, "rings": 3}
ROWS = 8


def turn_about_y(offsets, angle):
    c, s = np.cos(angle), np.sin(angle)
    return offsets @ np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def tube(s, low, high, branch, side):
    """A tube from the lower feature's ``branch`` up to the upper one's, made
    mirror-symmetric in z by hand (rows at equal steps of a Hermite curve in
    the xz plane, each end loop carried along it turned about y with its
    tangent, blended): the upper loop's vertex for each lower one is its
    mirror image, so the mirror swaps rows r and ROWS - r."""
    lower, upper = s.port_points(low, branch), s.port_points(high, branch)
    partner = [int(np.argmin(np.linalg.norm(upper - p * (1, 1, -1), axis=1))) for p in lower]
    ca, cb = lower.mean(axis=0), upper.mean(axis=0)
    way = np.array([side * np.sin(ANGLE), 0.0, np.cos(ANGLE)])
    out_b = way * (1, 1, -1)
    pull = reach(way, out_b, np.linalg.norm(cb - ca))
    points = [Sculpt.on_port(low, branch, k) for k in range(len(lower))]
    for r in range(1, ROWS):
        t = r / ROWS
        h = (2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2)
        dh = (6 * t**2 - 6 * t, 3 * t**2 - 4 * t + 1, -6 * t**2 + 6 * t, 3 * t**2 - 2 * t)
        centre = h[0] * ca + h[1] * pull * way + h[2] * cb - h[3] * pull * out_b
        tangent = dh[0] * ca + dh[1] * pull * way + dh[2] * cb - dh[3] * pull * out_b
        # the tangent's turn about y from the lower end's way out and from the upper's way in
        angle = np.arctan2(tangent[0], tangent[2])
        from_a = turn_about_y(lower - ca, angle - np.arctan2(way[0], way[2]))
        from_b = turn_about_y(upper[partner] - cb, angle - np.arctan2(-out_b[0], -out_b[2]))
        points += [tuple(p) for p in centre + (1 - t) * from_a + t * from_b]
    points += [Sculpt.on_port(high, branch, k) for k in partner]
    n = len(lower)
    faces = [[r * n + i, r * n + (i + 1) % n, (r + 1) * n + (i + 1) % n, (r + 1) * n + i]
             for r in range(ROWS) for i in range(n)]
    s.patch(points, faces)


def build():
    s = Sculpt("Split Tunnel", levels=LEVELS, thickness_mm=1.6, mm_per_unit=20.0)
    low = s.feature("branching_tunnel", name="Lower Branching", location=(0.0, 0.0, -HALF),
                    **BRANCH)
    # the half-turn about x keeps branch A at -x, so each tube joins A to A, B to B
    high = s.feature("branching_tunnel", name="Upper Branching", location=(0.0, 0.0, HALF),
                     rotation=(180.0, 0.0, 0.0), **BRANCH)
    for branch, side in (("branch_a", -1.0), ("branch_b", 1.0)):
        tube(s, low, high, branch, side)
    return s.collection
