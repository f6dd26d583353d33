"""A rim's curve in Blender: the curve object the artist edits with Blender's
own curve tools drives the rim live (edit mode included), the rim stays the
numpy reference of the values the curve gives, keeps its topology, and a bad
curve, or none, gives a named problem and a valid rim."""

import importlib

import bpy
import numpy as np
import pytest

from addon_state import MODULE, building

RIMS = ["rim", "twisted_rim", "free_rim"]


def load(name):
    return importlib.import_module(f"{MODULE}.{name}")


@pytest.fixture
def m(empty_scene):
    """The add-on's modules, as Blender imported them."""
    class Modules:
        features = load("model.features")
        rim_curve = load("model.rim_curve")
        kinds = load("generators").KINDS
        rim = load("generators.rim")
        feature = load("generators.feature")
        blender_mesh = load("bl.mesh")
        classify = staticmethod(load("core.topology").classify)
        validate = staticmethod(load("core.validate").validate)
    return Modules


def make(m, name, **values):
    obj = m.features.create(m.kinds[name], values, location=(1.0, -2.0, 0.5))
    obj.rotation_euler = (0.3, 0.0, 0.7)
    return obj


def curve_points(curve):
    spline = curve.data.splines[0]
    co = np.empty(4 * len(spline.points))
    spline.points.foreach_get("co", co)
    return co.reshape(-1, 4)


def select_only(obj):
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def edit_points(curve, indices):
    """Curve in Edit Mode with just these points selected, as a click would."""
    if curve.mode != "EDIT":
        if bpy.context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        select_only(curve)
        assert bpy.ops.object.mode_set(mode="EDIT") == {"FINISHED"}
    bpy.ops.curve.select_all(action="DESELECT")
    for k in indices:
        curve.data.splines[0].points[k].select = True


def assert_follows_reference(m, obj):
    """The evaluated rim is the numpy reference of its modifier inputs, in world space,
    with the kind's topology."""
    kind = m.features.kind_of(obj)
    values = m.features.get_params(obj)
    got = m.blender_mesh.evaluated_feature(obj)
    want = m.feature.reference_mesh(kind, values)
    world = np.array(obj.matrix_world)
    expected = want.mesh.vertices @ world[:3, :3].T + world[:3, 3]
    assert np.abs(got.mesh.vertices - expected).max() < 2e-5 * values["radius"]
    assert np.array_equal(got.mesh.corner_verts, want.mesh.corner_verts)
    assert np.array_equal(got.port, want.port)
    summary = m.classify(m.validate(got.mesh)[0]).summary()
    for key, value in kind.topology.items():
        assert summary[key] == value, key
    return got


@pytest.mark.parametrize("name", RIMS)
def test_each_rim_gets_its_curve_a_periodic_cubic_b_spline(m, name):
    obj = make(m, name, turn_2=0.1, out_5=1.3)
    curve = m.rim_curve.curve_object(obj)
    assert curve.parent is obj and tuple(curve.users_collection) == tuple(obj.users_collection)
    assert all(all(getattr(curve, lock)) for lock in m.rim_curve.LOCKS)
    assert np.allclose(np.array(curve.matrix_world), np.array(obj.matrix_world))
    (spline,) = curve.data.splines
    assert (spline.type, spline.order_u, spline.use_cyclic_u, spline.use_endpoint_u,
            spline.use_bezier_u) == ("NURBS", 4, True, False, False)
    values = m.features.get_params(obj)
    co = curve_points(curve)
    assert np.allclose(co[:, 3], 1.0)
    spec = m.rim_curve.SPECS[name]
    assert np.allclose(co[:, :3], m.rim.control_points(m.feature.NumpyMath(), values, spec),
                       atol=1e-6)
    drivers = m.rim_curve.drivers(obj, m.features.input_paths(obj))
    assert len(drivers) == 3 * spec.count
    # simple expressions run without Python: no auto-run needed, nor the add-on
    assert all(d is not None and d.is_valid and d.is_simple_expression for d in drivers)
    assert m.features.problems(obj) == []
    assert_follows_reference(m, obj)


@pytest.mark.parametrize("name", RIMS)
def test_moving_a_curve_point_in_edit_mode_moves_the_rim(m, name):
    obj = make(m, name)
    kind = m.kinds[name]
    curve = m.rim_curve.curve_object(obj)
    before = m.blender_mesh.evaluated_feature(obj).mesh.vertices
    edit_points(curve, [2])
    assert bpy.ops.transform.translate(value=(0.15, -0.1, 0.2)) == {"FINISHED"}
    # live, still in Edit Mode: the inputs are the curve's points, the mesh their reference
    values = m.features.get_params(obj)
    from_curve = kind.values(m.rim.point_values(curve_points(curve)[:, :3], values["radius"]))
    assert values == pytest.approx({**values, **from_curve}, abs=1e-6)
    assert values["turn_3"] != pytest.approx(0.0, abs=1e-3)
    moved = assert_follows_reference(m, obj).mesh.vertices
    assert not np.allclose(moved, before)
    assert m.features.problems(obj) == []
    bpy.ops.object.mode_set(mode="OBJECT")
    assert np.allclose(m.blender_mesh.evaluated_feature(obj).mesh.vertices, moved)


@pytest.mark.parametrize("name", RIMS)
def test_setting_parameters_moves_the_curve(m, name):
    obj = make(m, name)
    curve = m.rim_curve.curve_object(obj)
    m.features.set_params(obj, {"radius": 2.0, "out_2": 1.3, "turn_4": -0.2, "width": 0.2})
    values = m.features.get_params(obj)
    assert values["radius"] == pytest.approx(2.0)
    assert values["out_2"] == pytest.approx(1.3, abs=1e-6)
    assert values["turn_4"] == pytest.approx(-0.2, abs=1e-6)
    assert np.allclose(curve_points(curve)[:, :3],
                       m.rim.control_points(m.feature.NumpyMath(), values,
                                            m.rim_curve.SPECS[name]), atol=1e-5)
    assert_follows_reference(m, obj)


def test_a_point_pulled_out_of_range_is_named_and_held_at_its_limit(m):
    obj = make(m, "rim")
    curve = m.rim_curve.curve_object(obj)
    edit_points(curve, [2])
    # point 3 (at 90°, 0.96 from the axis) dragged out past point 4 (at 135°): the
    # curve crosses itself
    assert bpy.ops.transform.translate(value=(-1.8, -0.4, 0.0), orient_type="LOCAL") == \
        {"FINISHED"}
    found = m.features.problems(obj)
    assert found[0].startswith("Rim: the curve doubles back near point 3")
    assert any(p.startswith("Rim: point 3 is") and "from the axis" in p for p in found)
    values = m.features.get_params(obj)
    assert values["out_3"] == pytest.approx(1.4) and values["turn_3"] == pytest.approx(
        m.rim.TURN_LIMIT)
    assert_follows_reference(m, obj)  # a valid rim, held at the limits
    # Snap Curve to Rim puts the curve where the rim holds it
    assert bpy.ops.object.manifold_snap_rim_curve() == {"FINISHED"}
    assert m.features.problems(obj) == []
    assert np.allclose(curve_points(curve)[:, :3],
                       m.rim.control_points(m.feature.NumpyMath(), values), atol=1e-5)


def test_a_curve_with_a_point_deleted_is_named_and_the_rim_stays_valid(m):
    obj = make(m, "twisted_rim")
    curve = m.rim_curve.curve_object(obj)
    edit_points(curve, [5])
    assert bpy.ops.curve.delete(type="VERT") == {"FINISHED"}
    assert m.features.problems(obj) == [
        "Twisted Rim: its curve has 7 control points; a rim's curve has exactly 8 "
        "(subdividing or deleting points changes the count)"]
    assert_follows_reference(m, obj)
    assert bpy.ops.object.manifold_snap_rim_curve() == {"FINISHED"}
    assert len(curve.data.splines[0].points) == 8 and m.features.problems(obj) == []


def test_other_curve_settings_are_named(m):
    obj = make(m, "rim")
    spline = m.rim_curve.curve_object(obj).data.splines[0]
    spline.use_endpoint_u = True
    spline.points[3].co[3] = 2.0
    assert m.features.problems(obj) == [
        "Rim: its curve must be a cyclic NURBS spline of order 4 with Endpoint and Bézier "
        "off (it is Nurbs, order 4, cyclic, Endpoint on)",
        "Rim: point 4 has weight 2; the rim takes every weight as 1"]


def test_deleting_the_curve_keeps_the_rim_and_edit_curve_brings_it_back(m, tmp_path):
    obj = make(m, "rim", up_2=0.3)
    before = m.blender_mesh.evaluated_feature(obj).mesh.vertices
    select_only(m.rim_curve.curve_object(obj))
    assert bpy.ops.object.delete() == {"FINISHED"}
    assert m.rim_curve.curve_object(obj) is None
    assert m.features.problems(obj) == [
        "Rim: its curve object was deleted; the rim keeps the curve's last shape"]
    # the rim keeps the curve's data, which is saved with the file
    path = str(tmp_path / "rim.blend")
    assert bpy.ops.wm.save_as_mainfile(filepath=path) == {"FINISHED"}
    assert bpy.ops.wm.open_mainfile(filepath=path) == {"FINISHED"}
    obj = bpy.data.objects["Rim"]
    assert np.allclose(m.blender_mesh.evaluated_feature(obj).mesh.vertices, before, atol=1e-6)
    select_only(obj)
    assert bpy.ops.object.manifold_edit_rim_curve() == {"FINISHED"}
    curve = bpy.context.active_object
    assert curve.mode == "EDIT" and curve is m.rim_curve.curve_object(obj)
    assert m.features.problems(obj) == []
    bpy.ops.object.mode_set(mode="OBJECT")


def test_free_control_points_gives_the_sliders_back(m):
    obj = make(m, "rim", out_1=1.1)
    name = m.rim_curve.curve_object(obj).name
    select_only(bpy.data.objects[name])
    assert bpy.ops.object.manifold_free_rim_curve() == {"FINISHED"}
    assert m.rim_curve.curve_data(obj) is None and name not in bpy.data.objects
    assert name not in bpy.data.curves
    assert m.rim_curve.drivers(obj, m.features.input_paths(obj)) == [None] * 24
    assert bpy.context.active_object is obj
    assert m.features.get_params(obj)["out_1"] == pytest.approx(1.1, abs=1e-6)
    m.features.set_params(obj, {"out_1": 0.9})
    assert m.features.get_params(obj)["out_1"] == pytest.approx(0.9)
    assert m.features.problems(obj) == []
    assert_follows_reference(m, obj)
    # Make Curve links a new one through the current control points
    assert bpy.ops.object.manifold_edit_rim_curve() == {"FINISHED"}
    assert m.features.get_params(obj)["out_1"] == pytest.approx(0.9, abs=1e-6)


def test_the_features_panel_shows_the_rim_while_its_curve_is_edited(m):
    from test_ui_live_export import draw, operators, texts
    panel = load("ui.panels").VIEW3D_PT_manifold_features
    obj = make(m, "rim")
    edit_points(m.rim_curve.curve_object(obj), [2])
    log = draw(panel)
    assert obj.name in texts(log)
    assert {"object.manifold_edit_rim_curve", "object.manifold_free_rim_curve"} <= set(
        operators(log))
    assert "object.manifold_snap_rim_curve" not in operators(log)
    bpy.ops.transform.translate(value=(-1.8, -0.4, 0.0), orient_type="LOCAL")
    log = draw(panel)
    assert any(t.startswith("the curve doubles back near point") for t in texts(log))
    assert "object.manifold_snap_rim_curve" in operators(log)


def test_editing_the_curve_rebuilds_a_live_sculpture(m):
    from test_sculpture import result_points
    sculpture, live = load("model.sculpture"), load("services.live")
    coll = sculpture.new("Sculpture")
    sculpture.settings(coll).levels = 1
    obj = m.features.create(m.kinds["rim"], {"segments": 16}, collection=coll)
    building().build(coll)
    live.remember(coll)
    bpy.context.view_layer.update()
    live.rebuild_pending()
    before = result_points(sculpture, coll).copy()
    edit_points(m.rim_curve.curve_object(obj), [0])
    bpy.ops.transform.translate(value=(0.0, 0.0, 0.3), orient_type="LOCAL")
    bpy.context.view_layer.update()
    assert live.pending() == [coll]
    assert live.rebuild_pending() == [coll]
    assert sculpture.settings(coll).last_error == ""
    after = result_points(sculpture, coll)
    assert len(after) == len(before) and np.abs(after - before).max() > 0.1


def test_batch_sets_a_rims_control_points():
    import json
    import subprocess
    import sys
    from pathlib import Path
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", "--feature",
                          "twisted_rim", "--set", "turn_3=0.2", "--set", "out_4=1.3",
                          "--levels", "1", "--json", "--quiet"],
                         cwd=Path(__file__).resolve().parents[2], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert (report["borders"], report["sides"], report["solid"]["valid"]) == (1, 1, True)


def test_a_sculpture_build_reports_a_rim_that_does_not_follow_its_curve(m):
    sculpture = load("model.sculpture")
    coll = sculpture.new("Rimmed")
    obj = m.features.create(m.kinds["rim"], {}, collection=coll)
    sculpture.settings(coll).levels = 1
    assert building().build(coll).report.data["warnings"] == []
    m.rim_curve.curve_object(obj).data.splines[0].points[3].co[3] = 2.0
    warnings = building().build(coll).report.data["warnings"]
    assert warnings == ["Rim: point 4 has weight 2; the rim takes every weight as 1"]


def test_a_free_rim_whose_curve_doubles_back_stops_the_build_naming_its_points(m):
    """Its wider ranges let the curve cross itself; the build says where and
    keeps the last result, instead of making a broken solid."""
    sculpture = load("model.sculpture")
    coll = sculpture.new("Free")
    obj = m.features.create(m.kinds["free_rim"], {}, collection=coll)
    sculpture.settings(coll).levels = 1
    assert building().build(coll).report.data["solid"]["valid"]
    result = sculpture.settings(coll).result.data
    # points 6 and 7 swap places round the axis: each within ±30° of its own
    points = m.rim_curve.curve_object(obj).data.splines[0].points
    six, seven = tuple(points[5].co), tuple(points[6].co)
    points[5].co, points[6].co = seven, six
    bpy.context.view_layer.update()
    values = m.features.get_params(obj)
    assert abs(values["turn_6"]) < m.kinds["free_rim"].param("turn_6").max
    with pytest.raises(building().BuildError, match="doubles back where control points "
                                                   r"[0-9, ]*\b6, 7\b") as err:
        building().build(coll)
    assert err.value.object_name == "Free Rim"
    assert sculpture.settings(coll).result.data == result
    assert sculpture.settings(coll).last_error.startswith("Free Rim: the curve doubles back")
    assert any("doubles back" in text for text in m.features.problems(obj))


def test_batch_refuses_a_free_rim_that_doubles_back_naming_its_points():
    import subprocess
    import sys
    from pathlib import Path
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", "--feature",
                          "free_rim", "--set", "turn_4=0.45", "--set", "turn_5=-0.45",
                          "--levels", "1", "--quiet"],
                         cwd=Path(__file__).resolve().parents[2], capture_output=True, text=True)
    assert run.returncode == 2
    (line,) = [text for text in run.stderr.splitlines() if text.startswith("error:")]
    assert "free_rim: the curve doubles back where control points" in line
    assert "4, 5" in line
