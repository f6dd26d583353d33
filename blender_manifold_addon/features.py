"""Feature objects in a Blender scene: create one, set and read its
parameters (the inputs of its Geometry Nodes modifier)."""

import bpy

from .generators import KINDS
from .generators.nodes import group_for

KIND_PROPERTY = "bma_feature"
MODIFIER_NAME = "Manifold Feature"


def kind_of(obj):
    """The feature kind of an object, or None if it is not one of ours."""
    return KINDS.get(obj.get(KIND_PROPERTY)) if obj is not None else None


def modifier(obj):
    return obj.modifiers.get(MODIFIER_NAME)


def _identifiers(tree):
    return {item.name: item.identifier for item in tree.interface.items_tree
            if item.item_type == "SOCKET" and item.in_out == "INPUT"}


def set_params(obj, values):
    """Set modifier inputs by parameter name (values already clamped)."""
    kind, mod = kind_of(obj), modifier(obj)
    ids = _identifiers(mod.node_group)
    for name, value in values.items():
        mod[ids[kind.param(name).label]] = value
    obj.update_tag()


def get_params(obj):
    kind, mod = kind_of(obj), modifier(obj)
    ids = _identifiers(mod.node_group)
    return {p.name: mod[ids[p.label]] for p in kind.params}


def create(kind, values, *, location=(0.0, 0.0, 0.0), collection=None):
    """A new feature object of ``kind`` with parameters ``values``."""
    mesh = bpy.data.meshes.new(kind.label)
    obj = bpy.data.objects.new(kind.label, mesh)
    obj[KIND_PROPERTY] = kind.name
    obj.location = location
    (collection or bpy.context.scene.collection).objects.link(obj)
    mod = obj.modifiers.new(MODIFIER_NAME, "NODES")
    mod.node_group = group_for(kind)
    set_params(obj, kind.values(values))
    return obj
