"""Tunnel chain (section 6, for *Wholly*): four side-by-side tunnels along
x, separated by three saddle walls, between two end sections. Each of the
five section planes can be stretched, turned and shifted on its own.

Construction: section k (k = 0..4) is a square of quads in the plane
x = x_k, a parallelogram after its stretch, turn and in-plane shift. Tunnel j
(between sections j-1 and j) is two arch patches joining the sections'
facing sides: odd tunnels join the top sides and the bottom sides (so the
passage runs along y), even tunnels the front and back sides (the passage
runs along z), as the saddle walls of Scherk's surfaces alternate. An arch
rises from a side's edge and comes down on the next section's like half an
ellipse, always within the slab between the two planes, and outwards of the
parallelogram blended between them; so no two faces of the control mesh
meet. An
inner section's four sides all carry arches, alternately on its two faces:
after smoothing it becomes a saddle. The end sections carry arches on two
sides only.

Sections turn within their planes, so the planes stay parallel and each
tunnel keeps to its own slab. The ranges (stretch, turn, shifts in
spacings, section side 0.3 to 2 spacings, at least two quads along an arch,
so it leaves a section's edge upright) keep the arches from leaning so far
that the smoothed surface folds into itself.

Topology: five sections and eight arches are thirteen disks (χ = 13); each
arch is glued to a section along each of its two ends, sixteen arcs (χ = 1
each), and where two arches meet at a section's corner, the corner point is
counted once more and taken off once more: χ = 13 - 16 = -3 = 1 - n for
n = 4 tunnels. The free border runs along the arches' open sides from
section to section, one chain per section corner (front-top FT, BT, BB, FB).
The first end (tunnel 1 joins top and bottom) links FB-FT and BT-BB across
its front and back sides; the last (tunnel 4 joins front and back) links
FT-BT and BB-FB across its top and bottom sides; so the four chains close
into a single border loop (an odd number of tunnels would give two).
Two-sided, as the space on one side of each wall continues into the
neighbouring tunnel: genus = (2 - χ - b) / 2 = (2 + 3 - 1) / 2 = 2. This is
Wholly's structure (eight tunnels: χ = -7, one border, genus 4) with four
tunnels. The count is fixed rather than a COUNT parameter because χ, and
by its parity b, depend on it, and a kind declares one topology.

The single port, "border", is that loop, started at section 0's front-top
corner: along the FT chain to the last section, over its top side, back
along BT, down section 0's back side, along BB, over the last section's
bottom side, back along FB and up section 0's front side.
"""

from .expr import MathBase, Value
from .feature import Kind, Param, Patch, Port, Position, Side

TUNNELS = 4
SECTIONS = TUNNELS + 1
#: a section's shift along the chain, as a fraction of the spacing, stays
#: within this, so the planes keep their order with room between them
SHIFT_X = 0.2
#: and its shifts in its plane, so the arches never lean over too far
SHIFT = 0.25
#: a section's side stays within these many spacings
SIZE = (0.3, 2.0)
ALL_SIDES = ("u0", "u1", "v0", "v1")


def _name(k, what):
    return f"section_{k + 1}_{what}"


def section(m: MathBase, p: dict, k: int) -> tuple[Value, Value, Value, Value, Value, Value]:
    """Section k's plane x and its frame in (y, z): the centre, the turn
    angle and the half-extents across (width) and up (height)."""
    x = p["spacing"] * (k + p[_name(k, "shift_x")])
    half = 0.5 * m.clamp(p["section_size"], SIZE[0] * p["spacing"], SIZE[1] * p["spacing"])
    return (x, p["spacing"] * p[_name(k, "shift_y")], p["spacing"] * p[_name(k, "shift_z")],
            p[_name(k, "angle")],
            half * p[_name(k, "width")], half * p[_name(k, "height")])


def in_section(m: MathBase, frame: tuple[Value, Value, Value, Value, Value, Value], s1: Value,
               s2: Value) -> tuple[Value, Value]:
    """(y, z) of the local point (s1, s2) in [-1, 1]² of a section frame."""
    _, cy, cz, a, wy, wz = frame
    c, s = m.cos(a), m.sin(a)
    return cy + s1 * wy * c - s2 * wz * s, cz + s1 * wy * s + s2 * wz * c


def center_position(k: int) -> Position:
    def position(m, u, v, p):
        frame = section(m, p, k)
        y, z = in_section(m, frame, 2.0 * u - 1.0, 2.0 * v - 1.0)
        return frame[0], y, z
    return position


def arch_position(j: int, sign: int) -> Position:
    """An arch of tunnel j (1..TUNNELS) from section j-1 (v = 0) to section
    j (v = 1) on the sections' top (sign 1) or bottom (-1) sides for odd j,
    front or back sides for even j; u runs along the side."""
    def position(m, u, v, p):
        a, b = section(m, p, j - 1), section(m, p, j)
        t = 2.0 * u - 1.0
        s1, s2 = (t, float(sign)) if j % 2 else (float(sign), t)
        blend = 0.5 - 0.5 * m.cos(m.pi * v)
        ya, za = in_section(m, a, s1, s2)
        yb, zb = in_section(m, b, s1, s2)
        gap = b[0] - a[0]
        bulge = sign * p["arch"] * 0.5 * gap * m.sin(m.pi * v)
        # outwards: the blended turn of the sections' up (odd) or across (even) direction
        turn = m.mix(a[3], b[3], blend)
        oy, oz = (-m.sin(turn), m.cos(turn)) if j % 2 else (m.cos(turn), m.sin(turn))
        return (a[0] + gap * blend, m.mix(ya, yb, blend) + bulge * oy,
                m.mix(za, zb, blend) + bulge * oz)
    return position


def arch_index(j: int, sign: int) -> int:
    return SECTIONS + 2 * (j - 1) + (0 if sign > 0 else 1)


def corner_side(j: int, c1: int, c2: int) -> Side:
    """The open side of tunnel j's arch that runs from corner (c1, c2) of
    section j-1 to the same corner of section j (walked forwards)."""
    if j % 2:
        return Side(arch_index(j, c2), "u1" if c1 > 0 else "u0")
    return Side(arch_index(j, c1), "u1" if c2 > 0 else "u0")


def chain(c1: int, c2: int, forwards: bool) -> tuple[Side, ...]:
    tunnels = range(1, TUNNELS + 1) if forwards else range(TUNNELS, 0, -1)
    return tuple(Side(s.patch, s.side, not forwards) for s in
                 (corner_side(j, c1, c2) for j in tunnels))


def border() -> tuple[Side, ...]:
    """The one border loop (for an even number of tunnels), as derived above."""
    assert TUNNELS % 2 == 0
    last = SECTIONS - 1
    return (chain(1, 1, True) + (Side(last, "v1", True),) + chain(-1, 1, False)
            + (Side(0, "u0", True),) + chain(-1, -1, True) + (Side(last, "v0"),)
            + chain(1, -1, False) + (Side(0, "u1"),))


def section_params(k: int) -> tuple[Param, ...]:
    n = k + 1
    return (
        Param(_name(k, "width"), 1.0, 0.5, 2.0, "NONE",
              description=f"Stretch of section {n} across the chain"),
        Param(_name(k, "height"), 1.0, 0.5, 2.0, "NONE",
              description=f"Stretch of section {n} upwards"),
        Param(_name(k, "angle"), 0.0, -0.4, 0.4, "ANGLE",
              description=f"Turn of section {n} in its plane"),
        Param(_name(k, "shift_x"), 0.0, -SHIFT_X, SHIFT_X, "NONE",
              description=f"Shift of section {n} along the chain, in spacings"),
        Param(_name(k, "shift_y"), 0.0, -SHIFT, SHIFT, "NONE",
              description=f"Shift of section {n} across the chain, in spacings"),
        Param(_name(k, "shift_z"), 0.0, -SHIFT, SHIFT, "NONE",
              description=f"Shift of section {n} upwards, in spacings"),
    )


def _center(k):
    return Patch(counts=lambda p: (p["segments"], p["segments"]), position=center_position(k),
                 weld=ALL_SIDES)


def _arch(j, sign):
    return Patch(counts=lambda p: (p["segments"], p["rings"]), position=arch_position(j, sign),
                 weld=("v0", "v1"))


KIND = Kind(
    name="tunnel_chain",
    colour="tunnel",
    label="Tunnel Chain",
    description="Four side-by-side tunnels separated by saddle walls, each section plane "
                "stretched, turned and shifted on its own (after Wholly)",
    params=(
        Param("spacing", 1.0, 0.2, 10.0, description="Distance between neighbouring sections"),
        Param("section_size", 0.6, 0.05, 20.0,
              description=f"Side of an unstretched section, from {SIZE[0]:g} to {SIZE[1]:g} "
                          "spacings"),
        Param("arch", 0.5, 0.2, 1.5, "NONE",
              description="How far the arches bulge out, in half the distance they span"),
    ) + sum((section_params(k) for k in range(SECTIONS)), ()) + (
        Param("segments", 2, 1, 16, "COUNT", description="Quads along a section's side"),
        Param("rings", 4, 2, 64, "COUNT", description="Quads along each arch"),
    ),
    patches=[_center(k) for k in range(SECTIONS)]
    + [_arch(j, sign) for j in range(1, TUNNELS + 1) for sign in (1, -1)],
    ports=(Port("border", border()),),
    size=lambda m, p: TUNNELS * p["spacing"],
    # the walls between tunnels are thin next to the chain's length
    test_wall=1 / 40,
    topology={"borders": 1, "sides": 2, "euler": 1 - TUNNELS},
    icon="MOD_ARRAY",
)
