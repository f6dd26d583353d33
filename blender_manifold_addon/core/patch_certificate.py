"""Which regions of patches are certified free of self-intersections as a whole.

The criterion is Volino and Magnenat-Thalmann's, stated at ``patch_layout.Patches``: every
member's normals lie within a cone around the region's axis, and its boundary winds once
around the centre, turning one way all along.

Apart from the layout of the patches (``patch_layout``, what the faces decide) and from what
the test does with the certificate (``patch_clearing``): this is the one proof the shortcut
rests on, and so its margins are here.
"""

from collections.abc import Sequence

import numpy as np

from .chunks import batches
from .patch_layout import Patches, region_boundaries
from .vectors import dot

# A region is certified only if every member triangle's unit normal has more
# than this component along its axis ...
_CONE_MARGIN = 0.01
# ... and each boundary edge turns around its centre by more than this times
# the lengths of its ends' projections (both far above rounding noise).
_TURN_MARGIN = 1e-6


def certified_regions(xyz: Sequence[np.ndarray], patches: Patches, normal: np.ndarray,
                      cone: np.ndarray) -> np.ndarray:
    """Which regions pass the test in ``Patches``, given the vertices'
    coordinates ``xyz[axis]``, each patch's mean unit normal and the least
    component of its triangles' unit normals along it."""
    reg, mem = patches.region, patches.member
    n_r = len(patches.axis)
    axis = [np.ascontiguousarray(patches.axis[:, k]) for k in range(3)]
    center = [np.ascontiguousarray(patches.center[:, k]) for k in range(3)]
    # (1) each member's cone of normals within the half-space of the axis
    c = dot([np.take(x, reg) for x in axis], np.take(normal, mem, axis=1))
    m = cone[mem]
    cos = c * m - np.sqrt(np.clip(1 - c * c, 0, 1)) * np.sqrt(np.clip(1 - m * m, 0, 1))
    good = (c > 0) & (m > 0) & (cos > _CONE_MARGIN)
    ok = np.bincount(reg, weights=~good, minlength=n_r) == 0
    # (2) the boundary, a batch of whole regions at a time (the temporaries
    # stay small, and each region's sums are added up as in one go)
    count, start, end = patches.boundary or region_boundaries(patches, normal.shape[1])
    first = np.concatenate([[0], np.cumsum(count)])
    total = np.empty(len(count))
    for r0, r1 in batches(first):
        e0, e1, n = first[r0], first[r1], count[r0:r1]
        r = np.repeat(np.arange(r1 - r0), n)
        u = [np.repeat(x[r0:r1], n) for x in axis]
        a, b = ([np.take(xyz[k], ends[e0:e1]) - np.repeat(center[k][r0:r1], n)
                 for k in range(3)] for ends in (start, end))
        au, bu = dot(a, u), dot(b, u)
        turn = (u[0] * (a[1] * b[2] - a[2] * b[1]) + u[1] * (a[2] * b[0] - a[0] * b[2])
                + u[2] * (a[0] * b[1] - a[1] * b[0]))
        along = dot(a, b) - au * bu
        positive = turn > _TURN_MARGIN * np.sqrt((dot(a, a) - au * au) * (dot(b, b) - bu * bu))
        total[r0:r1] = np.bincount(r, weights=np.arctan2(turn, along), minlength=r1 - r0)
        ok[r0:r1] &= np.bincount(r, weights=~positive, minlength=r1 - r0) == 0
    return ok & (np.abs(total - 2 * np.pi) < np.pi) & (count > 0)
