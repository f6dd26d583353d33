"""The triangles of a thickened solid grouped for the self-intersection test: patches, and
regions of patches that may be certified free of intersections as a whole (``Patches``).
``patches`` lays them out on a solid from its surface's faces (what the faces decide is kept
per connectivity); ``patch_certificate`` certifies them and ``intersect`` tests only what
``patch_clearing`` leaves.
"""

from dataclasses import dataclass

import numpy as np

from . import memo
from .mesh import HalfEdges
from .thicken import Solid


@dataclass
class Patches:
    """The triangles of a closed, consistently oriented solid in patches,
    and regions of patches that may be certified free of intersections as a
    whole.

    Patch ``p`` is triangles ``first[p]:first[p + 1]`` (never empty). Region
    ``r`` is the patches ``member[region == r]``, to be seen along ``axis[r]``
    (a unit vector) from ``center[r]``. Boundary edges: every edge of a
    patch's triangles that a triangle of another patch shares, as
    ``edge_verts`` (E, 2) in the patch's winding, with the patch
    ``edge_patch`` and the one across ``edge_twin`` (-1 for none in a
    region).

    A region is certified (the criterion of Volino and Magnenat-Thalmann)
    when (1) every member triangle's unit normal has a component above
    ``patch_certificate._CONE_MARGIN`` along the axis and (2) seen along the axis, every edge
    of the region's boundary (edges of members whose twin is no member)
    turns strictly counter-clockwise around the centre, by 2π in all.
    Projected along the axis, the triangles then all keep their winding, so
    a point of the plane is covered as often as the boundary winds around
    it; the boundary is one simple loop winding once around the centre, so
    nothing is covered twice: the projection is one-to-one on the region.
    Two member triangles then meet only where they share a vertex or an
    edge, which is no intersection (a triangle folded flat onto a
    neighbour would be turned over, against (1)). Pairs within a certified
    region are not tested at all, so near misses within the tolerance are
    not reported there either: at that scale they cannot be told from the
    mesh's own joins."""
    first: np.ndarray
    region: np.ndarray
    member: np.ndarray
    axis: np.ndarray
    center: np.ndarray
    edge_patch: np.ndarray
    edge_twin: np.ndarray
    edge_verts: np.ndarray
    #: ``region_boundaries`` of the above, where already at hand
    boundary: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None


def ranks(count):
    """Position of every item within its group, for groups of ``count``
    consecutive items."""
    return np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)


def region_table(region, member, n_patches, keep=None):
    """(patch, k) table of the regions each patch is a member of (those in
    ``keep``, where given), padded with -1."""
    if keep is not None:
        region, member = region[keep[region]], member[keep[region]]
    order = np.argsort(member, kind="stable")
    count = np.bincount(member, minlength=n_patches)
    table = np.full((n_patches, max(int(count.max(initial=0)), 1)), -1, dtype=np.int64)
    table[member[order], ranks(count)] = region[order]
    return table


def region_boundaries(patches: Patches, n_patches: int
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The edges of each region's boundary — member edges whose twin is no
    member of the region — in the order of their regions: the number of
    edges of each region, and the start and end vertex of each edge."""
    table = region_table(patches.region, patches.member, n_patches)
    # the table's last row, all -1, stands for "no twin"
    table = np.concatenate([table, np.full((1, table.shape[1]), -1, table.dtype)])
    r = table[patches.edge_patch]
    twin_regions = table[patches.edge_twin]
    shared = np.zeros(r.shape, dtype=bool)
    for slot in range(table.shape[1]):
        shared |= r == twin_regions[:, slot, None]
    flat = np.flatnonzero((r >= 0) & ~shared)
    r, item = np.take(r, flat), flat // r.shape[1]
    order = np.argsort(r, kind="stable")
    item = item[order]
    count = np.bincount(r, minlength=int(patches.region.max(initial=-1)) + 1)
    return count, patches.edge_verts[item, 0], patches.edge_verts[item, 1]


def patches(solid: Solid, he: HalfEdges, sides: np.ndarray, block: int) -> Patches:
    """The solid's triangles grouped for the self-intersection check
    (``Patches``). On each sheet a run of ``block`` surface faces
    is a patch, as are the rim quads along it; a region is a corner's star
    of patches on one side, seen along that side's normal. ``block`` is 1 or
    4^j for a surface subdivided more than j times: each run is then one
    face of an earlier level, whose corners are the first corners of its
    four quarters."""
    lay = memo.cached(he, f"patches of {block}", (sides, solid.mesh.corner_verts),
                      lambda: _patch_layout(solid, he, sides, block))
    points = solid.mesh.vertices
    n_r = len(lay.point)
    # seen from halfway between the corner and its patches' corners ...
    around = np.stack([np.bincount(lay.member, weights=points[lay.q, k],
                                   minlength=len(lay.first) - 1) for k in range(3)],
                      axis=1) / np.bincount(lay.member)[:, None]
    center = 0.5 * points[lay.point] + 0.5 * np.stack(
        [np.bincount(lay.region, weights=around[lay.member, k], minlength=n_r)
         for k in range(3)], axis=1) / np.bincount(lay.region, minlength=n_r)[:, None]
    # ... along the side's normal, tilted by 45° outwards where rims join in
    axis = solid.normals[lay.point // 2] * np.where(lay.point % 2, -1.0, 1.0)[:, None]
    p = points[lay.rim_q]
    outward = np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])
    outward /= np.maximum(np.linalg.norm(outward, axis=1), 1e-300)[:, None]
    tilt = np.zeros((n_r, 3))
    for k in range(3):
        np.add.at(tilt[:, k], lay.rim_region, np.repeat(outward[:, k], 4)[lay.rim_at_corner])
    tilt /= np.maximum(np.linalg.norm(tilt, axis=1), 1e-300)[:, None]
    axis += tilt
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    return Patches(lay.first, lay.region, lay.member, axis, center, lay.edge_patch,
                   lay.edge_twin, lay.edge_verts, lay.boundary)


@dataclass
class _PatchLayout:
    """The connectivity part of ``Patches``, and what places its regions:
    the corner offset points ``q`` of the members (region ``region``, patch
    ``member``), each region's corner point, the rim quads (R, 4) and which
    of their corners are region corners (of region ``rim_region``)."""
    first: np.ndarray
    region: np.ndarray
    member: np.ndarray
    q: np.ndarray
    point: np.ndarray
    rim_q: np.ndarray
    rim_at_corner: np.ndarray
    rim_region: np.ndarray
    edge_patch: np.ndarray
    edge_twin: np.ndarray
    edge_verts: np.ndarray
    boundary: tuple = None


def _patch_layout(solid, he, sides, block):
    n_f = he.n_faces
    n_b = n_f // block
    own = 2 * he.vert + (sides < 0)
    other = own ^ 1
    block_of = he.face // block
    # patches in the order of the solid's faces: sheet as stored, reversed, rims
    border = np.flatnonzero(he.twin < 0)
    new_rim = np.r_[True, block_of[border][1:] != block_of[border][:-1]][:len(border)]
    rim_patch = np.full(he.n_halfedges, -1)
    rim_patch[border] = 2 * n_b + np.cumsum(new_rim) - 1
    tri_first = np.r_[0, np.cumsum(solid.mesh.face_sizes - 2)]
    first = tri_first[np.r_[np.arange(0, 2 * n_f, block), 2 * n_f + np.flatnonzero(new_rim),
                            solid.mesh.n_faces]]
    # the patch across each half-edge, on the sheet of the copy as stored:
    # the twin's face on its copy that holds this corner's offset point
    t = np.maximum(he.twin, 0)
    same = (sides[np.where(he.same_dir, t, he.next[t])] < 0) == (sides < 0)
    across = np.where(he.twin >= 0, block_of[t] + np.where(same, 0, n_b), rim_patch)
    h = np.flatnonzero(across != block_of)
    across_rev = np.where(he.twin[h] >= 0, (across[h] + n_b) % (2 * n_b), across[h])
    nxt = he.next[h]
    edge_verts = np.concatenate([np.stack([own[h], own[nxt]], axis=1),
                                 np.stack([other[nxt], other[h]], axis=1)])
    # regions: the offset points of the patches' corners; a rim quad joins
    # the regions of the corners among its own (both sides of the border)
    if block == 1:
        corner = np.arange(he.n_halfedges)
    else:
        corner = (4 * block * np.arange(n_b)[:, None] + block * np.arange(4)).ravel()
    q = np.concatenate([own[corner], other[corner]])
    member = np.concatenate([block_of[corner], n_b + block_of[corner]])
    rim_q = solid.mesh.corner_verts[solid.mesh.face_offsets[2 * n_f]:]
    rim_of = np.repeat(rim_patch[border], 4)
    at_corner = np.isin(rim_q, q)
    q = np.concatenate([q, rim_q[at_corner]])
    member = np.concatenate([member, rim_of[at_corner]])
    point, region = np.unique(q, return_inverse=True)
    rim_region = np.searchsorted(point, rim_q[at_corner])
    # rim quads' edges onto the sheets, and onto the rim quad next along the
    # border (the other one holding the same border vertex's offset points)
    nb = he.next[border]
    ends = np.concatenate([he.vert[border], he.vert[nb]])
    quad = np.tile(np.arange(len(border)), 2)
    order = np.argsort(ends, kind="stable")
    partner = np.empty_like(order)
    partner[order] = quad[order.reshape(-1, 2)[:, ::-1].ravel()]
    rims = rim_patch[border]
    side = rims[partner]
    rim_edges = np.stack([np.stack([own[nb], own[border]], axis=1),
                          np.stack([own[border], other[border]], axis=1),
                          np.stack([other[border], other[nb]], axis=1),
                          np.stack([other[nb], own[nb]], axis=1)])
    rim_twins = np.stack([block_of[border], side[:len(border)], n_b + block_of[border],
                          side[len(border):]])
    out = rim_twins != rims
    lay = _PatchLayout(
        first, region, member, q, point, rim_q.reshape(-1, 4), at_corner, rim_region,
        np.concatenate([block_of[h], n_b + block_of[h], np.broadcast_to(rims, out.shape)[out]]),
        np.concatenate([across[h], across_rev, rim_twins[out]]),
        np.concatenate([edge_verts, rim_edges[out]]))
    lay.boundary = region_boundaries(lay, len(first) - 1)
    return lay
