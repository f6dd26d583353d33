"""Wholly as a chain of eight round tunnels, every other one a partial toroid, the walls between them shared; orientable, genus 4, one border.

Section 6, Fig. 14: "a higher-level procedural model that comprises
circular tunnels as one of its basic primitives", "positioning eight
partial toroids into a flexible chain", where "the walls between adjacent
tunnels must be a single shared surface, rather than two almost coinciding
surfaces contributed by two adjacent toroids".

Construction, along x: a ``toroid_segment`` is a whole tube, closed round
its cross-section, so it holds both walls of its tunnel, and two
neighbouring ones would give the wall between them twice. Tunnels 1, 3, 5
and 7 are therefore ``toroid_segment`` features: short tubes along y, each
with its own radius, length, bend and tilt, the tube's inside the tunnel and
its round cross-section the tunnel's outline. Tunnels 2, 4 and 6 run along
z between two tubes: the tubes' facing sides are their walls, each shared
with the tube's own tunnel, and two arches of quads close them, from each
mouth of one tube to the same end's mouth of the other, laid on circles
round the tunnel's own axis so that it stays round too (an arch takes the
quarter of a mouth that faces the neighbour). Tunnel 8 is the last tube's
far side and one flap of quads wrapping round from the tube's +y mouth to
its -y one. Every tunnel is thus a partial toroid, four of them features
and four the connecting mesh that the paper made "in an interactive editing
session in NOME"; neighbouring tunnels alternate between y and z, as in
``wholly``.

Topology: the four tubes are annuli, χ = 0; each of the seven connecting
patches (six arches and the flap) is a disk glued along two arcs,
1 - 2 = -1: χ = -7. The tubes' eight mouths are eight border loops, and
every patch joins two different ones into one (the arches run the +y mouths
into one loop and the -y mouths into another, the flap joins those two):
b = 8 - 7 = 1. Two-sided: the side of a tube's wall facing away from its
axis faces the neighbouring tunnel's, so the tubes' insides and the
patches' outsides make one consistent side: genus (2 - χ - b)/s =
(2 + 7 - 1)/2 = 4, the paper's. No symmetry: every tube and every tunnel
is its own.
"""

import math

import numpy as np

from ..assembly.symmetry import rotation
from ..modeling import Sculpt
from .wholly import side

TITLE = "Wholly from partial toroids"
SECTION = 6
FIGURE = "14"
SYMMETRY = "C1"
EXPECT = {"borders": 1, "sides": 2, "euler": -7, "genus": 4}
#: "an orientable surface of genus 4 with a single border"
PAPER = {"genus": 4, "borders": 1, "sides": 2}
LEVELS = 3
VIEW = {"elevation": 28.0, "azimuth": -12.0}
#: from one tunnel's centre to the next, along x
SPACING = 1.0
#: quads around a tube; a quarter of them faces each neighbour
SEGMENTS = 8
#: quads across a connecting arch, from mouth to mouth, and round the end flap
ROWS = 6
FLAP_ROWS = 12
#: the four tubes (tunnels 1, 3, 5, 7): (radius, length, bend radius, tilt
#: about x°, about z°, shift y, z), in spacings
TUBES = ((0.5, 0.65, 2.0, 16, -12, 0.0, 0.1), (0.44, 0.6, -2.5, -12, 8, 0.18, -0.12),
         (0.53, 0.7, 2.2, 10, 14, -0.05, 0.05), (0.46, 0.62, -1.8, -18, -8, 0.15, 0.15))
#: how far tunnel 8's axis lies beyond the last tube's side, in spacings
LAST = 0.45


def tube(s, k, radius, length, bend, tilt_x, tilt_z, sy, sz):
    """Tunnel 2k + 1 (k from 0) as a toroid segment centred at x = 2k
    spacings, running along y and bending round an axis parallel to z at
    ``bend`` spacings on its +x side (negative: the -x side), tilted about
    x and then z."""
    major = abs(bend) * SPACING
    tilt = rotation((0, 0, 1), math.radians(tilt_z)) @ rotation((1, 0, 0), math.radians(tilt_x))
    # the kind's tube runs along +y at (R, 0, 0) about its own z axis; a ring
    # on the +x side is that one turned half round z
    frame = tilt if bend < 0 else tilt @ np.diag([-1.0, -1.0, 1.0])
    centre = np.array([2 * k * SPACING, sy * SPACING, sz * SPACING])
    matrix = np.eye(4)
    matrix[:3, :3] = frame
    matrix[:3, 3] = centre - frame @ np.array([major, 0.0, 0.0])
    obj = s.feature("toroid_segment", name=f"Toroid {2 * k + 1}", matrix=matrix,
                    major_radius=major, minor_radius=radius * SPACING,
                    sweep=length * SPACING / major, segments=SEGMENTS, rings=2)
    return obj, centre, tilt


def mouths(s, obj, frame):
    """A tube's two ports, the one at its +y end first."""
    ends = ("end_b", "end_a")
    return ends if s.port_points(obj, "end_b").mean(axis=0) @ frame[:, 1] > \
        s.port_points(obj, "end_a").mean(axis=0) @ frame[:, 1] else ends[::-1]


def quarter(s, obj, port, direction):
    """The slots and points of the quarter of a mouth facing ``direction``."""
    points = s.port_points(obj, port)
    slots = side(points, direction, SEGMENTS // 4 + 1)
    return slots, points[slots]


def around(point, centre, axis, zero):
    """``point``'s angle round ``axis`` (from ``zero``), its distance from the
    axis and its height along it, about ``centre``."""
    d = point - centre
    height = d @ axis
    flat = d - height * axis
    return math.atan2(flat @ np.cross(axis, zero), flat @ zero), np.linalg.norm(flat), height


def round_patch(s, a, b, centre, axis, through, rows):
    """Quads from the quarter ``a`` of one mouth to the quarter ``b`` of
    another (each (object, port, direction)), every column an arc round
    ``axis`` (through ``centre``) by way of the side ``through``, which lies
    between the two ends: angle, distance from the axis and height go
    evenly from one end to the other."""
    (oa, pa, da), (ob, pb, db) = a, b
    sa, xa = quarter(s, oa, pa, da)
    sb, xb = quarter(s, ob, pb, db)
    axis = axis / np.linalg.norm(axis)
    # the columns pair up by height along the axis
    if (np.diff(xa @ axis)[0] > 0) != (np.diff(xb @ axis)[0] > 0):
        sb, xb = sb[::-1], xb[::-1]
    zero = through - (through @ axis) * axis
    zero = zero / np.linalg.norm(zero)
    m = len(sa)
    points = [Sculpt.on_port(oa, pa, k) for k in sa]
    ends = [(around(p, centre, axis, zero), around(q, centre, axis, zero)) for p, q in zip(xa, xb)]
    side_dir = np.cross(axis, zero)
    for r in range(1, rows):
        v = r / rows
        for (ta, ra, ha), (tb, rb, hb) in ends:
            t = (1 - v) * ta + v * tb
            radius = (1 - v) * ra + v * rb
            height = (1 - v) * ha + v * hb
            points.append(tuple(centre + height * axis
                                + radius * (math.cos(t) * zero + math.sin(t) * side_dir)))
    points += [Sculpt.on_port(ob, pb, k) for k in sb]
    faces = [[r * m + i, r * m + i + 1, (r + 1) * m + i + 1, (r + 1) * m + i]
             for r in range(rows) for i in range(m - 1)]
    return s.patch(points, faces)


def build():
    s = Sculpt("Wholly Partial Toroids", levels=LEVELS, thickness_mm=1.6, mm_per_unit=15.0)
    tubes = [tube(s, k, *shape) for k, shape in enumerate(TUBES)]
    for (obj_a, centre_a, frame_a), (obj_b, centre_b, frame_b) in zip(tubes, tubes[1:]):
        # an even tunnel along z, between the two tubes' facing sides
        centre = 0.5 * (centre_a + centre_b)
        axis = frame_a[:, 2] + frame_b[:, 2]
        along = frame_a[:, 1] + frame_b[:, 1]
        for end_a, end_b, out in zip(mouths(s, obj_a, frame_a), mouths(s, obj_b, frame_b),
                                     (along, -along)):
            round_patch(s, (obj_a, end_a, frame_a[:, 0]), (obj_b, end_b, -frame_b[:, 0]),
                        centre, axis, out, ROWS)
    # tunnel 8: round the last tube's far side, from its +y mouth to its -y one
    obj, centre, frame = tubes[-1]
    radius = TUBES[-1][0] * SPACING
    far = centre + (radius + LAST * SPACING) * frame[:, 0]
    plus, minus = mouths(s, obj, frame)
    round_patch(s, (obj, plus, frame[:, 0]), (obj, minus, frame[:, 0]), far, frame[:, 2],
                frame[:, 0], FLAP_ROWS)
    return s.collection
