"""The artist's workflow in states the happy path never reaches (issue 11):
Edit Mode, bad bridges, deleted objects, stale or failing results, other
sculptures' features. Each test is one defect that once printed a traceback,
wrote an untrue file or left Blender in an inconsistent mode."""

import json
from types import SimpleNamespace

import bmesh
import bpy
import numpy as np
import pytest

from test_sculpture import funnel, load, tube
from test_ui_live_export import draw, texts
from addon_state import building


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("services.connect"), load("model.features"), load("generators").KINDS


@pytest.fixture
def live(mods):
    module = load("services.live")
    module.rebuild_pending()
    return module


def select(active, *others):
    bpy.context.view_layer.update()  # new objects get their bases (selection) here
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj is active or obj in others)
    bpy.context.view_layer.objects.active = active


def built(mods):
    coll, low, high = tube(mods)
    building().build(coll)
    select(low)
    return coll, low, high


def edit(obj):
    select(obj)
    bpy.ops.object.mode_set(mode="EDIT")
    return bmesh.from_edit_mesh(obj.data)


def modes():
    return {o.name: o.mode for o in bpy.data.objects if o.mode != "OBJECT"}


# ---------------------------------------------------------------- 1, 2: Edit Mode

def test_live_rebuild_waits_while_the_connector_is_edited(live, mods):
    sculpture, _, features, _ = mods
    coll, low, _ = built(mods)
    conn = sculpture.settings(coll).connector
    bm = edit(conn)
    bm.verts.ensure_lookup_table()
    bm.verts[0].co.z += 0.1
    bmesh.update_edit_mesh(conn.data)
    bpy.context.view_layer.update()
    features.set_params(low, {"top_radius": 1.1})  # a feature changed meanwhile too
    bpy.context.view_layer.update()
    assert live.pending() == [] and live.rebuild_pending() == []
    bpy.ops.object.mode_set(mode="OBJECT")
    bpy.context.view_layer.update()
    assert live.rebuild_pending() == [coll]
    assert sculpture.settings(coll).last_error == ""


def test_a_build_of_an_edited_connector_refuses_outside_the_operator(mods):
    sculpture = mods[0]
    coll, _, _ = built(mods)
    edit(sculpture.settings(coll).connector)
    with pytest.raises(building().BuildError, match="is in Edit Mode: leave it"):
        building().build(coll)
    bpy.ops.object.mode_set(mode="OBJECT")


def test_build_and_count_in_connector_edit_mode_take_the_edits_in(mods):
    sculpture = mods[0]
    coll, _, _ = built(mods)
    conn = sculpture.settings(coll).connector
    faces = len(conn.data.polygons)
    bm = edit(conn)
    bm.faces.ensure_lookup_table()
    bm.faces.remove(bm.faces[0])
    bmesh.update_edit_mesh(conn.data)
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    assert conn.mode == "EDIT"
    report = load("model.sculpture").report_of(coll)
    assert report.faces == 2 * 12 * 2 + faces - 1  # two funnels' faces, the band's less one
    assert bpy.ops.object.manifold_count_coinciding() == {"FINISHED"}
    assert conn.mode == "EDIT"
    bpy.ops.object.mode_set(mode="OBJECT")


# ---------------------------------------------------------------- 3, 7: bridges

def test_bridging_a_feature_outside_the_sculpture_asks_to_move_it_in(mods):
    sculpture, _, features, kinds = mods
    coll = sculpture.new("Pair")
    low = funnel(features, kinds, coll, 0.0, segments=8, rings=1)
    loose = funnel(features, kinds, None, 2.5, segments=8, rings=1, bottom_radius=1.5)
    select(low, loose)
    with pytest.raises(RuntimeError, match="is in no sculpture: tick Move Features In"):
        bpy.ops.object.manifold_bridge(port_a="bottom", port_b="top")
    assert sculpture.of_object(loose) is None
    assert bpy.ops.object.manifold_bridge(port_a="bottom", port_b="top", move_in=True) == \
        {"FINISHED"}
    assert sculpture.of_object(loose) == coll
    assert building().build(coll).report.data["components"] == 1


def test_bridging_after_the_connector_was_deleted_makes_it_again_with_its_anchors(mods):
    sculpture = mods[0]
    coll, low, high = tube(mods)
    s = sculpture.settings(coll)
    band = len(s.connector.data.vertices)
    bpy.data.objects.remove(s.connector)
    assert s.connector is None
    select(high, low)
    assert bpy.ops.object.manifold_bridge(port_a="bottom", port_b="top", use_arcs=True,
                                          start_a=0, count_a=2, start_b=0,
                                          count_b=2) == {"FINISHED"}
    conn = s.connector
    assert conn is not None and conn.name in coll.objects
    assert len(conn.data.vertices) == band + 4
    anchors = sculpture.read_anchors(conn.data)
    assert set(anchors.feature[:band].tolist()) == {low["bma_uid"], high["bma_uid"]}


@pytest.mark.parametrize("options, message", [
    (dict(port_a="top", port_b="top"), "cannot be bridged to itself"),
    (dict(port_a="bottom", port_b="top", use_arcs=True, count_a=13), "has 12 vertices"),
    (dict(port_a="bottom", port_b="top", use_arcs=True, start_b=12), "has 12 vertices"),
])
def test_a_bridge_that_could_never_build_is_refused(mods, options, message):
    sculpture = mods[0]
    coll, low, high = built(mods)
    select(high, low) if options["port_a"] == "bottom" else select(low)
    before = len(sculpture.settings(coll).connector.data.vertices)
    with pytest.raises(RuntimeError, match=message):
        bpy.ops.object.manifold_bridge(**options)
    assert len(sculpture.settings(coll).connector.data.vertices) == before


def test_a_second_band_between_the_same_ports_is_refused(mods):
    coll, low, high = built(mods)
    select(high, low)  # the tube's band joins low's top to high's bottom already
    with pytest.raises(RuntimeError, match="already has a band along 12 of these edges"):
        bpy.ops.object.manifold_bridge(port_a="top", port_b="bottom")
    with pytest.raises(RuntimeError, match="already has a band along 2 of these edges"):
        bpy.ops.object.manifold_bridge(port_a="bottom", port_b="bottom", use_arcs=True,
                                       count_a=3, count_b=3)
    # arcs of ports that are still free are fine
    assert bpy.ops.object.manifold_bridge(port_a="bottom", port_b="top", use_arcs=True,
                                          count_a=3, count_b=3) == {"FINISHED"}


# ---------------------------------------------------------------- 4, 5: the truth

@pytest.fixture
def stl(tmp_path):
    return tmp_path / "out.stl"


def export(stl, **options):
    return bpy.ops.export_mesh.manifold_stl(filepath=str(stl), **options)


def test_export_refuses_the_result_of_an_earlier_build_after_a_failed_one(mods, stl):
    sculpture, connect, _, _ = mods
    coll, _, _ = built(mods)
    conn = sculpture.settings(coll).connector
    pts = np.array([(5.0, 0, 0), (6.0, 0, 0), (5.0, 1, 0), (4.0, 0, 0), (5.0, -1, 0)])
    connect.append_faces(conn, pts, [[0, 1, 2], [0, 3, 4]],
                         (np.zeros(5, np.int64), np.zeros(5, np.int64), np.zeros(5)))
    with pytest.raises(RuntimeError, match="Build Printable Solid|NonManifoldVertex"):
        bpy.ops.object.manifold_build()
    with pytest.raises(RuntimeError, match="The last build of Tube failed"):
        export(stl)
    assert not stl.exists()
    assert export(stl, anyway=True) == {"FINISHED"} and stl.exists()


def test_export_refuses_a_result_that_failed_its_print_checks(mods, stl):
    sculpture = mods[0]
    coll, _, _ = built(mods)
    sculpture.settings(coll).thickness_mm = 40.0
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    with pytest.raises(RuntimeError, match="failed its print checks"):
        export(stl)
    assert not stl.exists()


def test_export_refuses_a_result_its_sculpture_changed_since(mods, stl):
    _, _, features, _ = mods
    coll, low, _ = built(mods)
    assert export(stl) == {"FINISHED"}
    stl.unlink()
    features.set_params(low, {"top_radius": 1.1})
    with pytest.raises(RuntimeError, match="Tube changed since its result was built"):
        export(stl)
    assert not stl.exists()
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    assert export(stl) == {"FINISHED"}


def test_the_checks_panel_claims_printable_only_for_what_was_checked(mods, live):
    sculpture, _, features, _ = mods
    ui = load("ui.panels")
    coll, low, high = tube(mods)
    select(low)
    never = texts(draw(ui.VIEW3D_PT_manifold_checks))
    assert "Not built yet: nothing checked" in never and "Yes" not in never
    assert not bpy.ops.object.manifold_select_problem.poll()

    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    assert texts(draw(ui.VIEW3D_PT_manifold_checks))[:2] == ["Printable", "Yes"]

    features.set_params(low, {"top_radius": 1.1})
    bpy.context.view_layer.update()
    changed = texts(draw(ui.VIEW3D_PT_manifold_checks))
    assert changed[0].startswith("Changed since this build") and "Yes" not in changed

    bpy.data.objects.remove(high)
    with pytest.raises(RuntimeError):
        bpy.ops.object.manifold_build()
    failed = texts(draw(ui.VIEW3D_PT_manifold_checks))
    assert failed[0].startswith("The last build failed") and "Yes" not in failed
    assert "From an earlier build: the last one failed" in failed


@pytest.mark.parametrize("deleted", ["feature", "connector", "every feature"])
def test_deleting_a_built_sculptures_object_ends_its_printable_claim(mods, live, deleted):
    """Delete (X) after Build: the depsgraph update that follows (the event loop
    runs it before the panels redraw) marks the sculpture changed, so the panel
    no longer calls the old result printable, also when no feature is left."""
    sculpture = mods[0]
    ui = load("ui.panels")
    coll, low, _ = built(mods)
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    assert texts(draw(ui.VIEW3D_PT_manifold_checks))[:2] == ["Printable", "Yes"]
    gone = {"feature": [low], "connector": [sculpture.settings(coll).connector],
            "every feature": sculpture.feature_objects(coll)}[deleted]
    select(*gone)
    assert bpy.ops.object.delete() == {"FINISHED"}
    bpy.context.view_layer.update()
    select(sculpture.result_of(coll))
    shown = texts(draw(ui.VIEW3D_PT_manifold_checks))
    said = f"{coll.name} Connector was deleted" if deleted == "connector" else \
        "Changed since this build"
    assert shown[0].startswith(said) and "Yes" not in shown


def test_a_sculpture_without_features_takes_its_connector_into_edit_mode_quietly(mods, live):
    """Every feature deleted, then the connector edited: the depsgraph handler
    reads no edit-mode mesh data (it has none to read) and prints nothing."""
    sculpture = mods[0]
    coll, _, _ = built(mods)
    select(*sculpture.feature_objects(coll))
    assert bpy.ops.object.delete() == {"FINISHED"}
    bm = edit(sculpture.settings(coll).connector)
    bm.verts.ensure_lookup_table()
    bm.verts[0].co.z += 0.1
    bmesh.update_edit_mesh(sculpture.settings(coll).connector.data)
    bpy.context.view_layer.update()
    assert load("services.live").changed_since_build(coll)
    bpy.ops.object.mode_set(mode="OBJECT")


# ---------------------------------------------------------------- 6, 10: modes, membership

def test_adding_a_feature_from_edit_mode_leaves_edit_mode_first(mods):
    sculpture = mods[0]
    coll, _, _ = built(mods)
    edit(sculpture.settings(coll).connector)
    assert bpy.ops.object.manifold_add_funnel() == {"FINISHED"}
    assert bpy.context.mode == "OBJECT" and modes() == {}


def test_new_sculpture_leaves_another_sculptures_features_where_they_are(mods):
    sculpture = mods[0]
    coll, low, high = built(mods)
    loose = funnel(mods[2], mods[3], None, 6.0, segments=8, rings=1)
    select(loose, low)
    assert bpy.ops.object.manifold_sculpture_new(name="Second") == {"FINISHED"}
    second = bpy.data.collections["Second"]
    assert sculpture.of_object(low) == coll and sculpture.of_object(loose) == second
    assert building().build(coll).report.data["components"] == 1


# ---------------------------------------------------------------- 8, 11: limits, tooltips

def evaluated_points(obj):
    fm = load("bl.mesh").evaluated_feature(obj)
    return fm.mesh.vertices


@pytest.mark.parametrize("name, beyond, end", [("top_radius", -3.0, 0.05),
                                                ("segments", 1000, 128)])
def test_a_feature_input_past_its_range_acts_as_the_end_of_the_range(mods, name, beyond, end):
    _, _, features, kinds = mods
    at_end, past = (funnel(features, kinds, None, segments=12, rings=1) for _ in range(2))
    features.set_params(at_end, {name: end})
    features.set_params(past, {name: beyond})  # as a typed slider value does
    assert features.get_params(past)[name] == beyond
    assert np.array_equal(evaluated_points(past), evaluated_points(at_end))


def test_live_rebuild_skips_a_build_past_the_face_limit(live, mods, prefs):
    sculpture, _, features, _ = mods
    coll, low, _ = built(mods)
    faces = load("model.sculpture").report_of(coll).solid.faces
    prefs.live_face_limit = 1000
    features.set_params(low, {"top_radius": 1.1})
    bpy.context.view_layer.update()
    assert live.rebuild_pending() == [coll]
    error = sculpture.settings(coll).last_error
    assert "would have about" in error and "press Build" in error
    assert load("model.sculpture").report_of(coll).solid.faces == faces  # nothing built
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    assert sculpture.settings(coll).last_error == ""


def test_preferences_and_sculptures_name_and_bound_their_settings_alike(prefs, mods):
    settings = mods[0].SculptureSettings.bl_rna.properties
    mine = prefs.bl_rna.properties
    for pref, setting in (("subdivision_levels", "levels"), ("thickness_mm", "thickness_mm")):
        assert mine[pref].name == settings[setting].name
        assert mine[pref].hard_max == settings[setting].hard_max


def test_each_example_menu_entry_tells_its_own_example(mods):
    op = load("operators.examples").OBJECT_OT_manifold_add_example
    items = load("operators.examples").EXAMPLE_ITEMS
    texts = {op.description(bpy.context, SimpleNamespace(example=name)) for name, _, _ in items}
    assert texts == {description for _, _, description in items} and len(texts) == len(items)


@pytest.mark.parametrize("operator, reason", [
    ("object.manifold_build", "Select an object of a sculpture"),
    ("object.manifold_bridge", "Make a feature active"),
    ("object.manifold_anchor_selected", "Select an object of a sculpture"),
    ("object.manifold_select_problem", "Select an object of a sculpture"),
    ("export_mesh.manifold_stl", "Select an object of a sculpture"),
    ("object.manifold_edit_rim_curve", "Select a rim or twisted rim"),
    ("object.manifold_edit_sweep_curve", "Select a sweep, or its curve"),
])
def test_a_disabled_operator_says_why(mods, operator, reason):
    category, name = operator.split(".")
    with pytest.raises(RuntimeError, match=reason):
        getattr(getattr(bpy.ops, category), name)()


def test_connector_tools_outside_its_edit_mode_say_how_to_get_there(mods):
    built(mods)
    with pytest.raises(RuntimeError, match="Edit the sculpture's connector: select it and press Tab"):
        bpy.ops.object.manifold_make_facet()


def test_a_sculpture_in_a_scaled_metric_scene_prints_at_the_scenes_scale(mods):
    units = bpy.context.scene.unit_settings
    units.system, units.scale_length = "METRIC", 0.01  # a unit is a centimetre
    assert mods[0].settings(mods[0].new("Scaled")).mm_per_unit == pytest.approx(10.0)
    units.scale_length = 1.0  # Blender's default: the add-on's own default scale
    assert mods[0].settings(mods[0].new("Plain")).mm_per_unit == 25.0


def test_a_failed_print_check_says_where_select_problem_points(mods):
    sculpture = mods[0]
    ops = load("operators.sculpt")
    coll, _, _ = built(mods)
    sculpture.settings(coll).thickness_mm = 40.0
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    problem = sculpture.settings(coll).last_problem
    assert problem and ops.where_problem(coll) == \
        f" (Select Problem shows it on {json.loads(problem)['object']})"


def test_a_reloaded_file_knows_which_results_are_out_of_date(mods, tmp_path):
    sculpture, _, features, _ = mods
    ui = load("ui.panels")
    path = str(tmp_path / "two.blend")
    built(mods)
    stale, _, _ = tube(mods)  # a second sculpture, "Tube.001", changed after its build
    building().build(stale)
    features.set_params(sculpture.feature_objects(stale)[0], {"top_radius": 1.1})
    assert bpy.ops.wm.save_as_mainfile(filepath=path) == {"FINISHED"}
    assert bpy.ops.wm.open_mainfile(filepath=path) == {"FINISHED"}
    for name, printable in (("Tube", "Yes"), ("Tube.001", "Not checked")):
        coll = bpy.data.collections[name]
        select(sculpture.feature_objects(coll)[0])
        shown = texts(draw(ui.VIEW3D_PT_manifold_checks))
        assert shown[shown.index("Printable") + 1] == printable


def test_adding_an_example_from_edit_mode_leaves_edit_mode_first(mods):
    sculpture = mods[0]
    coll, _, _ = built(mods)
    edit(sculpture.settings(coll).connector)
    assert bpy.ops.object.manifold_add_example(example="moebius_rim_sculpture",
                                               build=False) == {"FINISHED"}
    assert bpy.context.mode == "OBJECT" and modes() == {}


def test_a_connector_and_result_deleted_in_the_viewport_come_back_with_build(mods):
    """Delete (X) only unlinks an object a setting still points at: Build makes the
    connector again from its kept mesh (never builds without it: see
    test_every_sculpture.py), and the result it writes into a deleted result object
    comes back into view."""
    sculpture = mods[0]
    coll, _, _ = built(mods)
    s = sculpture.settings(coll)
    select(s.connector)
    assert bpy.ops.object.delete() == {"FINISHED"}
    select(s.result)
    assert bpy.ops.object.delete() == {"FINISHED"}
    select(sculpture.feature_objects(coll)[0])
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    report = load("model.sculpture").report_of(coll)
    assert report.components == 1 and s.connector.name in coll.objects  # the band is back
    assert s.result.name in coll.objects
