"""The compatibility layer for Geometry Nodes modifier inputs (``node_inputs``), on
whichever Blender this venv holds: ID properties up to 5.1, RNA properties from 5.2."""

import importlib

import bpy
import pytest

from addon_state import MODULE


@pytest.fixture
def node_inputs(empty_scene):
    return importlib.import_module(f"{MODULE}.bl.node_inputs")


@pytest.fixture
def modifier():
    """A mesh object with a Nodes modifier whose group has a float and an int input."""
    tree = bpy.data.node_groups.new("Probe", "GeometryNodeTree")
    radius = tree.interface.new_socket("Radius", in_out="INPUT", socket_type="NodeSocketFloat")
    radius.min_value, radius.max_value, radius.default_value = 0.25, 4.0, 1.0
    count = tree.interface.new_socket("Count", in_out="INPUT", socket_type="NodeSocketInt")
    count.min_value, count.max_value, count.default_value = 3, 64, 8
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    obj = bpy.data.objects.new("Probe", bpy.data.meshes.new("Probe"))
    bpy.context.scene.collection.objects.link(obj)
    mod = obj.modifiers.new("Probe Nodes", "NODES")
    mod.node_group = tree
    return mod


def ids(node_inputs, mod):
    return node_inputs.identifiers(mod.node_group)


def test_identifiers_are_the_inputs_in_interface_order(node_inputs, modifier):
    assert list(ids(node_inputs, modifier)) == ["Radius", "Count"]


def test_a_new_modifier_reads_the_defaults_and_keeps_what_is_written(node_inputs, modifier):
    radius, count = ids(node_inputs, modifier).values()
    assert node_inputs.read(modifier, radius) == pytest.approx(1.0)
    assert node_inputs.read(modifier, count) == 8
    node_inputs.write(modifier, radius, 2.5)
    node_inputs.write(modifier, count, 17)
    assert node_inputs.read(modifier, radius) == pytest.approx(2.5)
    assert node_inputs.read(modifier, count) == 17
    # what the panel draws holds the same value
    struct, prop = node_inputs.holder(modifier, radius)
    shown = struct[prop[2:-2]] if prop.startswith('["') else getattr(struct, prop)
    assert shown == pytest.approx(2.5)


def test_the_data_path_resolves_to_the_input(node_inputs, modifier):
    obj = modifier.id_data
    radius = ids(node_inputs, modifier)["Radius"]
    node_inputs.write(modifier, radius, 3.0)
    assert obj.path_resolve(node_inputs.data_path(modifier, radius)) == pytest.approx(3.0)


def test_a_driver_on_an_input_sets_it(node_inputs, modifier):
    obj = modifier.id_data
    radius = ids(node_inputs, modifier)["Radius"]
    driver = obj.driver_add(node_inputs.data_path(modifier, radius)).driver
    driver.type = "SCRIPTED"
    var = driver.variables.new()
    var.name, var.type = "x", "SINGLE_PROP"
    var.targets[0].id_type, var.targets[0].id, var.targets[0].data_path = "OBJECT", obj, "location.x"
    driver.expression = "x * 2"
    obj.location.x = 1.5
    bpy.context.view_layer.update()
    assert node_inputs.read(modifier, radius) == pytest.approx(3.0)
    assert driver.is_valid


def slider_range(struct, prop):
    """The soft range Blender's slider for the input offers."""
    if prop.startswith('["'):
        ui = struct.id_properties_ui(prop[2:-2]).as_dict()
        return ui["soft_min"], ui["soft_max"]
    rna = struct.bl_rna.properties[prop]
    return rna.soft_min, rna.soft_max


def test_the_slider_offers_the_sockets_range(node_inputs, modifier):
    radius, count = ids(node_inputs, modifier).values()
    assert slider_range(*node_inputs.holder(modifier, radius)) == pytest.approx((0.25, 4.0))
    assert slider_range(*node_inputs.holder(modifier, count)) == (3, 64)


def test_shown_lists_each_input_once_with_its_label(node_inputs, modifier):
    assert [label for label, *_ in node_inputs.shown(modifier)] == ["Radius", "Count"]
    assert node_inputs.shown(None) == []


def test_an_unknown_input_is_a_key_error_naming_the_object(node_inputs, modifier):
    assert node_inputs.holder(modifier, "Socket_99") is None
    with pytest.raises(KeyError, match="Probe.*Socket_99"):
        node_inputs.read(modifier, "Socket_99")
