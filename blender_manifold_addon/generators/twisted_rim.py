"""Twisted rim: the rim's free-form B-spline ribbon (see ``rim``) turning by
an odd number of half-turns, 2·twists + 1, at a steady rate around the loop.
It has the rim's control points, and in Blender the rim's curve object that
drives them (``rim_curve``).

A kind's topology must not depend on its parameters, so the half-twisted rim
is a kind of its own rather than an even/odd switch on ``rim``: with an odd
count reach(1) = −reach(0), and the weld closes the ribbon as a Möbius band
(see ``ribbon``): b = 1, s = 1, χ = 0. Its one port walks edge v0 and then
edge v1, which the flipped weld joins end to end.
"""

from .ribbon import TWISTS, half_turns, resolution, ribbon_kind
from .rim import make_frame, shape_params


KIND = ribbon_kind(
    make_frame(half_turns), half_twisted=True,
    name="twisted_rim",
    colour="rim",
    label="Twisted Rim",
    description="A single-sided ribbon along a closed B-spline curve, with an odd number "
                "of half-twists",
    params=(
        *shape_params(tilt=0.0),
        TWISTS,
        *resolution(32, 2),
    ),
    size=lambda m, p: p["radius"],
    icon="CURVE_NCIRCLE",
)
