"""Wholly with the end modules: five saddles between two whole toroids, each with one saddle connector; Wholly's eight passages in a row; orientable, genus 5, one border.

Section 6, Fig. 15c: "a special end-module, consisting of a complete,
wellformed toroid with a single saddle connector on one side", which gave
the paper its best match of *Wholly*; between the two ends, a chain of
saddle elements (Figs. 15a, b). The eye counts *Wholly*'s eight passages
in a row: here the two toroids' holes and six arched tunnels.

Construction, along x: section 0 and section 6 are ``toroid_end``
features, whole tori standing up (their holes across the chain, as the
tunnels' passages are), with one opening on their outer side facing the
chain; sections 1–5 are ``saddle`` features, each in its own plane across
the chain, stretched, turned in its plane and shifted (``wholly.saddle``),
bending the opposite way to its neighbour. Tunnels 1–6 are each two arches
of quads between facing sides of neighbouring sections (``wholly.tunnel``):
odd tunnels join the top and bottom sides, even ones the front and back
sides. An opening is the end module's saddle connector: its four sides
have five quads each, and an arch takes the middle three of a side (a
saddle side's count), leaving its corners free. The torus goes on round
the opening's corners and beyond its sides, so an arch on a whole side
would meet the border there in a cusp, and one leaving straight out (as
from a saddle) would fold back onto the torus: these leave between out and
along the chain, and come down on the saddle as usual.

Topology: five saddles are χ = 5; each end module is a torus less a disk,
χ = -1 with one border (its opening); each of the twelve arches is a disk
glued along two arcs, 1 - 2 = -1: χ = 5 - 2 - 12 = -9. An opening, like an
end section of the tunnel chain, has two arcs glued to arches and two free
stretches (a side and the corners next to it) linking the arches' free
sides; with an even number of tunnels the chains of free sides close into
one loop: b = 1. Two-sided (the space on each side of a wall continues into
the neighbouring tunnel or the toroid's hole): genus (2 + 9 - 1)/2 = 5.
*Wholly* (nine sections, eight tunnels) has genus 4: each end module is a
handle more than the end section it replaces, so the same eight passages
in a row are one handle more; the paper gives no genus for this model.
No symmetry: every section is its own.
"""

import math

import numpy as np

from ..modeling import Sculpt
from .wholly import SEGMENTS, SPACING, arch, directions, saddle, tunnel

TITLE = "Wholly with toroid end modules"
SECTION = 6
FIGURE = "15c"
SYMMETRY = "C1"
EXPECT = {"borders": 1, "sides": 2, "euler": -9, "genus": 5}
#: Wholly's "orientable surface … with a single border" (the paper gives this model no genus)
PAPER = {"borders": 1, "sides": 2}
LEVELS = 3
VIEW = {"elevation": 35.0, "azimuth": -20.0}
#: the five saddles: (width, height, angle°, shift x, y, z in spacings), as in ``wholly``
SADDLES = ((0.9, 1.3, -10, 0.1, 0.15, 0.0), (1.3, 0.9, 14, -0.05, -0.1, 0.15),
           (1.0, 1.2, -6, 0.1, 0.1, -0.1), (1.2, 1.0, 10, 0.0, -0.15, 0.05),
           (0.9, 1.3, -12, 0.1, 0.15, -0.1))
#: the end modules: (major radius, minor radius, opening width°, height°, shift y, z)
ENDS = ((0.75, 0.42, 60, 90, 0.0, 0.1), (0.8, 0.4, 62, 90, -0.1, 0.0))


def end_module(s, k, major, minor, width, height, sy, sz):
    """A toroid end standing up (its hole across the chain, as the tunnels'
    passages are), whose opening's centre is in section k's plane x = k
    spacings, facing along the chain into it (the
    first end faces +x, the last, turned about z, -x)."""
    facing = 1.0 if k == 0 else -1.0
    return s.feature("toroid_end", name=f"Toroid End {k + 1}",
                     location=(k * SPACING - facing * (major + minor), sy * SPACING,
                               sz * SPACING),
                     rotation=(90.0, 0.0, 0.0 if k == 0 else 180.0),
                     major_radius=major, minor_radius=minor,
                     opening_width=math.radians(width), opening_height=math.radians(height),
                     opening_segments=SEGMENTS + 2)


def end_tunnel(s, end, facing, saddle_obj, end_dir, saddle_dir):
    """The tunnel between an end module's opening and its neighbouring
    saddle, its arches leaving the middle of the opening's sides between
    straight out and along the chain (``facing``)."""
    out = (end_dir + saddle_dir) / np.linalg.norm(end_dir + saddle_dir)
    for sign in (1, -1):
        leave = 1.7 * facing + sign * end_dir
        # the middle of the opening's side (furthest along the chain too), its corners left free
        arch(s, (end, "opening", sign * end_dir + 0.2 * facing),
             (saddle_obj, "border", sign * saddle_dir),
             sign * saddle_dir, leave=leave / np.linalg.norm(leave))


def build():
    s = Sculpt("Wholly Toroid Ends", levels=LEVELS, thickness_mm=1.6, mm_per_unit=15.0)
    last = len(SADDLES) + 1
    ends = [end_module(s, 0, *ENDS[0])]
    saddles = [saddle(s, k, *shape) for k, shape in enumerate(SADDLES, start=1)]
    ends.append(end_module(s, last, *ENDS[1]))
    # odd tunnels join top and bottom sides, even ones front and back
    for k in range(2, last):
        tunnel(s, saddles[k - 2], directions(SADDLES[k - 2][2])[k % 2],
               saddles[k - 1], directions(SADDLES[k - 1][2])[k % 2])
    for end, facing, k, neighbour in ((ends[0], 1.0, 1, 0), (ends[1], -1.0, last, -1)):
        end_tunnel(s, end, np.array([facing, 0.0, 0.0]), saddles[neighbour],
                   directions(0.0)[k % 2], directions(SADDLES[neighbour][2])[k % 2])
    return s.collection
