"""Every sculpture alike, and deletions noticed, as an artist meets them: a sculpture Make
Printable made rebuilds live and has its connector tools; a deleted result or connector is
said at once and never built around silently; Select Problem only where there is an object
to select. Each test failed before ``model.sculpture`` decided these in one place."""

import bmesh
import bpy
import numpy as np
import pytest

from addon_state import building
from test_print_ui import moebius_band
from test_sculpture import load, tube
from test_ui_live_export import draw, texts


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("services.connect"), load("model.features"), load("generators").KINDS


@pytest.fixture
def band(empty_scene):
    """A hand-made Möbius band made printable (level 1), with its sculpture."""
    obj = moebius_band(segments=16)
    assert bpy.ops.object.manifold_make_printable(levels=1, thickness_mm=2.0) == {"FINISHED"}
    return obj, load("model.sculpture").of_object(obj)


def result_vertices(coll):
    mesh = load("model.sculpture").settings(coll).result.data
    co = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def test_a_make_printable_sculpture_rebuilds_live(band):
    obj, coll = band
    live, sculpture = load("services.live"), load("model.sculpture")
    assert sculpture.settings(coll).live and live.enabled()
    before = result_vertices(coll)
    obj.data.vertices[0].co.z += 0.2  # the artist's mesh is the connector
    obj.data.update()
    bpy.context.view_layer.update()
    assert live.rebuild_pending() == [coll]
    assert not np.array_equal(result_vertices(coll), before)
    sculpture.settings(coll).thickness_mm = 3.0
    live.on_settings_change()
    bpy.context.view_layer.update()
    assert live.rebuild_pending() == [coll]
    assert sculpture.settings(coll).last_error == ""


def test_a_make_printable_sculptures_connector_has_its_tools(band):
    """Its connector is the artist's band: Anchor, Make Facet and Move Seam Here reach it,
    and the seam of the single-sided band moves where the artist picks."""
    obj, coll = band
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    bm = bmesh.from_edit_mesh(obj.data)
    bm.faces.ensure_lookup_table()
    for f in bm.faces:
        f.select_set(f.index in (4, 5))
    bmesh.update_edit_mesh(obj.data)
    assert bpy.ops.object.manifold_anchor_selected.poll()
    assert bpy.ops.object.manifold_make_facet.poll()
    assert bpy.ops.object.manifold_move_seam() == {"FINISHED"}
    assert obj.mode == "EDIT"
    bpy.ops.object.mode_set(mode="OBJECT")


def test_a_deleted_result_is_never_called_printable(mods):
    sculpture = mods[0]
    ui = load("ui.panels")
    coll, low, _ = tube(mods)
    bpy.context.view_layer.objects.active = low
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    assert bpy.ops.object.manifold_print_checks() == {"FINISHED"}
    assert texts(draw(ui.VIEW3D_PT_manifold_checks))[:2] == ["Printable", "Yes"]
    result = sculpture.result_of(coll)
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj == result)
    assert bpy.ops.object.delete() == {"FINISHED"}
    bpy.context.view_layer.objects.active = low
    shown = texts(draw(ui.VIEW3D_PT_manifold_checks))
    assert shown[0] == "The result object was deleted: build to make it again"
    assert shown[shown.index("Printable") + 1] == "Not checked"
    assert "Changed since these print checks: run them again" in shown


def test_a_deleted_connector_is_never_left_out_of_a_build(mods):
    """Delete (X) only unlinks the connector: a build must not go on without its faces. The
    build refuses saying so (live rebuild shows that); Build makes it again from its kept
    mesh, anchors and all, and the band is in the solid."""
    sculpture = mods[0]
    coll, low, _ = tube(mods)
    building().build(coll)
    s = sculpture.settings(coll)
    name = s.connector.name
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj == s.connector)
    assert bpy.ops.object.delete() == {"FINISHED"}
    assert sculpture.missing_connector(coll) == name
    with pytest.raises(building().BuildError, match=f"{name} was deleted"):
        building().build(coll)
    bpy.context.view_layer.objects.active = low
    shown = texts(draw(load("ui.panels").VIEW3D_PT_manifold_checks))
    assert f"{name} was deleted" in " ".join(shown)
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    assert sculpture.connector_of(coll) is not None and sculpture.missing_connector(coll) is None
    report = sculpture.report_of(coll)
    assert report.components == 1  # the band joins the funnels


def test_select_problem_only_where_there_is_an_object_to_select(mods):
    sculpture = mods[0]
    op = bpy.ops.object.manifold_select_problem
    coll = sculpture.new("Empty")
    bpy.context.view_layer.active_layer_collection = \
        bpy.context.view_layer.layer_collection.children[coll.name]
    with pytest.raises(building().BuildError, match="nothing to build"):
        building().build(coll)  # an error of the whole sculpture, at no object
    assert sculpture.problem_of(coll).object is None
    assert not op.poll()
    # a problem at an object the artist has since deleted
    coll, low, high = tube(mods)
    low.location.z = 5.0  # pulls the band's anchors far apart: the build fails at the connector
    bpy.context.view_layer.update()
    s = sculpture.settings(coll)
    s.thickness_mm = 400.0  # a wall thicker than the sculpture: the checks fail, naming faces
    building().build(coll)
    problem = sculpture.problem_of(coll)
    assert problem is not None and problem.object is not None
    bpy.context.view_layer.objects.active = low
    assert op.poll()
    gone = bpy.data.objects[problem.object]
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj == gone)
    bpy.context.view_layer.objects.active = high if gone != high else low
    assert bpy.ops.object.delete() == {"FINISHED"}
    assert not op.poll()
