"""The Sudanese Möbius band: a Möbius band whose one border is a round circle.

Section 7, Fig. 16a: "it has a single circular border connected to a roughly
spherical bag", the start of the Möbius rim (Fig. 16b-d).

Construction: on the unit sphere S³ of C², the points (z1, z2) =
(sin η e^{iφ}, cos η e^{i φ/2}), η in [0, π], φ in [0, 2π], form a Möbius
band: (η, φ + 2π) is the point (π − η, φ). Its border, η = 0 and η = π, is
one great circle (z1 = 0, |z2| = 1). Stereographic projection from a point
of S³ off the band maps it into space without crossing itself, and the great
circle onto a round circle. The band is one connecting patch: a grid in
(φ, η) whose last column is welded to its first upside down.

Symmetry: complex conjugation maps the band onto itself ((η, φ) to
(η, −φ)) and fixes the projection point, a real one; in space it is a
half-turn about z: C2. The band's other symmetries (turning φ, with z1
twice as fast as z2) move the projection point, so the projected band keeps
only the half-turn.

Topology: a Möbius band, χ = 0 (the grid's V − E + F), one border loop
(b = 1), single-sided (s = 1): genus (2 − 0 − 1)/1 = 1, the cross-cap of a
projective plane with a hole.
"""

import numpy as np

from ..modeling import Sculpt

TITLE = "Sudanese Möbius band"
SECTION = 7
FIGURE = "16a"
SYMMETRY = "C2"
EXPECT = {"borders": 1, "sides": 1, "euler": 0, "genus": 1}
#: "It has a single circular border"
PAPER = {"borders": 1}
LEVELS = 3
VIEW = {"elevation": 20.0, "azimuth": 65.0}

AROUND = 24   # quads along φ
ACROSS = 8    # quads across, η from 0 to π
#: the projection point (−cos β, 0, sin β, 0): β = 45° keeps it farthest from the band
BETA = np.pi / 4


def band_point(eta, phi):
    """The band's point (η, φ) projected into space from (−cos β, 0, sin β, 0),
    the half-turn's axis along z."""
    x = np.array([np.sin(eta) * np.cos(phi), np.sin(eta) * np.sin(phi),
                  np.cos(eta) * np.cos(phi / 2), np.cos(eta) * np.sin(phi / 2)])
    pole = np.array([-np.cos(BETA), 0.0, np.sin(BETA), 0.0])
    axis = np.array([np.sin(BETA), 0.0, np.cos(BETA), 0.0])
    return np.array([x[1], x[3], x @ axis]) / (1.0 - x @ pole)


def grid():
    """Points (φ column by η row) and quads; column AROUND is column 0 upside down."""
    points = [band_point(np.pi * j / ACROSS, 2 * np.pi * i / AROUND)
              for i in range(AROUND) for j in range(ACROSS + 1)]

    def index(i, j):
        return (i * (ACROSS + 1) + j) if i < AROUND else ACROSS - j

    faces = [[index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)]
             for i in range(AROUND) for j in range(ACROSS)]
    return points, faces


def build():
    s = Sculpt("Sudanese Band", levels=LEVELS, thickness_mm=2.0, mm_per_unit=25.0)
    s.patch(*grid())
    return s.collection
