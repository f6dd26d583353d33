"""The Sudanese Möbius band with its round rim relaxed into a loopy 3D figure-8: still one border, single-sided.

Section 7, Fig. 16b: "I extend the circular rim into a loopy figure-8-shape,
letting the border follow the tangential pull of the attached surface": the
step from ``sudanese_band`` (Fig. 16a) to the Möbius rim of
``moebius_rim_sculpture`` (Fig. 16c).

Construction: the grid of ``sudanese_band`` (the band (η, φ) on S³,
projected stereographically), with ``EXTEND`` more rows beyond each of its
two border rows, η = 0 and η = π, that carry on the band's own
parametrisation past them: η = −δ and π + δ. So the border moves along the
surface's own tangent (its outward conormal), by δ(ψ) = 0.3 + 0.7·sin²ψ
(``REACH``) at the border point ψ (the round circle's angle, ψ = φ/2
on the row η = 0 and φ/2 + π on η = π): least at the top and bottom of the
circle, most at its sides. There the conormal points at the circle's
centre, so the sides pull in to a waist, and where it points out of the
circle's plane (ψ = 45°, 135°, …) the rim waves out of it. Seen along x
(the picture's view) the control mesh's rim is a figure-8: a lobe 3.5
units wide above a waist 0.74 wide and a lobe 0.8 wide below (unequal, as
the projection draws the band's two halves; the bottom lobe is barely wider
than the waist); in space it rises and falls out of that plane by up to 1.4
units (the circle's radius is 1.41). The last column is welded to
the first upside down, as in the band: the extension rows continue each
other across that seam, since (η, φ + 2π) is the point (π − η, φ) for
every η.

Symmetry: δ(−ψ) = δ(ψ), so the band's half-turn about z, (η, φ) to
(η, −φ), keeps the extension: C2, as ``sudanese_band``.

Topology: still a grid of quads, AROUND columns by ACROSS + 2·EXTEND rows,
with its ends welded reversed: a Möbius band. χ = V − E + F = 0 (a grid
strip closed into a band), b = 1 (its two long sides are one loop, joined
across the reversed weld), s = 1, genus (2 − 0 − 1)/1 = 1. Moving the rim
changes its shape, not the topology.
"""

import numpy as np

from ..modeling import Sculpt
from .sudanese_band import ACROSS, AROUND, band_point

TITLE = "Sudanese band, rim relaxed into a figure-8"
SECTION = 7
FIGURE = "16b"
SYMMETRY = "C2"
EXPECT = {"borders": 1, "sides": 1, "euler": 0, "genus": 1}
#: "relaxing the rim into a 3D figure-8 shape": a single border still
PAPER = {"borders": 1}
LEVELS = 3
VIEW = {"elevation": 10.0, "azimuth": 90.0}

EXTEND = 2     # rows beyond each border row
#: the extension's reach in η at the top and bottom of the circle (ψ = 0°,
#: 180°: it must not vanish, or the extension's quads collapse there) and
#: how much further at its sides (ψ = 90°, 270°)
REACH = (0.3, 0.7)


def reach(psi):
    """How far in η the rim moves out at the border point ψ."""
    return REACH[0] + REACH[1] * np.sin(psi) ** 2


def grid():
    """Points (φ column by row, η from −δ to π + δ) and quads; column AROUND
    is column 0 upside down."""
    rows = ACROSS + 2 * EXTEND + 1
    points = []
    for i in range(AROUND):
        phi = 2 * np.pi * i / AROUND
        low, high = reach(phi / 2), reach(phi / 2 + np.pi)
        etas = np.r_[-low * np.arange(EXTEND, 0, -1) / EXTEND,
                     np.pi * np.arange(ACROSS + 1) / ACROSS,
                     np.pi + high * np.arange(1, EXTEND + 1) / EXTEND]
        points += [band_point(eta, phi) for eta in etas]

    def index(i, j):
        return (i * rows + j) if i < AROUND else rows - 1 - j

    faces = [[index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)]
             for i in range(AROUND) for j in range(rows - 1)]
    return points, faces


def build():
    s = Sculpt("Sudanese Figure-8", levels=LEVELS, thickness_mm=2.0, mm_per_unit=25.0)
    s.patch(*grid())
    return s.collection
