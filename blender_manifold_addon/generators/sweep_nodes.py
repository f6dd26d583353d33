"""The sweep's Geometry Nodes group: its curve object, resampled, is the
path; ``sweep``'s formulas, emitted as nodes, make the frame on the path's
samples and then the mesh on a grid, as numpy does on the same samples."""

from typing import TYPE_CHECKING

from .feature import WELD_TOLERANCE, Kind
from ..names import GROUP_TAG as TAG
from .node_math import Expr, new_tree, placed_grid, store_ports_and_weld, weld
from .sweep import grid_point, path_frame, port_and_weld, size

if TYPE_CHECKING:
    import bpy

#: the group's object input: the curve the sweep follows
CURVE_INPUT = "Curve"


class _NodePath:
    """The resampled path's fields, as ``sweep.path_frame`` reads them."""

    def __init__(self, m, p):
        position = m.node("ShaderNodeSeparateXYZ")
        m.tree.links.new(m.node("GeometryNodeInputPosition").outputs[0], position.inputs[0])
        self.x, self.y, self.z = (Expr(m, out) for out in position.outputs[:3])
        self.tilt = Expr(m, m.node("GeometryNodeInputCurveTilt").outputs[0])
        self.radius = Expr(m, m.node("GeometryNodeInputRadius").outputs[0])
        self.cyclic = Expr(m, m.node("GeometryNodeInputSplineCyclic").outputs[0])
        self.index = Expr(m, m.node("GeometryNodeInputIndex").outputs[0])
        self.count = p["segments"] + 1.0 - self.cyclic


class _NodeTake:
    """Values of fields on the path's samples, read at a sample index for each
    grid vertex (Sample Index)."""

    def __init__(self, m, path, frame, radius):
        self.m, self.path, self.frame, self.radius = m, path, frame, radius

    def __call__(self, field, sample):
        if not isinstance(field, Expr):
            return field
        m = self.m
        node = m.node("GeometryNodeSampleIndex")
        node.data_type, node.domain = "FLOAT", "POINT"
        m.tree.links.new(self.path, node.inputs["Geometry"])
        m.feed(node.inputs["Value"], field)
        m.feed(node.inputs["Index"], m.floor(sample + 0.5))
        return Expr(m, node.outputs["Value"])


def _path(m, curve, count):
    """The first spline of the object ``curve`` (in the feature's space),
    resampled into ``count`` samples evenly by length."""
    info = m.node("GeometryNodeObjectInfo")
    info.transform_space = "RELATIVE"
    m.tree.links.new(curve, info.inputs["Object"])
    first = m.node("GeometryNodeDeleteGeometry")
    first.domain = "CURVE"
    m.tree.links.new(info.outputs["Geometry"], first.inputs["Geometry"])
    m.feed(first.inputs["Selection"], m.less(0.5, Expr(m, m.node("GeometryNodeInputIndex")
                                                      .outputs[0])))
    resample = m.node("GeometryNodeResampleCurve")
    if hasattr(resample, "mode"):  # before 5.0 a property, then a menu input
        resample.mode = "COUNT"
    else:
        resample.inputs["Mode"].default_value = "Count"
    m.tree.links.new(first.outputs["Geometry"], resample.inputs["Curve"])
    m.feed(resample.inputs["Count"], count)
    return resample.outputs["Curve"]


def build_sweep_group(kind: Kind) -> "bpy.types.NodeTree":
    """A new node group that sweeps along the object of its Curve input."""
    tree, m, group_in, p = new_tree(kind, kind.label, objects=(CURVE_INPUT,))
    tree[TAG] = kind.name
    fields = _NodePath(m, p)
    path = _path(m, group_in.outputs[CURVE_INPUT], fields.count)
    take = _NodeTake(m, path, path_frame(m, fields, p), fields.radius)
    cyclic = take(fields.cyclic, 0.0)
    geometry, i, j = placed_grid(m, p["segments"], p["segments_across"],
                                 lambda i, j: grid_point(m, take, i, j, p, cyclic))
    geometry = store_ports_and_weld(m, geometry, *port_and_weld(m, i, j, p, cyclic))
    geometry = weld(m, geometry, size(m, p) * WELD_TOLERANCE)
    tree.links.new(geometry, m.node("NodeGroupOutput").inputs[0])
    return tree
