"""Dyck's disk (section 8) and its 4-stub variant (section 9): a flat
circular disk with round holes, a tubular stub rising from each hole, up or
down, that ends in a circle.

Construction: a square domain (a, b) in [-1, 1]² cut into blocks (margins,
holes, gaps between holes), every block ``segments`` quads a side, mapped to
the disk by the elliptic square-to-disk map; the open blocks form welded
patches (``holed_sheet``) and each stub starts on its hole's ring, the same
points. Ports: the disk's rim (port 1), then the open end of every stub.

Topology: the disk is χ = 1; cutting out the open interior of a hole block
(a disk, whose border circle stays) takes 1 off; a stub is an annulus
(χ = 0) glued along a circle (χ = 0). With h holes: χ = 1 - h and
b = 1 + h (rim and stub ends). A planar domain with tubes attached is
two-sided (s = 2), so genus = (2 - χ - b) / 2 = 0.
dyck_disk: h = 2, χ = -1, b = 3. dyck_disk4: h = 4, χ = -3, b = 5.
"""

from collections.abc import Callable

from .expr import MathBase, Point, Value
from .feature import Kind, Param, Patch, Port, Position, Side
from .holed_sheet import HoledSheet

#: the hole half-size and its distance from the centre, as fractions of the
#: disk radius, keep this much domain between holes and from the rim
GAP = 0.05
EDGE = 0.8
MIN_HOLE, MAX_HOLE = 0.05, 0.3


def hole_size(m: MathBase, p: dict) -> Value:
    """Half the side of a hole in the domain: the stub radius over the disk
    radius, bounded so holes and margins always fit."""
    return m.clamp(p["stub_radius"] / p["disk_radius"], MIN_HOLE, MAX_HOLE)


def hole_offset(m: MathBase, p: dict) -> Value:
    """Distance of a hole's centre from the disk axis (domain units)."""
    eta = hole_size(m, p)
    return m.clamp(0.5 * p["separation"] / p["disk_radius"], eta + GAP, EDGE - eta)


def two_holes(m: MathBase, p: dict) -> list[Value]:
    """Block edges across a line with two holes: margin, hole, gap, hole, margin."""
    eta, delta = hole_size(m, p), hole_offset(m, p)
    return [-1.0, -delta - eta, eta - delta, delta - eta, delta + eta, 1.0]


def one_hole(m: MathBase, p: dict) -> list[Value]:
    """Block edges across a line with one centred hole."""
    eta = hole_size(m, p)
    return [-1.0, -eta, eta, 1.0]


def disk_point(m: MathBase, a: Value, b: Value, p: dict) -> Point:
    """The elliptic map: the square's sides land on the circle, the axes stay
    straight, and the centre is left undistorted."""
    r = p["disk_radius"]
    return r * a * m.sqrt(1.0 - 0.5 * b * b), r * b * m.sqrt(1.0 - 0.5 * a * a), 0.0


def stub_position(sheet: HoledSheet, hole: tuple[int, int], up: bool) -> Position:
    """A stub on ``hole``: the ring at v = 0, a circle of the stub radius
    around the hole's centre at v = 1, the stub length above (or below) the
    disk. It blends from the ring into that circle fast at first, so it
    leaves the disk upright."""
    def position(m, u, v, p):
        t = 4.0 * u
        x, y, _ = sheet.hole_point(m, hole, t, p)
        cx, cy, _ = sheet.hole_center(m, hole, p)
        radius = hole_size(m, p) * p["disk_radius"]
        angle = sheet.ring_angle(m, t)
        w = v * (2.0 - v)
        height = p["stub_length"] * v
        return (m.mix(x, cx + radius * m.cos(angle), w), m.mix(y, cy + radius * m.sin(angle), w),
                height if up else -height)
    return position


def dyck_kind(name: str, label: str, description: str,
              lines: tuple[tuple[int, Callable[[MathBase, dict], list[Value]]], ...],
              stubs: dict[tuple[int, int], bool]) -> Kind:
    """A Dyck disk whose blocks are ``lines`` blocks a side across the disk
    (columns, rows: (count, edges formula)); ``stubs`` maps each hole block
    (column, row) to True for a stub going up, False for down."""
    (columns, column_edges), (rows, row_edges) = lines
    sheet = HoledSheet(columns, rows, frozenset(stubs), column_edges, row_edges, disk_point)
    patches = sheet.patches()
    ports = [Port("rim", sheet.rim())]
    for hole, up in stubs.items():
        ports.append(Port(f"stub_{len(ports)}_{'up' if up else 'down'}",
                          (Side(len(patches), "v1"),)))
        patches.append(Patch(counts=sheet.tube_counts("rings"),
                             position=stub_position(sheet, hole, up), weld=("u0", "u1", "v0"),
                             colour="tunnel"))
    return Kind(
        # the disk is drawn as a rim, its stubs as tunnels
        name=name, label=label, description=description, colour="rim",
        params=(
            Param("disk_radius", 1.2, 0.2, 20.0, description="Radius of the disk's rim"),
            Param("stub_radius", 0.3, 0.01, 6.0,
                  description=f"Radius of each stub's open end, at most {MAX_HOLE:g} "
                              "of the disk radius"),
            Param("stub_length", 0.6, 0.02, 20.0, description="How far each stub reaches out"),
            Param("separation", 1.0, 0.02, 40.0,
                  description="Distance between neighbouring stubs' axes, kept so that holes "
                              "never touch each other or the rim"),
            Param("segments", 2, 1, 16, "COUNT",
                  description="Quads along each side of a hole; a stub has four times as many "
                              "around"),
            Param("rings", 3, 1, 64, "COUNT", description="Quads along each stub"),
        ),
        patches=patches,
        ports=tuple(ports),
        size=lambda m, p: m.max(p["disk_radius"], p["stub_length"]),
        topology={"borders": 1 + len(stubs), "sides": 2, "euler": 1 - len(stubs)},
        icon="MESH_CIRCLE",
    )


DYCK_DISK = dyck_kind(
    "dyck_disk", "Dyck Disk",
    "A circular disk with two tubular stubs, one up and one down (Dyck's surface element)",
    ((5, two_holes), (3, one_hole)), {(1, 1): True, (3, 1): False})

DYCK_DISK4 = dyck_kind(
    "dyck_disk4", "Dyck Disk (4 Stubs)",
    "A circular disk with four tubular stubs in a square, two up and two down, "
    "alternating (a valence-4 Dyck element)",
    ((5, two_holes), (5, two_holes)),
    {(1, 1): True, (3, 1): False, (1, 3): False, (3, 3): True})
