"""Support as a slicer builds it: a column under every overhang, down to what
lies below it, the bed or the part.

Each overhanging triangle holds up a column of its area projected on the
bed; the column stands on the first surface straight below the triangle's
centre (a face looking up: the top of the part under it), or on the bed
where nothing is below. The support's volume is the sum of each column's
area times its height; its contact area is where the columns touch the part:
under the overhangs, and where they stand on the part rather than the bed.
Slicers' support is a sparse infill of these columns, so its filament
follows their volume (not their area: a tall column under a high overhang
costs more than a short one under a low overhang of the same area), and a
sheath: one line round each island of support on every layer, which for the
narrow overhangs of a thin-walled piece (the underside of a 2 mm rim) is
most of it. Where the support meets the part, a few solid interface layers.
A slicer also widens every contact area by a margin all round before it
builds the columns under it (``MARGIN_MM``), which for a narrow overhang
is more than the overhang itself: the margin times the outline adds to the
columns' volume (times their height) and to the interface (times one).
``filament_mm3`` adds it all up with a slicer's defaults (``SPARSE``,
``SHEATH_MM``, ``INTERFACE_MM``, ``MARGIN_MM``): the plastic the support
takes, what the automatic pose minimises.

What lies below is found by a vertical ray from each overhang's centre,
against the faces looking up, binned in a grid over the bed (cells about a
face wide): each ray meets only the faces of its cell, a bounded batch of
pairs at a time."""

from dataclasses import dataclass

import numpy as np

from .neighbours import MAX_PAIRS, run_starts, runs
from .vectors import column_bounds

#: a column starts at least this far (mm) below its overhang: the face it
#: hangs from, and its neighbours, are not what it stands on
CLEARANCE = 1e-6
# PrusaSlicer's defaults for a 0.4 mm nozzle (2.5): support lines 0.45 mm wide
# (1.125 nozzles) 2.5 mm apart (``support_material_spacing``), a sheath round
# every island (``support_material_with_sheath``), three solid interface layers
# (``support_material_interface_layers``), of 0.2 mm each
#: the share of a column's volume its sparse lines fill
SPARSE = 0.45 / 2.5
#: the sheath's width: one line, every layer, round the column's outline
SHEATH_MM = 0.45
#: solid interface where the support touches the part
INTERFACE_MM = 3 * 0.2
#: how far PrusaSlicer widens each contact area all round (its support margin,
#: ``SUPPORT_MATERIAL_MARGIN`` in its support generator, not a setting)
MARGIN_MM = 1.5


@dataclass
class Support:
    volume_mm3: float
    contact_mm2: float
    #: the columns' outline (on the bed) times their height: the sheath's area
    sheath_mm2: float
    #: the length of that outline where the columns touch the part (once
    #: under the overhang, again where they stand on the part): what the
    #: margin widens the interface by, per millimetre of margin
    outline_mm: float
    #: per overhanging face: the column's height and whether it stands on the part
    height: np.ndarray
    on_part: np.ndarray

    @property
    def filament_mm3(self) -> float:
        """The plastic the support takes: sparse lines, sheath and interface,
        each over the columns widened by the margin."""
        return (SPARSE * (self.volume_mm3 + MARGIN_MM * self.sheath_mm2)
                + SHEATH_MM * self.sheath_mm2
                + INTERFACE_MM * (self.contact_mm2 + MARGIN_MM * self.outline_mm))


def below(posed: np.ndarray, triangles: np.ndarray, normals: np.ndarray, x: np.ndarray
          ) -> np.ndarray:
    """Per point ``x`` (k, 3): the height of the highest face looking up that
    lies straight below it, or -inf where none does."""
    up = np.flatnonzero(normals[:, 2] > 0)
    out = np.full(len(x), -np.inf)
    if not len(up) or not len(x):
        return out
    p = posed[triangles[up]]
    # the faces by their lowest corner, so that those of a cell wholly above a point
    # come last and are never paired with it
    p = p[np.argsort(np.minimum(np.minimum(p[:, 0, 2], p[:, 1, 2]), p[:, 2, 2]), kind="stable")]
    # (corner by corner: a reduction along the short axis is several times slower)
    lo = np.minimum(np.minimum(p[:, 0], p[:, 1]), p[:, 2])
    hi = np.maximum(np.maximum(p[:, 0], p[:, 1]), p[:, 2])[:, :2]
    lo, z_lo = lo[:, :2], lo[:, 2]
    # cells about as wide as a face looking up (their median bounding box), wider
    # where a few large faces would otherwise cover more than MAX_PAIRS cells
    cell = max(float(np.median(np.maximum(hi[:, 0] - lo[:, 0], hi[:, 1] - lo[:, 1]))), 1e-9)
    origin = np.minimum(column_bounds(lo)[0], column_bounds(x[:, :2])[0])
    while True:
        i0, i1 = (np.floor((b - origin) / cell).astype(np.int64) for b in (lo, hi))
        if ((i1 - i0 + 1).prod(axis=1).sum()) <= max(MAX_PAIRS, 4 * len(up)):
            break
        cell *= 2
    span = np.floor((np.maximum(column_bounds(hi)[1], column_bounds(x[:, :2])[1]) - origin) / cell)
    width = int(span[1]) + 1
    # every face in each cell its bounding box covers, by cell and then by height
    nx, ny = i1[:, 0] - i0[:, 0] + 1, i1[:, 1] - i0[:, 1] + 1
    face = np.repeat(np.arange(len(up)), nx * ny)
    k = np.arange(len(face)) - np.repeat(np.cumsum(nx * ny) - nx * ny, nx * ny)
    cx, cy = i0[face, 0] + k // ny[face], i0[face, 1] + k % ny[face]
    entry = np.sort((cx * width + cy) * len(up) + face)
    key, face = entry // len(up), entry % len(up)
    start = run_starts(key)
    cells = key[start[:-1]]
    # each point's cell, and the faces in it lower than the point
    qk = np.floor((x[:, :2] - origin) / cell).astype(np.int64)
    qkey = qk[:, 0] * width + qk[:, 1]
    at = np.searchsorted(cells, qkey)
    found = (at < len(cells)) & (cells[np.minimum(at, len(cells) - 1)] == qkey)
    query = np.flatnonzero(found)
    lower = np.searchsorted(z_lo, x[query, 2] - CLEARANCE)  # faces wholly above: not under
    first = start[at[query]]
    count = np.searchsorted(entry, qkey[query] * len(up) + lower) - first
    batch = np.cumsum(count) // MAX_PAIRS
    bounds = np.r_[0, np.flatnonzero(np.diff(batch)) + 1, len(query)]
    # a face whose box (a hair wider) misses the point is not under it: skipped
    # before the exact test
    hair = 1e-9 * max(cell, float(np.abs(origin).max()))
    lo, hi = lo - hair, hi + hair
    for b0, b1 in zip(bounds[:-1], bounds[1:]):
        q = np.repeat(query[b0:b1], count[b0:b1])
        f = face[runs(first[b0:b1], count[b0:b1])]
        xq = x[q]
        near = (lo[f, 0] <= xq[:, 0]) & (xq[:, 0] <= hi[f, 0])
        near &= (lo[f, 1] <= xq[:, 1]) & (xq[:, 1] <= hi[f, 1])
        q, f, xq = q[near], f[near], xq[near]
        z = _height_over(p[f], xq)
        ok = z < xq[:, 2] - CLEARANCE
        np.maximum.at(out, q[ok], z[ok])
    return out


def _height_over(corners: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The height of each triangle ``corners[i]`` straight under (or over)
    ``x[i]``, or -inf where the vertical through ``x[i]`` misses it."""
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    e0, e1, d = (b - a)[:, :2], (c - a)[:, :2], (x - a)[:, :2]
    det = e0[:, 0] * e1[:, 1] - e0[:, 1] * e1[:, 0]
    safe = np.where(np.abs(det) > 1e-300, det, 1.0)
    v = (d[:, 0] * e1[:, 1] - d[:, 1] * e1[:, 0]) / safe
    w = (e0[:, 0] * d[:, 1] - e0[:, 1] * d[:, 0]) / safe
    inside = (np.abs(det) > 1e-300) & (v >= 0) & (w >= 0) & (v + w <= 1)
    z = a[:, 2] + v * (b - a)[:, 2] + w * (c - a)[:, 2]
    return np.where(inside, z, -np.inf)


def support(posed: np.ndarray, triangles: np.ndarray, normals: np.ndarray, areas: np.ndarray,
            faces: np.ndarray) -> Support:
    """The columns under the overhanging ``faces`` of ``posed`` (millimetres,
    the bed at z = 0), from its unit ``normals`` and ``areas``."""
    if not len(faces):
        return Support(0.0, 0.0, 0.0, 0.0, np.zeros(0), np.zeros(0, bool))
    centre = posed[triangles[faces]].mean(axis=1)
    under = below(posed, triangles, normals, centre)
    on_part = np.isfinite(under)
    floor = np.where(on_part, under, posed[:, 2].min())
    height = np.maximum(centre[:, 2] - floor, 0.0)
    footprint = areas[faces] * -normals[faces, 2]
    length, face = outline(posed, triangles[faces])
    return Support(float(footprint @ height), float(footprint @ (1.0 + on_part)),
                   float(length @ height[face]), float(length @ (1.0 + on_part[face])),
                   height, on_part)


def outline(posed: np.ndarray, overhanging: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The outline of the overhanging triangles: their edges no other of them
    shares (the other way round, as a closed mesh has it), each edge's length
    on the bed and the (row of the) triangle it is an edge of."""
    a, b = overhanging.ravel(), overhanging[:, [1, 2, 0]].ravel()
    n = np.int64(len(posed))
    edge = np.flatnonzero(~np.isin(b * n + a, a * n + b))
    a, b = a[edge], b[edge]
    return np.hypot(*(posed[a, :2] - posed[b, :2]).T), edge // 3
