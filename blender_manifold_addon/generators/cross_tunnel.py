"""Cross-tunnel (section 5, as in *Whole* and *The Lighthouse*): two
hyperboloid tunnels stacked and crossed at right angles, an upper one along x
and a lower one along y, whose flared ends merge into one common collar.

Construction: the collar is an open vertical tube of blocks (``holed_sheet``,
wrapping around), eight columns of 45° and five rows: a margin, the lower
tunnel's row, a middle row, the upper tunnel's row, a margin. The upper row
is open at +x and -x, the lower row at +y and -y. Each tunnel is one tube
patch from one of its holes' rings, through a circular waist on the z axis,
to the mirror image of that ring, which is the opposite hole's ring; so both
its ends weld to the collar. Ports: the collar's bottom rim, then its top rim.

The tunnels never meet: each stays within its own hole's height
(separation ± hole half-height), and the holes keep a middle row between
them. Nor do they leave the collar: they run inwards from its wall.

Topology: the collar is an annulus (χ = 0); four holes, each taking away an
open disk, make χ = -4; the two tunnels are annuli (χ = 0) glued along four
circles (χ = 0): χ = -4. Borders: the collar's two rims, b = 2. Each tunnel
leads from the outside back to the outside, so one side stays one side:
s = 2, and genus = (2 - χ - b) / 2 = 2, a handle per tunnel.
"""

from .expr import MathBase, Point, Value
from .feature import Kind, Param, Patch, Port, Position
from .holed_sheet import HoledSheet

COLUMNS = 8
#: hole blocks: the upper tunnel's at 0° and 180°, the lower tunnel's at 90° and 270°
UPPER, LOWER = ((0, 3), (4, 3)), ((2, 1), (6, 1))
#: the middle row keeps at least this fraction of the separation
MIDDLE = 0.3


def separation(m: MathBase, p: dict) -> Value:
    """Height between the tunnels' axes, bounded by the collar radius."""
    r = p["collar_radius"]
    return m.clamp(p["separation"], 0.6 * r, 2.0 * r)


def hole_half_height(m: MathBase, p: dict) -> Value:
    """As high as a hole is wide, leaving a middle row between the holes."""
    return m.min(0.5 * (1.0 - MIDDLE) * separation(m, p), p["collar_radius"] * m.pi / COLUMNS)


def column_edges(m: MathBase, p: dict) -> list[Value]:
    """Eight 45° columns, the first centred on +x."""
    return [m.pi * (2 * n - 1) / COLUMNS for n in range(COLUMNS + 1)]


def collar_top(m: MathBase, p: dict) -> Value:
    """Height of the top rim over the middle (the bottom rim is as low)."""
    return 0.5 * separation(m, p) + hole_half_height(m, p) + p["collar_margin"]


def row_edges(m: MathBase, p: dict) -> list[Value]:
    half, beta, top = 0.5 * separation(m, p), hole_half_height(m, p), collar_top(m, p)
    return [-top, -half - beta, beta - half, half - beta, half + beta, top]


def collar_point(m: MathBase, a: Value, b: Value, p: dict) -> Point:
    """On the collar, whose radius grows (or shrinks) towards both rims by
    the flare; symmetric in x and y, so each hole mirrors onto its twin."""
    h = b / collar_top(m, p)
    r = p["collar_radius"] * (1.0 + p["flare"] * h * h)
    return r * m.cos(a), r * m.sin(a), b


SHEET = HoledSheet(COLUMNS, 5, frozenset(UPPER + LOWER), column_edges, row_edges, collar_point,
                   periodic=True)


def tunnel_position(hole: tuple[int, int], axis: tuple[float, float], radius: str
                    ) -> Position:
    """A tunnel from ``hole``'s ring (v = 0) along -``axis`` (a horizontal
    unit vector) to the ring's mirror image (v = 1). Across the tunnel the
    ring blends into a waist circle of ``radius`` by s², s running 1 .. -1
    along it, so the tube flares like a hyperboloid."""
    ax, ay = axis
    # the ring runs first along the collar's a (the direction axis turned +90°), then up
    e1 = (-ay, ax)

    def position(m, u, v, p):
        t = 4.0 * u
        x, y, z = SHEET.hole_point(m, hole, t, p)
        _, _, zc = SHEET.hole_center(m, hole, p)
        along = x * ax + y * ay
        tx, ty, tz = x - along * ax, y - along * ay, z - zc
        rho = waist(m, p, radius)
        angle = SHEET.ring_angle(m, t)
        c, h = rho * m.cos(angle), rho * m.sin(angle)
        s = 1.0 - 2.0 * v
        w = s * s
        return (s * along * ax + m.mix(c * e1[0], tx, w),
                s * along * ay + m.mix(c * e1[1], ty, w),
                zc + m.mix(h, tz, w))
    return position


def waist(m: MathBase, p: dict, radius: str) -> Value:
    """A tunnel's waist radius, within its hole."""
    beta = hole_half_height(m, p)
    return m.clamp(p[radius], 0.2 * beta, 0.9 * beta)


def _tunnel(hole, axis, radius):
    return Patch(counts=SHEET.tube_counts("rings"), position=tunnel_position(hole, axis, radius),
                 weld=("u0", "u1", "v0", "v1"))


_bottom, _top = SHEET.end_rows()

KIND = Kind(
    name="cross_tunnel",
    colour="tunnel",
    label="Cross Tunnel",
    description="Two tunnels crossed at right angles one above the other, their flared ends "
                "merged into one collar",
    params=(
        Param("collar_radius", 1.0, 0.2, 20.0, description="Radius of the collar around both "
                                                           "tunnels; the tunnels are this long"),
        Param("separation", 0.9, 0.05, 40.0,
              description="Height between the tunnels' axes, from 0.6 to 2 collar radii"),
        Param("upper_radius", 0.22, 0.01, 10.0,
              description="Waist radius of the upper tunnel (along x), at most 0.9 of its "
                          "hole's half-height"),
        Param("lower_radius", 0.22, 0.01, 10.0,
              description="Waist radius of the lower tunnel (along y), at most 0.9 of its "
                          "hole's half-height"),
        Param("collar_margin", 0.4, 0.02, 20.0,
              description="Height of the collar above the upper and below the lower tunnel"),
        Param("flare", 0.3, -0.4, 1.5, "NONE",
              description="How much wider the rims are than the collar's middle "
                          "(negative: narrower, a bulb)"),
        Param("segments", 2, 1, 16, "COUNT",
              description="Quads along each side of a hole; the collar has eight times as many "
                          "around, a tunnel four times"),
        Param("rings", 6, 1, 64, "COUNT", description="Quads along each tunnel"),
    ),
    patches=SHEET.patches() + [_tunnel(UPPER[0], (1.0, 0.0), "upper_radius"),
                               _tunnel(LOWER[0], (0.0, 1.0), "lower_radius")],
    ports=(Port("bottom", _bottom), Port("top", _top)),
    size=lambda m, p: m.max(p["collar_radius"], collar_top(m, p)),
    topology={"borders": 2, "sides": 2, "euler": -4},
    icon="MESH_CYLINDER",
)
