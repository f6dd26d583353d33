"""The toolkit Geometry Nodes groups are emitted with. ``NodeMath`` is the math namespace
of ``expr`` on node sockets: every operation on an ``Expr`` adds a Math node, so a kind's
``position`` function becomes a node graph that Blender re-evaluates live whenever a
modifier input changes. Beside it: a kind's new tree with its interface, a grid placed by a
formula, and the port attributes and weld every kind's group ends with. ``nodes`` builds
the patch kinds' groups with it, ``sweep_nodes`` the sweep's.
"""

from collections.abc import Callable

import bpy

from ..names import (GROUP_VERSION_PROPERTY, ON_PORT_ATTRIBUTE, PORT_ATTRIBUTE, PORT_INDEX_ATTRIBUTE,
                     WELD_ATTRIBUTE)
from .expr import MathBase, Point, Value
from .feature import Kind

#: bump when the emitted graphs change, so saved files get fresh groups
GROUP_VERSION = 5

class Expr:
    """A node output socket that arithmetic can be done on."""
    __slots__ = ("nm", "socket")

    def __init__(self, nm: "NodeMath", socket: bpy.types.NodeSocket):
        self.nm, self.socket = nm, socket

    def __add__(self, o):
        return self.nm.op("ADD", self, o)

    def __radd__(self, o):
        return self.nm.op("ADD", o, self)

    def __sub__(self, o):
        return self.nm.op("SUBTRACT", self, o)

    def __rsub__(self, o):
        return self.nm.op("SUBTRACT", o, self)

    def __mul__(self, o):
        return self.nm.op("MULTIPLY", self, o)

    def __rmul__(self, o):
        return self.nm.op("MULTIPLY", o, self)

    def __truediv__(self, o):
        return self.nm.op("DIVIDE", self, o)

    def __rtruediv__(self, o):
        return self.nm.op("DIVIDE", o, self)

    def __pow__(self, o):
        return self.nm.op("POWER", self, o)

    def __neg__(self):
        return self.nm.op("MULTIPLY", self, -1.0)


def _identity(operation, args):
    """x + 0, x - 0, x * 1, x / 1 are x and x * 0 is 0: no node needed."""
    if len(args) != 2:
        return None
    a, b = args
    const_a, const_b = not isinstance(a, Expr), not isinstance(b, Expr)
    if operation in ("ADD", "SUBTRACT") and const_b and b == 0:
        return a
    if operation == "ADD" and const_a and a == 0:
        return b
    if operation in ("MULTIPLY", "DIVIDE") and const_b and b == 1:
        return a
    if operation == "MULTIPLY" and const_a and a == 1:
        return b
    if operation == "MULTIPLY" and ((const_a and a == 0) or (const_b and b == 0)):
        return 0.0
    return None


class NodeMath(MathBase):
    """Math primitives as Geometry Nodes Math nodes in ``tree``."""

    def __init__(self, tree: bpy.types.NodeTree):
        self.tree = tree
        self.count = 0
        # the same operation on the same inputs reuses its node: formulas repeat
        # subexpressions a lot, and Blender's cost per added node grows with the tree
        self.known = {}

    def node(self, kind: str) -> bpy.types.Node:
        node = self.tree.nodes.new(kind)
        # a plain grid keeps the group readable if an artist opens it
        node.location = (200 * (self.count // 12), -160 * (self.count % 12))
        self.count += 1
        return node

    def feed(self, socket: bpy.types.NodeSocket, value: Value) -> None:
        if isinstance(value, Expr):
            self.tree.links.new(value.socket, socket)
        else:
            socket.default_value = {"BOOLEAN": bool, "INT": int}.get(socket.type, float)(value)

    def op(self, operation: str, *args: Value) -> Value:
        simple = _identity(operation, args)
        if simple is not None:
            return simple
        key = (operation, *((a.socket.as_pointer(),) if isinstance(a, Expr) else ("c", float(a))
                            for a in args))
        if key not in self.known:
            node = self.node("ShaderNodeMath")
            node.operation = operation
            for socket, value in zip(node.inputs, args):
                self.feed(socket, value)
            self.known[key] = Expr(self, node.outputs[0])
        return self.known[key]

    def sin(self, a: Value) -> Value:
        return self.op("SINE", a)

    def cos(self, a: Value) -> Value:
        return self.op("COSINE", a)

    def tan(self, a: Value) -> Value:
        return self.op("TANGENT", a)

    def sqrt(self, a: Value) -> Value:
        return self.op("SQRT", a)

    def abs(self, a: Value) -> Value:
        return self.op("ABSOLUTE", a)

    def floor(self, a: Value) -> Value:
        return self.op("FLOOR", a)

    def exp(self, a: Value) -> Value:
        return self.op("EXPONENT", a)

    def atan2(self, a: Value, b: Value) -> Value:
        return self.op("ARCTAN2", a, b)

    def min(self, a: Value, b: Value) -> Value:
        return self.op("MINIMUM", a, b)

    def max(self, a: Value, b: Value) -> Value:
        return self.op("MAXIMUM", a, b)

    def less(self, a: Value, b: Value) -> Value:
        return self.op("LESS_THAN", a, b)

    def at(self, field: Value, index: Value) -> Value:
        """``field``'s value at point ``index`` of the geometry evaluating it."""
        if not isinstance(field, Expr):
            return field
        node = self.node("GeometryNodeFieldAtIndex")
        node.data_type, node.domain = "FLOAT", "POINT"
        self.feed(node.inputs["Index"], self.floor(index + 0.5))
        self.feed(node.inputs["Value"], field)
        return Expr(self, node.outputs["Value"])

    def _accumulated(self, field):
        key = ("ACCUMULATE", field.socket.as_pointer())
        if key not in self.known:
            node = self.node("GeometryNodeAccumulateField")
            node.data_type, node.domain = "FLOAT", "POINT"
            self.feed(node.inputs["Value"], field)
            self.known[key] = node
        return self.known[key]

    def accumulate(self, field: Expr) -> Expr:
        """Running sum over the points, this one included."""
        return Expr(self, self._accumulated(field).outputs["Leading"])

    def total(self, field: Expr) -> Expr:
        return Expr(self, self._accumulated(field).outputs["Total"])


def interface(tree, kind):
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    for p in kind.params:
        sock = tree.interface.new_socket(
            p.label, in_out="INPUT",
            socket_type="NodeSocketInt" if p.integer else "NodeSocketFloat")
        if not p.integer:
            sock.subtype = p.subtype
        sock.default_value = p.default
        sock.min_value = p.min
        sock.max_value = p.max
        sock.description = p.description


def _store(m, geometry, name, data_type, value):
    node = m.node("GeometryNodeStoreNamedAttribute")
    node.data_type = data_type
    node.domain = "POINT"
    m.tree.links.new(geometry, node.inputs["Geometry"])
    node.inputs["Name"].default_value = name
    m.feed(node.inputs["Value"], value)
    return node.outputs["Geometry"]


def _named(m, name):
    node = m.node("GeometryNodeInputNamedAttribute")
    node.data_type = "FLOAT"
    node.inputs["Name"].default_value = name
    return Expr(m, node.outputs["Attribute"])


def _ports_from_twins(m, geometry):
    """Integer port attributes after the weld. Merge by Distance averages the
    attributes of the vertices it merges; dividing by the averaged on-port
    flag leaves the value of the twins on a port (they agree), so a twin off
    every port does not dilute it, as in ``feature.reference_mesh``."""
    share = m.max(_named(m, ON_PORT_ATTRIBUTE), 1e-3)
    number = m.floor(_named(m, PORT_ATTRIBUTE) / share + 0.5)
    index = m.floor(_named(m, PORT_INDEX_ATTRIBUTE) / share + 0.5) - 1.0
    geometry = _store(m, geometry, PORT_ATTRIBUTE, "INT", number)
    return _store(m, geometry, PORT_INDEX_ATTRIBUTE, "INT", index)


def new_tree(kind: Kind, name: str, objects: tuple[str, ...] = ()
             ) -> tuple[bpy.types.NodeTree, "NodeMath", bpy.types.Node, dict[str, Value]]:
    """A group with the kind's inputs (and Object inputs named ``objects``):
    (tree, NodeMath, group input node, each parameter's clamped value)."""
    tree = bpy.data.node_groups.new(name, "GeometryNodeTree")
    tree[GROUP_VERSION_PROPERTY] = GROUP_VERSION
    interface(tree, kind)
    for label in objects:
        tree.interface.new_socket(label, in_out="INPUT", socket_type="NodeSocketObject")
    m = NodeMath(tree)
    group_in = m.node("NodeGroupInput")
    # Blender holds modifier inputs to a socket's range only softly (a typed
    # value goes past it): clamped here, a value past the range acts as its end
    return tree, m, group_in, {prm.name: m.min(m.max(Expr(m, group_in.outputs[prm.label]),
                                                     prm.min), prm.max)
                               for prm in kind.params}


def placed_grid(m: "NodeMath", nu: Value, nv: Value, position: Callable[[Value, Value], Point]
                ) -> tuple[bpy.types.NodeSocket, Value, Value]:
    """A grid of nu × nv quads (Blender's Grid order, as ``feature.grid_faces``)
    with vertex (i, j) at ``position(i, j)``: (geometry, i, j)."""
    grid = m.node("GeometryNodeMeshGrid")
    m.feed(grid.inputs["Vertices X"], nu + 1)
    m.feed(grid.inputs["Vertices Y"], nv + 1)
    index = Expr(m, m.node("GeometryNodeInputIndex").outputs[0])
    i = m.floor((index + 0.5) / (nv + 1))
    j = index - i * (nv + 1)
    xyz = m.node("ShaderNodeCombineXYZ")
    for socket, value in zip(xyz.inputs, position(i, j)):
        m.feed(socket, value)
    place = m.node("GeometryNodeSetPosition")
    m.tree.links.new(grid.outputs["Mesh"], place.inputs["Geometry"])
    m.tree.links.new(xyz.outputs[0], place.inputs["Position"])
    return place.outputs["Geometry"], i, j


def store_ports_and_weld(m: "NodeMath", geometry: bpy.types.NodeSocket, number: Value, along: Value,
                         weld_flag: Value) -> bpy.types.NodeSocket:
    """The per-vertex attributes ``weld`` reads: port number and index (0
    and -1 off the ports) and whether the vertex welds."""
    geometry = _store(m, geometry, ON_PORT_ATTRIBUTE, "FLOAT", m.min(number, 1.0))
    geometry = _store(m, geometry, PORT_ATTRIBUTE, "FLOAT", number)
    geometry = _store(m, geometry, PORT_INDEX_ATTRIBUTE, "FLOAT", along + 1.0)
    return _store(m, geometry, WELD_ATTRIBUTE, "BOOLEAN", weld_flag)


def weld(m: "NodeMath", geometry: bpy.types.NodeSocket, distance: Value) -> bpy.types.NodeSocket:
    """Merge the weld vertices within ``distance`` and give the survivors
    their twins' ports, as ``feature.weld_grid`` does."""
    merge = m.node("GeometryNodeMergeByDistance")
    m.tree.links.new(geometry, merge.inputs["Geometry"])
    selected = m.node("GeometryNodeInputNamedAttribute")
    selected.data_type = "BOOLEAN"
    selected.inputs["Name"].default_value = WELD_ATTRIBUTE
    m.tree.links.new(selected.outputs["Attribute"], merge.inputs["Selection"])
    m.feed(merge.inputs["Distance"], distance)
    geometry = _ports_from_twins(m, merge.outputs[0])
    for name in (WELD_ATTRIBUTE, ON_PORT_ATTRIBUTE):
        drop = m.node("GeometryNodeRemoveAttribute")
        m.tree.links.new(geometry, drop.inputs["Geometry"])
        drop.inputs["Name"].default_value = name
        geometry = drop.outputs[0]
    return geometry
