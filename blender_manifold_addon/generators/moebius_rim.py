"""Möbius rim (section 7): a single-sided ribbon along a loopy 3D figure-8,
the circular rim of a Sudanese Möbius band relaxed into two lobes.

Centre curve (a lemniscate of Gerono lifted into 3D), t = 2πu:

    x = size·sin t,   y = size/stretch·sin 2t,   z = size·undulation·cos t.

Seen from above it is a figure-8 crossing itself at the origin (t = 0 and
t = π), but there the curve passes at heights ±size·undulation, so it never
meets itself; each lobe climbs from one crossing height to the other. Its
horizontal speed never vanishes, so the level frame (a horizontal normal and
an upward one) is defined all along, and it comes back to itself after the
loop (a figure-8 turns by zero in total).

The ribbon turns about the curve by (2k + 1) half-turns at a steady rate: flat
at the upper crossing, upright at the lower one. So reach(1) = −reach(0), and
the weld closes it as a Möbius band (see ``ribbon``): b = 1, s = 1, χ = 0.
Its width is capped so that it stays clear of itself at the crossing, in the
lobe tips and across the lobes (see ``half_width``).
"""

from .expr import MathBase, Point, Value
from .feature import Param
from .ribbon import TWISTS, half_turns, level_frame, resolution, ribbon_kind, scale, turned


def half_width(m: MathBase, p: dict) -> Value:
    """Half the width, capped at 0.18·size: measured over the whole range of
    stretch, undulation and twists, the ribbon first runs into itself at
    about 0.2·size (the thin passes at the crossing for the lowest
    undulation, a fold in the fat lobes for three half-twists)."""
    return m.min(0.5 * p["width"], 0.18 * p["size"])


def frame(m: MathBase, u: Value, p: dict) -> tuple[Point, Point]:
    t = 2.0 * m.pi * u
    size, narrow, lift = p["size"], p["size"] / p["stretch"], p["size"] * p["undulation"]
    centre = (size * m.sin(t), narrow * m.sin(2.0 * t), lift * m.cos(t))
    tangent = (size * m.cos(t), 2.0 * narrow * m.cos(2.0 * t), -lift * m.sin(t))
    side, up = level_frame(m, tangent)
    across = turned(m, side, up, m.pi * half_turns(p) * u)
    return centre, scale(across, half_width(m, p))


KIND = ribbon_kind(
    frame, half_twisted=True,
    name="moebius_rim",
    colour="rim",
    label="Möbius Rim",
    description="A single-sided ribbon along a figure-8 whose lobes cross at different "
                "heights, with an odd number of half-twists",
    params=(
        Param("size", 1.2, 0.1, 20.0, description="Half the length of the figure-8"),
        Param("stretch", 2.0, 1.5, 4.0, "NONE",
              description="Length of the figure-8 over its width"),
        Param("undulation", 0.4, 0.15, 1.0, "NONE",
              description="Rise and fall of the curve, relative to the size: the two "
                          "passes at the crossing are this far above and below the middle"),
        Param("width", 0.4, 0.01, 5.0, description="Width of the ribbon (capped where it "
                                                   "would run into itself)"),
        TWISTS,
        *resolution(32, 2),
    ),
    size=lambda m, p: p["size"],
    icon="MOD_SCREW",
)
