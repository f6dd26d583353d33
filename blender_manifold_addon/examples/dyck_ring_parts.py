"""Shared construction of the rings of Dyck disks (section 8): upright disks
in a loop, each one's up stub joined to the next one's down stub by a tube
that curves smoothly out of one stub into the other.

A band from ``Sculpt.band`` runs straight from loop to loop; here the tube's
rows follow a cubic (Hermite) curve leaving each stub along its axis, and
each row is its end loops' shape carried along the curve without turning
(a rotation-minimising frame), with the loops' remaining twist spread evenly.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..features import kind_of
from ..modeling import Sculpt

#: how far the tube's curve runs along each stub's axis before it turns, in
#: the distance between the two loops (Hermite tangent length)
PULL = 1.0
#: samples of the curve for its length and frame
SAMPLES = 64
#: the gallery's camera for a ring: from above, between two disks' planes
RING_VIEW = {"elevation": 50.0, "azimuth": 0.0}


def odd_ring_topology(disks):
    """EXPECT of a ring of an odd number of disks: χ = -n, b = n, s = 1, genus 2."""
    assert disks % 2
    return {"borders": disks, "sides": 1, "euler": -disks, "genus": 2}


@dataclass
class End:
    """One end of a tube: the loop's points (world, port order), its unit
    normal pointing out of the feature, and per point what ``Sculpt.patch``
    is given (an anchor on the port, or a free position)."""
    points: np.ndarray
    normal: np.ndarray
    anchors: list

    @property
    def centre(self):
        return self.points.mean(axis=0)


def loop_normal(points):
    """Unit normal of a closed loop (Newell's method)."""
    nxt = np.roll(points, -1, axis=0)
    n = np.cross(points, nxt).sum(axis=0)
    return n / np.linalg.norm(n)


def port_end(s, obj, port):
    """The port as a tube end, its normal pointing away from the middle of
    all the feature's ports."""
    points = s.port_points(obj, port)
    middle = np.vstack([s.port_points(obj, p.name) for p in kind_of(obj).ports]).mean(axis=0)
    normal = loop_normal(points)
    if normal @ (points.mean(axis=0) - middle) < 0:
        normal = -normal
    return End(points, normal, [Sculpt.on_port(obj, port, i) for i in range(len(points))])


def rotate(v, axis, angle):
    """Rows of ``v`` turned about the unit ``axis`` by ``angle``."""
    c, s = math.cos(angle), math.sin(angle)
    return v * c + np.cross(axis, v) * s + np.outer(v @ axis, axis) * (1 - c)


def turn_between(v, t1, t2):
    """Rows of ``v`` turned by the smallest rotation taking unit t1 to t2."""
    axis = np.cross(t1, t2)
    sin = np.linalg.norm(axis)
    if sin < 1e-12:
        return v
    return rotate(v, axis / sin, math.atan2(sin, t1 @ t2))


def carried(offsets, tangents):
    """``offsets`` carried along the sampled tangents without turning about
    them: one array per sample."""
    out = [offsets]
    for t1, t2 in zip(tangents[:-1], tangents[1:]):
        out.append(turn_between(out[-1], t1, t2))
    return out


def twist(a, b, axis):
    """The mean angle about ``axis`` from the rows of ``a`` to those of ``b``."""
    angle = np.arctan2(np.cross(a, b) @ axis, np.einsum("ij,ij->i", a, b))
    return float(np.angle(np.exp(1j * angle).mean()))


def tube(s, a, b, rows=None):
    """Quads from end ``a`` to end ``b`` (loops of equal length), leaving a
    along its normal and entering b against its normal. ``rows`` defaults to
    about the loops' edge length along the tube."""
    ca, cb = a.centre, b.centre
    pull = PULL * np.linalg.norm(cb - ca)
    t = np.linspace(0.0, 1.0, SAMPLES)[:, None]
    h00, h10, h01, h11 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    curve = h00 * ca + h10 * pull * a.normal + h01 * cb - h11 * pull * b.normal
    d = np.gradient(curve, axis=0)
    tangents = d / np.linalg.norm(d, axis=1)[:, None]
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))]
    n = len(a.points)
    if rows is None:
        edge = np.mean([np.linalg.norm(np.diff(e.points, axis=0, append=e.points[:1]), axis=1).mean()
                        for e in (a, b)])
        rows = max(2, round(arc[-1] / (1.5 * edge)))
    from_a = carried(a.points - ca, tangents)
    # match b's loop to a's carried one: the start and direction that fit best
    offsets_b = b.points - cb
    order = min((np.roll(idx, -k) for idx in (np.arange(n), np.arange(n)[::-1]) for k in range(n)),
                key=lambda o: np.sum((from_a[-1] - offsets_b[o]) ** 2))
    from_b = carried(offsets_b[order], tangents[::-1])[::-1]
    spin = twist(from_a[-1], offsets_b[order], tangents[-1])
    points, grid = list(a.anchors) + [b.anchors[i] for i in order], []
    for r in range(1, rows):
        w = r / rows
        k = int(np.searchsorted(arc, w * arc[-1]))
        ring = ((1 - w) * rotate(from_a[k], tangents[k], w * spin)
                + w * rotate(from_b[k], tangents[k], (w - 1) * spin))
        grid.append(len(points) + np.arange(n))
        points += [tuple(p) for p in curve[k] + ring]
    grid = [np.arange(n)] + grid + [n + np.arange(n)]
    faces = [[int(g0[i]), int(g0[(i + 1) % n]), int(g1[(i + 1) % n]), int(g1[i])]
             for g0, g1 in zip(grid[:-1], grid[1:]) for i in range(n)]
    return s.patch(points, faces)


def disk_frame(centre, forward):
    """A Dyck disk's 4×4 matrix: standing upright at ``centre`` facing along
    ``forward`` (its up stub points that way), its up stub above its down
    stub."""
    z = np.asarray(forward, dtype=np.float64)
    z = z / np.linalg.norm(z)
    # the up stub sits at the disk's local -x: local x points down
    x = np.array([0.0, 0.0, -1.0])
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, :3] = np.column_stack([x, y, z])
    m[:3, 3] = centre
    return m


def disk_shape(size):
    """A Dyck disk's parameters, ``size`` times the rings' proportions."""
    return {"disk_radius": 1.2 * size, "stub_radius": 0.24 * size,
            "stub_length": 0.7 * size, "separation": 0.8 * size}


def disk(s, name, centre, forward, size=1.0):
    return s.feature("dyck_disk", name=name, matrix=disk_frame(centre, forward),
                     **disk_shape(size))


def chain(s, placements):
    """Disks ``Disk 1``, ``Disk 2``, ... at ``placements`` (centre, forward,
    size), each one's up stub joined by a tube to the next one's down stub."""
    disks = [disk(s, f"Disk {k + 1}", centre, forward, size)
             for k, (centre, forward, size) in enumerate(placements)]
    for a, b in zip(disks, disks[1:]):
        link(s, a, b)
    return disks


def link(s, a, b):
    tube(s, port_end(s, a, "stub_1_up"), port_end(s, b, "stub_2_down"))


def ring(name, count, radius, *, mm_per_unit, levels):
    """``count`` equal disks on a circle of ``radius``, facing along it, in a
    closed chain. Each disk is its own feature (not a symmetry copy) so that
    one can be changed alone, as Hild would break the symmetry."""
    s = Sculpt(name, levels=levels, thickness_mm=1.6, mm_per_unit=mm_per_unit)
    angles = [2 * math.pi * k / count for k in range(count)]
    disks = chain(s, [((radius * math.cos(a), radius * math.sin(a), 0.0),
                       (-math.sin(a), math.cos(a), 0.0), 1.0) for a in angles])
    link(s, disks[-1], disks[0])
    return s.collection
