"""Saddle (section 6): a rectangle of quads lifted to the height field
z = (k1 x² + k2 y²) / 2, so k1 and k2 are its principal curvatures at the
centre, set independently (opposite signs: a saddle; equal signs: a bowl).

Its four sides are the four open ends that glue to neighbouring saddles
(with k1 > 0 > k2 the ends across x rise, those across y fall). They make one
border loop, port "border", numbered from the corner (-x, -y) with
``nx = segments_x`` and ``ny = segments_y``:

    0 .. nx-1                  the y = -size_y/2 end, +x on
    nx .. nx+ny-1              the x = +size_x/2 end, +y on
    nx+ny .. 2nx+ny-1          the y = +size_y/2 end, -x on
    2nx+ny .. 2nx+2ny-1        the x = -size_x/2 end, -y on

Topology: one grid patch is a disk: χ = 1, one border, two-sided; genus 0.
"""

from .expr import MathBase, Point, Value
from .feature import Kind, Param, Patch, Port, Side


def position(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    x = (u - 0.5) * p["size_x"]
    y = (v - 0.5) * p["size_y"]
    return x, y, 0.5 * (p["curvature_1"] * x * x + p["curvature_2"] * y * y)


KIND = Kind(
    name="saddle",
    colour="connecting",
    label="Saddle",
    description="A saddle patch with its two principal curvatures set independently; "
                "its four sides are the ends to glue to neighbours",
    params=(
        Param("size_x", 2.0, 0.05, 20.0, description="Extent along x"),
        Param("size_y", 2.0, 0.05, 20.0, description="Extent along y"),
        Param("curvature_1", 1.0, -5.0, 5.0, "CURVATURE",
              description="Curvature along x at the centre, per Blender unit (1 / radius; "
                          "negative bends down)"),
        Param("curvature_2", -1.0, -5.0, 5.0, "CURVATURE",
              description="Curvature along y at the centre, per Blender unit (1 / radius; "
                          "negative bends down)"),
        Param("segments_x", 8, 1, 128, "COUNT", description="Quads along x"),
        Param("segments_y", 8, 1, 128, "COUNT", description="Quads along y"),
    ),
    patches=[Patch(counts=lambda p: (p["segments_x"], p["segments_y"]), position=position)],
    ports=(Port("border", (Side(0, "v0"), Side(0, "u1"), Side(0, "v1", True),
                           Side(0, "u0", True))),),
    size=lambda m, p: m.max(p["size_x"], p["size_y"]),
    topology={"borders": 1, "sides": 2, "euler": 1},
    icon="MESH_GRID",
)
