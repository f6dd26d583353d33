"""Geometry Nodes groups for feature kinds, emitted from the kinds' formulas (with the
toolkit of ``node_math``). One group per kind, tagged with the kind's name and a version so
that a newer add-on rebuilds stale groups instead of reusing them.
"""

from functools import reduce

import bpy

from ..names import GROUP_TAG as TAG, GROUP_VERSION_PROPERTY, PART_TAG
from . import group_library
from .feature import WELD_TOLERANCE, Kind, port_fields, side_mask
from .node_math import GROUP_VERSION, new_tree, placed_grid, store_ports_and_weld, weld
from .sweep_nodes import build_sweep_group


def _patch_group(kind, k):
    """A node group making patch ``k``: its grid placed by its formula, with
    its port and weld attributes. Each patch gets a group of its own because
    Blender's cost per added node grows with the size of the tree."""
    tree, m, _, p = new_tree(kind, f"{kind.label} · patch {k + 1}")
    tree[PART_TAG] = kind.name
    patch = kind.patches[k]
    counts = [pt.counts(p) for pt in kind.patches]
    nu, nv = counts[k]
    geometry, i, j = placed_grid(m, nu, nv, lambda i, j: patch.position(m, i / nu, j / nv, p))
    number, along = port_fields(m, kind, k, i, j, counts)
    welded = reduce(m.max, [side_mask(m, s, i, j, nu, nv) for s in patch.weld], 0.0)
    geometry = store_ports_and_weld(m, geometry, number, along, welded)
    tree.links.new(geometry, m.node("NodeGroupOutput").inputs[0])
    return tree


def build_group(kind: Kind) -> bpy.types.NodeTree:
    """A new node group that generates ``kind`` from its modifier inputs."""
    if kind.evaluate is not None:  # not made of patches: the sweep, from its curve
        return build_sweep_group(kind)
    tree, m, group_in, p = new_tree(kind, kind.label)
    tree[TAG] = kind.name
    join = m.node("GeometryNodeJoinGeometry")
    # Join Geometry takes its newest link first: link the last patch first, so
    # vertices come out in patch order, as in the numpy reference
    for k in reversed(range(len(kind.patches))):
        part = m.node("GeometryNodeGroup")
        part.node_tree = _patch_group(kind, k)
        for prm in kind.params:
            tree.links.new(group_in.outputs[prm.label], part.inputs[prm.label])
        tree.links.new(part.outputs[0], join.inputs[0])
    geometry = weld(m, join.outputs[0], kind.size(m, p) * WELD_TOLERANCE)
    group_out = m.node("NodeGroupOutput")
    tree.links.new(geometry, group_out.inputs[0])
    return tree


def group_for(kind: Kind) -> bpy.types.NodeTree:
    """The kind's node group in this file; else appended from the groups built
    before (``group_library``), or built (or rebuilt if stale) and kept there."""
    for tree in bpy.data.node_groups:
        if tree.get(TAG) == kind.name and tree.get(GROUP_VERSION_PROPERTY) == GROUP_VERSION:
            return tree
    return group_library.appended(kind, TAG, GROUP_VERSION) or \
        group_library.keep(build_group(kind), kind)
