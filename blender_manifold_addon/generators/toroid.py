"""Toroidal kinds, on a torus about the z axis: a point at angle ``phi``
along the ring (from +x) and ``a`` around the tube (0 on the outer equator).

* ``toroid_segment``: a partial torus, the tube swept through less than a
  full turn: the paper's partial toroids modelling *Wholly* (Fig. 14), every
  other tunnel of ``wholly_partial_toroids``, since a whole tube holds both
  walls of its tunnel and neighbours must share theirs. One grid closed
  around the tube (u0 welded to u1) is an annulus: two borders (the tube's
  end loops), two-sided, χ = 0, genus 0.
* ``toroid_end``: the end module of *Wholly*, a whole torus with one opening
  on its outer side where the next saddle attaches. The torus minus a
  rectangle (in phi and a) around the outer equator, as three grids:

      front  a in the opening's height, phi along the rest of the ring
      back   a around the rest of the tube, phi along the rest of the ring
      bridge a around the rest of the tube, phi across the opening

  front and back share their two long borders, back and bridge their two
  short ones; the opening's border is front's two ends and bridge's two long
  sides. A torus (χ = 0) minus one disk: χ = −1, one border, two-sided,
  genus (2 − χ − b) / s = 1.
"""

import math

from .expr import MathBase, Point, Value
from .feature import Kind, Param, Patch, Port, Side, tube_kind

#: the minor radius is held below this fraction of the major one, so the
#: tube never reaches the axis and the hole in the middle stays open
MINOR_LIMIT = 0.8

TURN = 2.0 * math.pi


def minor_radius(m: MathBase, p: dict) -> Value:
    return m.min(p["minor_radius"], MINOR_LIMIT * p["major_radius"])


def torus_point(m: MathBase, p: dict, a: Value, phi: Value) -> Point:
    r = minor_radius(m, p)
    ring = p["major_radius"] + r * m.cos(a)
    return ring * m.cos(phi), ring * m.sin(phi), r * m.sin(a)


def torus_params() -> tuple[Param, Param]:
    return (
        Param("major_radius", 1.0, 0.05, 20.0, description="Radius of the tube's centre circle"),
        Param("minor_radius", 0.4, 0.02, 16.0,
              description=f"Radius of the tube (at most {MINOR_LIMIT} × the major radius)"),
    )


def torus_size(m: MathBase, p: dict) -> Value:
    return p["major_radius"] + minor_radius(m, p)


def segment_position(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    # centred on +x, so the gap between the two ends faces −x
    return torus_point(m, p, TURN * u, p["sweep"] * (v - 0.5))


SEGMENT = tube_kind(
    segment_position,
    name="toroid_segment",
    colour="tunnel",
    label="Toroid Segment",
    description="A partial torus: a circular tube swept through part of a turn",
    params=torus_params() + (
        Param("sweep", math.radians(270.0), math.radians(10.0), math.radians(330.0), "ANGLE",
              description="How far the tube runs around the ring (its ends stay apart)"),
        Param("segments", 8, 3, 128, "COUNT", description="Quads around the tube"),
        Param("rings", 14, 1, 256, "COUNT", description="Quads along the sweep"),
    ),
    size=torus_size,
    icon="MESH_TORUS",
)


# Spans of the three grids of the end module; w and h are the opening's
# width (along the ring) and height (around the tube), centred on a = phi = 0.

def in_opening_height(p: dict, u: Value) -> Value:
    return p["opening_height"] * (u - 0.5)


def around_rest_of_tube(m: MathBase, p: dict, u: Value) -> Value:
    h = p["opening_height"]
    return m.mix(0.5 * h, TURN - 0.5 * h, u)


def along_rest_of_ring(m: MathBase, p: dict, v: Value) -> Value:
    w = p["opening_width"]
    return m.mix(0.5 * w, TURN - 0.5 * w, v)


def across_opening(p: dict, v: Value) -> Value:
    return p["opening_width"] * (v - 0.5)


def front(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    return torus_point(m, p, in_opening_height(p, u), along_rest_of_ring(m, p, v))


def back(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    return torus_point(m, p, around_rest_of_tube(m, p, u), along_rest_of_ring(m, p, v))


def bridge(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    return torus_point(m, p, around_rest_of_tube(m, p, u), across_opening(p, v))


END = Kind(
    name="toroid_end",
    colour="tunnel",
    label="Toroid End",
    description="A whole torus with one opening on its outer side, to end a chain of tunnels",
    params=torus_params() + (
        Param("opening_width", math.radians(40.0), math.radians(10.0), math.radians(150.0),
              "ANGLE", description="Width of the opening, as an angle along the ring"),
        Param("opening_height", math.radians(90.0), math.radians(20.0), math.radians(240.0),
              "ANGLE", description="Height of the opening, as an angle around the tube"),
        Param("segments", 16, 3, 128, "COUNT",
              description="Quads along the ring, beside the opening"),
        Param("tube_segments", 6, 2, 64, "COUNT",
              description="Quads around the tube, beside the opening"),
        Param("opening_segments", 2, 1, 32, "COUNT",
              description="Quads across the opening, both ways"),
    ),
    patches=[
        Patch(counts=lambda p: (p["opening_segments"], p["segments"]), position=front,
              weld=("u0", "u1")),
        Patch(counts=lambda p: (p["tube_segments"], p["segments"]), position=back,
              weld=("u0", "u1", "v0", "v1")),
        Patch(counts=lambda p: (p["tube_segments"], p["opening_segments"]), position=bridge,
              weld=("v0", "v1")),
    ],
    # around the opening: front's start, bridge's near side backwards, front's
    # end backwards, bridge's far side
    ports=(Port("opening", (Side(0, "v0"), Side(2, "u0", True), Side(0, "v1", True),
                            Side(2, "u1"))),),
    size=torus_size,
    topology={"borders": 1, "sides": 2, "euler": -1},
    icon="MESH_TORUS",
)
