"""Funnel: a surface of revolution flaring from one radius to another, open at
both ends (two border loops, an annulus: χ = 0, two-sided)."""

from .expr import MathBase, Point, Value
from .feature import Param, tube_kind


def position(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    # flare < 1 bulges out early, > 1 stays narrow and opens like a trumpet
    r = m.mix(p["bottom_radius"], p["top_radius"], v ** p["flare"])
    a = 2.0 * m.pi * u
    return r * m.cos(a), r * m.sin(a), p["height"] * v


KIND = tube_kind(
    position, ends=("bottom", "top"),
    name="funnel",
    colour="funnel",
    label="Funnel",
    description="A funnel between two circular border loops, with a flaring profile",
    params=(
        Param("bottom_radius", 0.5, 0.05, 20.0, description="Radius of the lower border loop"),
        Param("top_radius", 1.5, 0.05, 20.0, description="Radius of the upper border loop"),
        Param("height", 1.5, 0.05, 20.0, description="Distance between the two loops"),
        Param("flare", 2.0, 0.2, 5.0, "NONE",
              description="Profile exponent: 1 is a cone, above 1 a trumpet, below 1 a bowl"),
        Param("segments", 16, 3, 128, "COUNT", description="Quads around"),
        Param("rings", 4, 1, 64, "COUNT", description="Quads from bottom to top"),
    ),
    size=lambda m, p: m.max(m.max(p["bottom_radius"], p["top_radius"]), p["height"]),
    icon="MESH_CONE",
)
