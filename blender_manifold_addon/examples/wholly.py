"""Hild's Wholly: eight side-by-side tunnels between seven saddle walls; orientable, genus 4, one border.

Section 6, Figs. 12–15: "an orientable surface of genus 4 with a single
border … a chain of eight side-by-side tunnels separated by seven saddle
surfaces", modelled on nine cross-sectional planes (seven walls and the two
ends), each stretched, turned and shifted on its own, so that no two tunnels
are alike.

Construction, along x: a ``tunnel_chain`` gives sections 1–5 and tunnels
1–4. Sections 6–9 are ``saddle`` features (Fig. 15a), each in its own plane
across the chain, stretched, turned in its plane and shifted, bending the
opposite way to its neighbour. Tunnels 5–8 are each two arches of quads
bulging outwards, like the chain's own, between facing sides of
neighbouring sections; as in the chain they alternate: odd tunnels join
the top and bottom sides, even ones the front and back sides.

Topology: the chain of four tunnels is χ = -3 with one border (its
docstring). Each further tunnel adds a section (a disk, χ = 1) and two
arches, each a disk glued along two arcs (one on each section): 1 - 2 = -1
apiece, so -1 per tunnel and χ = -3 - 4 = -7 = 1 - 8. The free border
runs along the arches' open sides, one chain per section corner; the first
end (tunnel 1 joins top and bottom) links them across section 1's front and
back sides, the last (tunnel 8 joins front and back) across section 9's top
and bottom sides, which closes them into one loop, as for the chain of four
(an even number of tunnels): b = 1. Two-sided, as every wall's two sides
continue into neighbouring tunnels: s = 2, genus (2 - χ - b)/s =
(2 + 7 - 1)/2 = 4, the paper's.

This is the model of Fig. 13: nine sections, every tunnel an arched one
(Fig. 12b's 72-vertex model of the same topology is ``wholly_topology``). The paper's later refinements are ``saddle_chain`` (Fig. 15b)
and ``wholly_toroid_ends`` (Fig. 15c), where a whole toroid at each end,
a handle more than the end section it replaces, and five saddles make the
same eight passages in a row. Fig. 14's chain of partial toroids is
``wholly_partial_toroids``.
"""

import math

import numpy as np

from ..modeling import Sculpt

TITLE = "Wholly"
SECTION = 6
FIGURE = "13"
SYMMETRY = "C1"
EXPECT = {"borders": 1, "sides": 2, "euler": -7, "genus": 4}
#: "an orientable surface of genus 4 with a single border"
PAPER = {"genus": 4, "borders": 1, "sides": 2}
LEVELS = 3
VIEW = {"elevation": 35.0, "azimuth": -20.0}
SPACING = 1.0
SECTION_SIZE = 1.0
SEGMENTS = 3
ROWS = 4
#: how far an arch bulges out, in half the gap it spans (the chain's "arch")
ARCH = 0.8
#: the nine sections: (width, height, angle°, shift x, y, z in spacings);
#: the first five are the tunnel chain's, the rest saddles
SECTIONS = ((1.1, 1.6, 14, 0.0, 0.0, 0.15), (0.8, 1.2, -10, 0.15, 0.2, 0.0),
            (1.5, 0.9, 18, -0.1, -0.1, 0.2), (0.9, 1.5, -8, 0.15, 0.1, -0.15),
            (1.3, 1.0, 10, 0.0, -0.2, 0.05), (0.8, 1.3, -16, 0.1, 0.1, -0.2),
            (1.4, 0.9, 6, -0.1, -0.1, 0.2), (1.0, 1.6, -12, 0.1, 0.2, 0.0),
            (1.5, 1.2, 16, 0.0, -0.1, -0.15))
CHAIN = 5
#: the saddles' principal curvatures, opposite for neighbours
BEND = 0.6


def side(points, direction, count):
    """The slots of the run of ``count`` port vertices lying furthest along
    ``direction`` (one side of a section)."""
    n = len(points)
    score = points @ np.asarray(direction, dtype=np.float64)
    best = max(range(n), key=lambda k: sum(score[(k + i) % n] for i in range(count)))
    return [(best + i) % n for i in range(count)]


def rise(v):
    """How far along and how far out an arch is at v in [0, 1], like the
    chain's arches: half an ellipse, leaving and landing upright."""
    return 0.5 - 0.5 * math.cos(math.pi * v), math.sin(math.pi * v)


def hermite(v, start, leave, end, arrive):
    """The cubic from ``start`` (leaving along ``leave``) to ``end``
    (arriving along ``arrive``), at v in [0, 1]."""
    h00, h10 = 2 * v**3 - 3 * v**2 + 1, v**3 - 2 * v**2 + v
    h01, h11 = -2 * v**3 + 3 * v**2, v**3 - v**2
    return h00 * start + h10 * leave + h01 * end + h11 * arrive


def arch(s, a, b, outward, leave=None):
    """An arch of quads from side ``a`` to side ``b`` (each (object, port,
    direction): the side furthest that way), bulging along ``outward`` by
    ``ARCH`` times half the gap. With ``leave`` (a unit vector) it leaves
    side ``a`` that way instead of straight out, and comes down on side
    ``b`` against ``outward`` (a cubic per column, end tangents as long as
    the gap)."""
    ends = []
    for obj, port, direction in (a, b):
        points = s.port_points(obj, port)
        slots = side(points, direction, SEGMENTS + 1)
        ends.append((obj, port, slots, points[slots]))
    (oa, pa, sa, xa), (ob, pb, sb, xb) = ends
    if (np.linalg.norm(xa[0] - xb[-1]) + np.linalg.norm(xa[-1] - xb[0])
            < np.linalg.norm(xa[0] - xb[0]) + np.linalg.norm(xa[-1] - xb[-1])):
        sb, xb = sb[::-1], xb[::-1]
    bulge = ARCH * 0.5 * np.linalg.norm(xb.mean(axis=0) - xa.mean(axis=0))
    gap = np.linalg.norm(xb.mean(axis=0) - xa.mean(axis=0))
    points = [Sculpt.on_port(oa, pa, k) for k in sa]
    for r in range(1, ROWS):
        v = r / ROWS
        if leave is None:
            along, out = rise(v)
            row = (1 - along) * xa + along * xb + bulge * out * np.asarray(outward)
        else:
            row = hermite(v, xa, gap * np.asarray(leave), xb, -gap * np.asarray(outward))
        points += [tuple(p) for p in row]
    points += [Sculpt.on_port(ob, pb, k) for k in sb]
    m = SEGMENTS + 1
    faces = [[r * m + i, r * m + i + 1, (r + 1) * m + i + 1, (r + 1) * m + i]
             for r in range(ROWS) for i in range(SEGMENTS)]
    return s.patch(points, faces)


def chain_params():
    out = {"spacing": SPACING, "section_size": SECTION_SIZE, "arch": ARCH,
           "segments": SEGMENTS, "rings": ROWS}
    for k, (w, h, angle, sx, sy, sz) in enumerate(SECTIONS[:CHAIN], start=1):
        out.update({f"section_{k}_width": w, f"section_{k}_height": h,
                    f"section_{k}_angle": math.radians(angle), f"section_{k}_shift_x": sx,
                    f"section_{k}_shift_y": sy, f"section_{k}_shift_z": sz})
    return out


def directions(angle):
    """A section's across and up directions, turned by ``angle``° in its plane."""
    turn = math.radians(angle)
    return (np.array([0.0, math.cos(turn), math.sin(turn)]),
            np.array([0.0, -math.sin(turn), math.cos(turn)]))


def saddle(s, k, width, height, angle, sx, sy, sz):
    """Section k (from 0) as a saddle in its own plane x = (k + sx) spacings."""
    across, up = directions(angle)
    bend = BEND if k % 2 else -BEND
    frame = np.column_stack([across, up, [1.0, 0.0, 0.0]])
    return s.feature("saddle", name=f"Saddle {k + 1}", matrix=frame,
                     location=((k + sx) * SPACING, sy * SPACING, sz * SPACING),
                     size_x=width * SECTION_SIZE, size_y=height * SECTION_SIZE,
                     curvature_1=bend, curvature_2=-bend,
                     segments_x=SEGMENTS, segments_y=SEGMENTS)


def tunnel(s, a, end_a, b, end_b, ahead=np.zeros(3), port_a="border", port_b="border"):
    """A tunnel of two arches, one from each of ``a``'s two sides furthest
    along ±``end_a`` (plus ``ahead``, to pick a section among several on one
    port) to ``b``'s along ±``end_b``, bulging outwards."""
    out = (end_a + end_b) / np.linalg.norm(end_a + end_b)
    for sign in (1, -1):
        arch(s, (a, port_a, ahead + sign * end_a), (b, port_b, sign * end_b), sign * out)


def build():
    s = Sculpt("Wholly", levels=LEVELS, thickness_mm=1.6, mm_per_unit=15.0)
    prev = s.feature("tunnel_chain", name="Tunnel Chain", **chain_params())
    # the chain's port holds all its sections: its last one's sides are
    # those furthest along x as well
    ahead = np.array([10.0, 0.0, 0.0])
    for k in range(CHAIN, len(SECTIONS)):
        here = saddle(s, k, *SECTIONS[k])
        # tunnel k: odd ones join top and bottom sides, even ones front and back
        ends = [directions(SECTIONS[j][2])[k % 2] for j in (k - 1, k)]
        tunnel(s, prev, ends[0], here, ends[1], ahead)
        prev, ahead = here, np.zeros(3)
    return s.collection
