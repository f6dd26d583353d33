"""Branching tunnel (section 10: "tunnels may split into two or more
branches and then recombine"): a trunk that splits into two branches, a tube
with three ports, Y-shaped.

Construction: the junction is a domed cap, a square domain (a, b) in
[-1, 1]² cut into blocks (``holed_sheet``): five columns (margin, hole, gap,
hole, margin) by three rows (margin, hole, margin), mapped to a disk of the
junction radius by the elliptic square-to-disk map and lifted to the dome
z = dome · R (1 - ρ²), ρ the distance from the axis over R. So its rim is a
circle of radius R at z = 0. The trunk is one tube from that rim (its first
row is the rim, walked with the sheet's own formulas) down to a circle of
the trunk radius; each branch is one tube from a hole's ring to a circle of
its radius, its axis tilted outwards (away from the other branch) by its
angle.

The branches cannot meet: every point of a branch is a blend of a point of
its hole's ring and a point of its end circle, and both lie strictly on the
branch's side of the plane x = 0: the hole blocks keep a gap column between
them, and an end circle's radius is held so that its inner edge stays beyond
that gap. Nor does an end circle come down onto the cap: a branch is at
least 0.4 junction radii long, which lifts the circle's inner half above the
cap's top (at most 0.8 · 0.46² R above a hole's centre, for any angle up to
0.9 rad), and the radius is held so that its outer half stays above the
hole's centre, where the cap is lower.

Topology: the cap is a disk (χ = 1) less two open disks (the holes, whose
rings stay): χ = -1; each tube is an annulus (χ = 0) glued along a circle
(χ = 0): χ = -1, a sphere with three holes (a pair of pants). Borders: the
trunk's end and the two branch ends, b = 3; two-sided (a planar domain with
tubes attached), genus (2 - χ - b) / 2 = 0.
"""

from .expr import MathBase, Point, Value
from .feature import Kind, Param, Patch, Port, Position, Side
from .holed_sheet import HoledSheet

#: hole half-size and distance of its centre from the axis, in the domain:
#: the gap column between the holes and the margins stay at least 0.12 wide
HOLE, OFFSET = 0.4, 0.46
#: an end circle keeps this fraction of the room its bounds allow
ROOM = 0.9
BRANCHES = (("branch_a", (1, 1), -1.0), ("branch_b", (3, 1), 1.0))


def column_edges(m: MathBase, p: dict) -> list[Value]:
    return [-1.0, -OFFSET - HOLE, HOLE - OFFSET, OFFSET - HOLE, OFFSET + HOLE, 1.0]


def row_edges(m: MathBase, p: dict) -> list[Value]:
    return [-1.0, -HOLE, HOLE, 1.0]


def cap_point(m: MathBase, a: Value, b: Value, p: dict) -> Point:
    """The elliptic map (the square's sides land on the circle), lifted to the dome."""
    x, y = a * m.sqrt(1.0 - 0.5 * b * b), b * m.sqrt(1.0 - 0.5 * a * a)
    r = p["junction_radius"]
    return r * x, r * y, p["dome"] * r * (1.0 - x * x - y * y)


SHEET = HoledSheet(5, 3, frozenset(hole for _, hole, _ in BRANCHES), column_edges, row_edges,
                   cap_point)
RIM_BLOCKS = 2 * (SHEET.columns + SHEET.rows)


def trunk_position(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    """From the cap's rim (v = 0) down to a circle of the trunk radius, the
    radius blended by v² so the trunk leaves the rim straight down."""
    x, y, z = SHEET.rim_point(m, RIM_BLOCKS * u, p)
    scale = m.mix(1.0, p["trunk_radius"] / p["junction_radius"], v * v)
    return x * scale, y * scale, z - p["trunk_length"] * v


def branch_length(m: MathBase, p: dict, name: str) -> Value:
    """A branch's length, at least the hole's half-size in the domain times
    the junction radius, so an end circle clears the cap."""
    return m.max(p[f"{name}_length"], HOLE * p["junction_radius"])


def branch_radius(m: MathBase, p: dict, name: str) -> Value:
    """A branch end's radius, held so that its circle's inner edge stays
    beyond the gap between the holes (so on the branch's side of x = 0) and
    its lowest point above its hole's centre."""
    s, c = m.sin(p[f"{name}_angle"]), m.cos(p[f"{name}_angle"])
    length = branch_length(m, p, name)
    inner = (HOLE * p["junction_radius"] + length * s) / c
    below = length * c / m.max(s, 1e-3)
    return m.min(p[f"{name}_radius"], ROOM * m.min(inner, below))


def branch_position(name: str, hole: tuple[int, int], sign: float) -> Position:
    """A branch from ``hole``'s ring (v = 0) to its end circle (v = 1), the
    circle's axis tilted by the branch angle towards ``sign`` x. The ring
    blends into the circle fast at first, so the branch leaves the cap upright."""
    def position(m, u, v, p):
        t = 4.0 * u
        x, y, z = SHEET.hole_point(m, hole, t, p)
        hx, hy, hz = SHEET.hole_center(m, hole, p)
        s, c = m.sin(p[f"{name}_angle"]), m.cos(p[f"{name}_angle"])
        length, radius = branch_length(m, p, name), branch_radius(m, p, name)
        angle = SHEET.ring_angle(m, t)
        # across the circle: (c, 0, -sign s) (square to its axis) and y
        across, up = radius * m.cos(angle), radius * m.sin(angle)
        ex = hx + sign * length * s + across * c
        ey = hy + up
        ez = hz + length * c - sign * across * s
        w = v * (2.0 - v)
        return m.mix(x, ex, w), m.mix(y, ey, w), m.mix(z, ez, w)
    return position


def branch_params(name: str, label: str) -> tuple[Param, Param, Param]:
    return (
        Param(f"{name}_radius", 0.6, 0.05, 20.0,
              description=f"Radius of the end loop of {label}, held so the branches never meet"),
        Param(f"{name}_length", 1.2, 0.05, 20.0,
              description=f"How far {label} reaches from the junction, at least {HOLE:g} "
                          "junction radii"),
        Param(f"{name}_angle", 0.5, 0.0, 0.9, "ANGLE",
              description=f"Tilt of {label} away from the other branch"),
    )


_patches = SHEET.patches()
_ports = [Port("trunk", (Side(len(_patches), "v1"),))]
_patches.append(Patch(counts=lambda p: (RIM_BLOCKS * p["segments"], p["rings"]),
                      position=trunk_position, weld=("u0", "u1", "v0")))
for _name, _hole, _sign in BRANCHES:
    _ports.append(Port(_name, (Side(len(_patches), "v1"),)))
    _patches.append(Patch(counts=SHEET.tube_counts("rings"),
                          position=branch_position(_name, _hole, _sign),
                          weld=("u0", "u1", "v0")))

KIND = Kind(
    name="branching_tunnel",
    colour="tunnel",
    label="Branching Tunnel",
    description="A tunnel that splits into two branches: a trunk and two tilted branches "
                "from one domed junction, three border loops",
    params=(
        Param("junction_radius", 1.0, 0.2, 20.0,
              description="Radius where the trunk meets the junction"),
        Param("dome", 0.5, 0.0, 0.8, "NONE",
              description="Height of the junction's cap over the junction radius"),
        Param("trunk_radius", 1.2, 0.05, 20.0, description="Radius of the trunk's end loop"),
        Param("trunk_length", 1.2, 0.05, 20.0,
              description="How far the trunk reaches below the junction"),
    ) + branch_params("branch_a", "branch A (at -x)") \
      + branch_params("branch_b", "branch B (at +x)") + (
        Param("segments", 2, 1, 16, "COUNT",
              description="Quads along each side of a branch's hole; a branch has four times "
                          "as many around, the trunk sixteen times"),
        Param("rings", 4, 1, 64, "COUNT", description="Quads along the trunk and each branch"),
    ),
    patches=_patches,
    ports=tuple(_ports),
    size=lambda m, p: m.max(m.max(p["junction_radius"], p["trunk_radius"]),
                            m.max(p["trunk_length"],
                                  m.max(p["branch_a_length"], p["branch_b_length"]))),
    topology={"borders": 3, "sides": 2, "euler": -1},
    icon="MESH_CYLINDER",
)
