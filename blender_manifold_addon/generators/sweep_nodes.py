"""The sweep's Geometry Nodes group: its curve object, resampled, is the
path; ``sweep``'s formulas, emitted as nodes, make the frame on the path's
samples and then the mesh on a grid, as numpy does on the same samples."""

from .nodes import TAG, Expr, NodeMath, _interface, store_ports_and_weld, weld
from .sweep import grid_point, path_frame, port_and_weld, size
from .feature import WELD_TOLERANCE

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


def build_sweep_group(kind):
    """A new node group that sweeps along the object of its Curve input."""
    tree = bpy.data.node_groups.new(kind.label, "GeometryNodeTree")
    from .nodes import GROUP_VERSION
    tree["bma_version"] = GROUP_VERSION
    tree[TAG] = kind.name
    _interface(tree, kind)
    tree.interface.new_socket(CURVE_INPUT, in_out="INPUT", socket_type="NodeSocketObject")
    m = NodeMath(tree)
    group_in = m.node("NodeGroupInput")
    p = {prm.name: m.min(m.max(Expr(m, group_in.outputs[prm.label]), prm.min), prm.max)
         for prm in kind.params}
    fields = _NodePath(m, p)
    path = _path(m, group_in.outputs[CURVE_INPUT], fields.count)
    frame = path_frame(m, fields, p)
    take = _NodeTake(m, path, frame, fields.radius)
    cyclic = take(fields.cyclic, 0.0)
    nu, nv = p["segments"], p["segments_across"]
    grid = m.node("GeometryNodeMeshGrid")
    m.feed(grid.inputs["Vertices X"], nu + 1.0)
    m.feed(grid.inputs["Vertices Y"], nv + 1.0)
    index = Expr(m, m.node("GeometryNodeInputIndex").outputs[0])
    i = m.floor((index + 0.5) / (nv + 1.0))
    j = index - i * (nv + 1.0)
    xyz = m.node("ShaderNodeCombineXYZ")
    for socket, value in zip(xyz.inputs, grid_point(m, take, i, j, p, cyclic)):
        m.feed(socket, value)
    place = m.node("GeometryNodeSetPosition")
    tree.links.new(grid.outputs["Mesh"], place.inputs["Geometry"])
    tree.links.new(xyz.outputs[0], place.inputs["Position"])
    geometry = store_ports_and_weld(m, place.outputs["Geometry"],
                                    *port_and_weld(m, i, j, p, cyclic))
    geometry = weld(m, geometry, size(m, p) * WELD_TOLERANCE)
    tree.links.new(geometry, m.node("NodeGroupOutput").inputs[0])
    return tree
