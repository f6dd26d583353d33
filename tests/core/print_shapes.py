"""Closed, outward-oriented triangle meshes with known measures, for the print checks."""

import numpy as np


def box(lo, hi):
    """The box between corners ``lo`` and ``hi``: 8 vertices, 12 triangles."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    corner = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tri = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return lo + corner * (hi - lo), np.array(tri)


def join(*meshes):
    """Several meshes as one (separate shells)."""
    offsets = np.cumsum([0] + [len(v) for v, _ in meshes[:-1]])
    return (np.concatenate([v for v, _ in meshes]),
            np.concatenate([t + o for (_, t), o in zip(meshes, offsets)]))


def lathe(profile, n, closed=False):
    """The solid swept by the (radius, z) ``profile`` round the z axis with
    ``n`` segments: points of radius 0 are single vertices on the axis; a
    ``closed`` profile is a loop (a ring), else it runs from axis to axis."""
    profile = np.asarray(profile, float)
    angle = 2 * np.pi * np.arange(n) / n
    rows, vertices = [], []
    for r, z in profile:
        start = len(vertices)
        if r == 0:
            vertices.append((0.0, 0.0, z))
            rows.append(np.full(n, start))
        else:
            vertices += list(zip(r * np.cos(angle), r * np.sin(angle), np.full(n, z)))
            rows.append(start + np.arange(n))
    pairs = list(zip(rows, rows[1:] + rows[:1])) if closed else list(zip(rows, rows[1:]))
    tri = []
    for a, b in pairs:
        a2, b2 = np.roll(a, -1), np.roll(b, -1)
        for t in (np.stack([a, a2, b2], 1), np.stack([a, b2, b], 1)):
            tri.append(t[(t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])])
    v, t = np.array(vertices), np.concatenate(tri)
    p = v[t]
    if np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() < 0:
        t = t[:, ::-1]
    return v, t


def polygon_area(radius, n):
    """Area of the regular n-gon with circumradius ``radius``."""
    return 0.5 * n * radius ** 2 * np.sin(2 * np.pi / n)


def mushroom(stem=3.0, height=20.0, cap=12.0, cap_height=4.0, n=32):
    return lathe([(0, 0), (stem, 0), (stem, height), (cap, height), (cap, height + cap_height),
                  (0, height + cap_height)], n)


def tube(inner=4.0, outer=6.0, height=30.0, n=16):
    return lathe([(inner, 0), (outer, 0), (outer, height), (inner, height)], n, closed=True)


def spike(base=10.0, height=60.0):
    """A square pyramid standing on its apex at the origin, base up."""
    return lathe([(0, 0), (base / np.sqrt(2), height), (0, height)], 4)
