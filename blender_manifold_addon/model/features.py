"""Feature objects in a Blender scene: create one, set and read its
parameters (the inputs of its Geometry Nodes modifier). A rim or twisted rim
comes with a curve object that drives its control points (``rim_curve``), a
sweep with the curve it follows (``sweep_curve``)."""

import bpy

from ..bl import node_inputs
from . import rim_curve, sweep_curve
from ..generators import KINDS
from ..generators.nodes import group_for
from ..generators.sweep_nodes import CURVE_INPUT
from ..names import KIND_PROPERTY, MODIFIER_NAME



def kind_of(obj):
    """The feature kind of an object, or None if it is not one of ours."""
    return KINDS.get(obj.get(KIND_PROPERTY)) if obj is not None else None


def modifier(obj):
    return obj.modifiers.get(MODIFIER_NAME)


def input_paths(obj):
    """Each parameter's data path on the object (its modifier input)."""
    kind, mod = kind_of(obj), modifier(obj)
    ids = node_inputs.identifiers(mod.node_group)
    return {p.name: node_inputs.data_path(mod, ids[p.label]) for p in kind.params}


def set_params(obj, values):
    """Set modifier inputs by parameter name (values already clamped). On a
    rim whose curve drives its control points, setting them or the radius
    moves the curve's points there, and the drivers take them from it."""
    kind, mod = kind_of(obj), modifier(obj)
    ids = node_inputs.identifiers(mod.node_group)
    for name, value in values.items():
        node_inputs.write(mod, ids[kind.param(name).label], value)
    if rim_curve.curve_data(obj) is not None and not rim_curve.CURVE_PARAMS.isdisjoint(values):
        rim_curve.write(obj, get_params(obj))
    obj.update_tag()


def get_params(obj):
    kind, mod = kind_of(obj), modifier(obj)
    ids = node_inputs.identifiers(mod.node_group)
    return {p.name: node_inputs.read(mod, ids[p.label]) for p in kind.params}


def create(kind, values, *, location=(0.0, 0.0, 0.0), collection=None):
    """A new feature object of ``kind`` with parameters ``values``; a rim's
    curve object goes into the same collection, as the rim's child."""
    mesh = bpy.data.meshes.new(kind.label)
    obj = bpy.data.objects.new(kind.label, mesh)
    obj[KIND_PROPERTY] = kind.name
    obj.location = location
    (collection or bpy.context.scene.collection).objects.link(obj)
    mod = obj.modifiers.new(MODIFIER_NAME, "NODES")
    mod.node_group = group_for(kind)
    set_params(obj, kind.values(values))
    if rim_curve.has_curve(kind):
        rim_curve.link(obj, get_params(obj), input_paths(obj), collection)
    if sweep_curve.has_curve(kind):
        link_sweep_curve(obj, collection)
    return obj


def link_sweep_curve(obj, collection=None):
    """The sweep's curve object (made again if it was deleted), its Curve input set to it."""
    mod = modifier(obj)
    identifier = node_inputs.identifiers(mod.node_group)[CURVE_INPUT]
    return sweep_curve.link(obj, mod, identifier, collection)


def errors(obj):
    """Why a feature cannot be built as its inputs say, in words naming the
    feature (a free rim whose curve doubles back, ...)."""
    kind, values = kind_of(obj), get_params(obj)
    found = kind.errors(values)
    if sweep_curve.has_curve(kind):  # a sweep too wide for its curve's bend, ...
        found += sweep_curve.errors(obj, values)
    return [f"{obj.name}: {e}" for e in found]


def problems(obj):
    """What keeps a feature from being what its inputs say, in words naming
    the feature and where (a rim's curve out of the rim's range, ...): its
    ``errors`` first."""
    found = errors(obj)
    if rim_curve.has_curve(kind_of(obj)):
        found += rim_curve.problems(obj, get_params(obj)["radius"])
    return found
