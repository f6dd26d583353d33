"""The inputs of a Geometry Nodes modifier, read, written, drawn and driven the
same way on every Blender the add-on supports.

Where the values live changed in Blender 5.2. Before, a modifier keeps each
input as an ID property named by the socket's identifier, ``mod["Socket_2"]``.
From 5.2 on they are RNA properties, ``mod.properties.inputs.Socket_2.value``
(with ``type`` and ``attribute_name`` beside it), and the ID-property access
raises ``TypeError``. Which of the two a modifier has is asked of the modifier
itself (does it have ``properties``), not of the version number, so the rest of
the add-on never knows.
"""

import bpy


def identifiers(tree) -> dict:
    """Each input socket's identifier by its name, in interface order."""
    return {item.name: item.identifier for item in tree.interface.items_tree
            if item.item_type == "SOCKET" and item.in_out == "INPUT"}


def _inputs(mod):
    """The 5.2+ inputs struct, or None where inputs are ID properties."""
    properties = getattr(mod, "properties", None)
    return None if properties is None else properties.inputs


def holder(mod, identifier):
    """(struct, property) holding the input: ``getattr``/``setattr`` on the pair
    read and write it, ``layout.prop(struct, property)`` draws it. None if the
    modifier does not have that input (yet)."""
    inputs = _inputs(mod)
    if inputs is None:
        return (mod, f'["{identifier}"]') if identifier in mod.keys() else None
    item = getattr(inputs, identifier, None)
    return None if item is None else (item, "value")


def _holder(mod, identifier):
    found = holder(mod, identifier)
    if found is None:
        raise KeyError(f"{mod.id_data.name}: modifier '{mod.name}' has no input {identifier}")
    return found


def read(mod, identifier):
    struct, prop = _holder(mod, identifier)
    return struct[identifier] if struct is mod else getattr(struct, prop)


def write(mod, identifier, value):
    struct, prop = _holder(mod, identifier)
    if struct is mod:
        mod[identifier] = value
    else:
        setattr(struct, prop, value)


def data_path(mod, identifier) -> str:
    """The input's data path from the object, for drivers and keyframes."""
    base = f'modifiers["{bpy.utils.escape_identifier(mod.name)}"]'
    if _inputs(mod) is None:
        return f'{base}["{identifier}"]'
    return f"{base}.properties.inputs.{identifier}.value"


def shown(mod):
    """(label, struct, property) of each input the modifier has, in interface
    order, for ``layout.prop(struct, property, text=label)``."""
    if mod is None or mod.node_group is None:
        return []
    found = ((name, holder(mod, identifier)) for name, identifier in identifiers(mod.node_group).items())
    return [(name, *pair) for name, pair in found if pair is not None]
