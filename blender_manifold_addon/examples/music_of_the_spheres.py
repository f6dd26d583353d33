"""A trefoil-knot ribbon with three half-twists: a knotted, single-sided road.

Section 2, Fig. 4c: some of the *Viae Globi* "had knotted sweep paths, such
as *Music of the Spheres*". Here a sweep follows the trefoil as a (2, 3)
torus knot round the vertical axis,

    x + iy = (R + r·cos 3t)·e^{2it},   z = r·sin 3t,   t in [0, 2π),

its ribbon's normal pointing away from the knot's centre (the sweep's
"away from the origin" frame), so it lies on the spheres about the centre
that it passes through: on the outer strands it faces out, on the inner
ones, where they pass under, it faces out too, below them. Over the loop it
turns three half-turns about the path: one in each lobe.

Topology: a ribbon on a closed path with an odd number of half-turns is a
Möbius band (``sweep``'s table): one border loop (the edge runs twice round
the knot), single-sided: b = 1, s = 1, χ = 0, genus (2 − 0 − 1)/1 = 1. The
knotting changes how it sits in space, not its topology.

Symmetry: the torus knot has the turns by 120° about z (t → t + 2π/3) and
the half-turns about the horizontal axes through its outermost points
(t → −t): D3, and no mirror (a trefoil is chiral). The ribbon keeps them:
its frame follows the centre, a third of the loop adds one half-turn (which
lands a ribbon on itself, its edges swapped), and running the loop backwards
turns the twist the same way; the path's samples (a multiple of 6, from t = 0
on an axis, evenly by length) map onto each other.
"""

import math

import numpy as np

from ..modeling import Sculpt

TITLE = "Music of the Spheres"
SECTION = 2
FIGURE = "4c"
SYMMETRY = "D3"
EXPECT = {"borders": 1, "sides": 1, "euler": 0, "genus": 1}
LEVELS = 3
VIEW = {"elevation": 55.0, "azimuth": 30.0}

R, r = 2.0, 0.9   # the torus the knot winds round
WIDTH = 0.55
POINTS = 144     # of the path given to the sweep
SEGMENTS = 144   # quads along the ribbon: a multiple of 6


def path():
    t = 2 * math.pi * np.arange(POINTS) / POINTS
    around = R + r * np.cos(3 * t)
    return np.c_[around * np.cos(2 * t), around * np.sin(2 * t), r * np.sin(3 * t)]


def build():
    s = Sculpt("Music of the Spheres", levels=LEVELS, thickness_mm=2.0, mm_per_unit=20.0)
    s.sweep(path(), cyclic=True, name="Trefoil", frame=2, width=WIDTH, width_end=WIDTH,
            twist=3 * math.pi, segments=SEGMENTS, segments_across=3)
    return s.collection
