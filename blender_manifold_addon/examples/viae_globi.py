"""A Viae Globi ribbon: a road travelling round a sphere, three times up and down.

Section 2, Fig. 4: with SLIDE's progressive sweeps Séquin captured Collins'
*Pax Mundi* and designed the *Viae Globi*, "in which a ribbon travels along
the surface of a sphere". Here a sweep (``generators.sweep``) follows a closed
path on a sphere of radius R round the vertical axis, its latitude rising and
falling three times:

    longitude = t,   latitude = A·sin 3t,   t in [0, 2π).

The sweep's "away from the origin" frame makes the ribbon's normal the
sphere's, so the ribbon lies on the sphere, arched across to its curvature
(a sagitta of w²/8R), like a road on a globe. The path is a graph over the
longitude, so it never comes near itself.

Topology: a ribbon swept along a closed path without twist is an annulus
(``sweep``'s table): b = 2, s = 2, χ = 0, genus (2 − 0 − 2)/2 = 0.

Symmetry: the path has the turns by 120° about z, the half-turns about the
three horizontal axes through its crossings of the equator (t → −t, latitude
→ −latitude), and the mirrors through its peaks (t → π/3 − t): D3d, with the
inversion (t → t + π). The ribbon (its profile symmetric across the path, its
frame the sphere's normal, one width all along) and the path's samples (a multiple of 6, from the
crossing at t = 0, evenly by length) keep all of it.
"""

import math

import numpy as np

from ..modeling import Sculpt

TITLE = "Viae Globi"
SECTION = 2
FIGURE = "4a"
SYMMETRY = "D3d"
EXPECT = {"borders": 2, "sides": 2, "euler": 0, "genus": 0}
LEVELS = 3
VIEW = {"elevation": 30.0, "azimuth": 20.0}

RADIUS = 2.0     # of the sphere
AMPLITUDE = 0.55  # the road's highest latitude, radians
WIDTH = 0.7
POINTS = 96      # of the path given to the sweep
SEGMENTS = 72    # quads along the ribbon: a multiple of 6


def path():
    t = 2 * math.pi * np.arange(POINTS) / POINTS
    lat = AMPLITUDE * np.sin(3 * t)
    return RADIUS * np.c_[np.cos(lat) * np.cos(t), np.cos(lat) * np.sin(t), np.sin(lat)]


def build():
    s = Sculpt("Viae Globi", levels=LEVELS, thickness_mm=2.0, mm_per_unit=25.0)
    s.sweep(path(), cyclic=True, name="Road", frame=2, twist=0.0, width=WIDTH, width_end=WIDTH,
            arch=WIDTH / (8 * RADIUS), segments=SEGMENTS, segments_across=3)
    return s.collection
