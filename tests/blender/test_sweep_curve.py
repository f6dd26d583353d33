"""A sweep's curve in Blender: whatever the spline (poly, Bézier, NURBS, open
or cyclic, tilted, of varying radius), the Geometry Nodes sweep is the numpy
sweep of the path Blender evaluates; editing the curve moves the sweep live;
a curve it cannot follow is an error naming the sweep and where."""

import math

import bpy
import numpy as np
import pytest

from addon_state import building
from test_sculpture import load


@pytest.fixture
def m(empty_scene):
    class Modules:
        features = load("model.features")
        sweep_curve = load("model.sweep_curve")
        sweep = load("generators.sweep")
        kind = load("generators").KINDS["sweep"]
        blender_mesh = load("bl.mesh")
        classify = staticmethod(load("core.topology").classify)
        validate = staticmethod(load("core.validate").validate)
    return Modules


def make(m, **values):
    obj = m.features.create(m.kind, dict({"segments": 24}, **values), location=(1.0, -2.0, 0.5))
    obj.rotation_euler = (0.3, 0.0, 0.7)
    return obj


def assert_is_the_numpy_sweep(m, obj):
    values = m.features.get_params(obj)
    path = m.sweep_curve.path(obj)
    got = m.blender_mesh.evaluated_feature(obj)
    want = m.sweep.reference_mesh(values, path)
    world = np.array(obj.matrix_world)
    expected = want.mesh.vertices @ world[:3, :3].T + world[:3, 3]
    assert np.array_equal(got.mesh.corner_verts, want.mesh.corner_verts), values
    assert np.abs(got.mesh.vertices - expected).max() < 2e-5 * 4, values
    assert np.array_equal(got.port, want.port)
    assert np.array_equal(got.port_index, want.port_index)
    s = m.classify(m.validate(got.mesh)[0]).summary()
    assert {k: s[k] for k in ("borders", "sides", "euler")} == \
        m.sweep.topology(values, path.cyclic)
    return got, s


def loop_points(n=12, r=1.6):
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return np.c_[r * np.cos(t), r * np.sin(t), 0.3 * np.sin(2 * t)]


def respline(obj, kind, points, cyclic):
    """Make the sweep's curve one spline of ``kind`` through ``points``."""
    data = load("model.sweep_curve").curve_data(obj)
    data.splines.clear()
    if kind == "BEZIER":
        spline = data.splines.new("BEZIER")
        spline.bezier_points.add(len(points) - 1)
        for bp, co in zip(spline.bezier_points, points):
            bp.co = co
            bp.handle_left_type = bp.handle_right_type = "AUTO"
        spline.resolution_u = 6
    else:
        spline = data.splines.new(kind)
        spline.points.add(len(points) - 1)
        for pt, co in zip(spline.points, points):
            pt.co = (*co, 1.0)
        spline.order_u = 4 if kind == "NURBS" else spline.order_u
        spline.use_endpoint_u = kind == "NURBS" and not cyclic
        spline.resolution_u = 6
    spline.use_cyclic_u = cyclic
    data.update_tag()


def test_a_new_sweep_follows_its_child_curve(m):
    obj = make(m)
    curve = m.sweep_curve.curve_object(obj)
    assert curve.parent is obj and tuple(curve.users_collection) == tuple(obj.users_collection)
    assert all(all(getattr(curve, lock)) for lock in m.sweep_curve.LOCKS)
    assert m.features.errors(obj) == []
    _, s = assert_is_the_numpy_sweep(m, obj)
    assert (s["borders"], s["sides"], s["euler"]) == (1, 2, 1)


@pytest.mark.parametrize("cyclic", [False, True])
def test_a_poly_curve_with_tilt_and_radius_is_swept_as_numpy_does(m, cyclic):
    obj = make(m, profile=0, twist=math.pi if cyclic else 1.3, width=0.2, width_end=0.3)
    points = loop_points(24) if cyclic else loop_points(24)[:13]
    rng = np.random.default_rng(1)
    m.sweep_curve.write(m.sweep_curve.curve_data(obj), points, cyclic,
                        rng.uniform(-0.5, 0.5, len(points)), rng.uniform(0.7, 1.2, len(points)))
    _, s = assert_is_the_numpy_sweep(m, obj)
    if cyclic:  # an odd number of half-turns on a closed path: a Möbius band
        assert (s["borders"], s["sides"]) == (1, 1)
    for values in ({"profile": 1, "segments_across": 6, "squareness": 0.5, "aspect": 0.6},
                   {"frame": 1, "arch": 0.4, "twist": 2 * math.pi, "roll": 0.4},
                   {"frame": 2}):
        m.features.set_params(obj, m.kind.values(dict(m.features.get_params(obj), **values)))
        assert m.features.errors(obj) == []
        assert_is_the_numpy_sweep(m, obj)


@pytest.mark.parametrize("spline", ["BEZIER", "NURBS"])
@pytest.mark.parametrize("cyclic", [False, True])
def test_bezier_and_nurbs_curves_are_swept_along_blenders_evaluation(m, spline, cyclic):
    obj = make(m, profile=1, segments_across=4)
    respline(obj, spline, loop_points(8) if cyclic else loop_points(8)[:5], cyclic)
    assert m.features.errors(obj) == []
    assert_is_the_numpy_sweep(m, obj)


def lift_point_in_edit_mode(curve, k, dz):
    """Move point ``k`` of the curve up by ``dz`` as an artist does: the curve active in
    Edit Mode, the point alone selected, Move (G Z); the curve stays in Edit Mode."""
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    curve.select_set(True)
    bpy.context.view_layer.objects.active = curve
    assert bpy.ops.object.mode_set(mode="EDIT") == {"FINISHED"}
    bpy.ops.curve.select_all(action="DESELECT")
    curve.data.splines[0].points[k].select = True
    assert bpy.ops.transform.translate(value=(0.0, 0.0, dz)) == {"FINISHED"}


def test_moving_a_curve_point_in_edit_mode_moves_the_sweep(m):
    obj = make(m)
    curve = m.sweep_curve.curve_object(obj)
    before = m.blender_mesh.evaluated_feature(obj).mesh.vertices.copy()
    lift_point_in_edit_mode(curve, 3, 0.4)
    # live, still in Edit Mode
    after = m.blender_mesh.evaluated_feature(obj).mesh.vertices
    assert np.abs(after - before).max() > 0.1
    bpy.ops.object.mode_set(mode="OBJECT")
    assert_is_the_numpy_sweep(m, obj)


def test_a_curve_it_cannot_follow_is_an_error_naming_the_sweep(m):
    obj = make(m)
    data = m.sweep_curve.curve_data(obj)
    data.splines.new("POLY").points.add(2)
    (error,) = m.features.errors(obj)
    assert error.startswith(f"{obj.name}: ") and "2 splines" in error
    m.sweep_curve.write(data, loop_points(), True)
    m.features.set_params(obj, {"twist": math.pi / 2})
    (error,) = m.features.errors(obj)
    assert "does not close up" in error
    bpy.data.objects.remove(m.sweep_curve.curve_object(obj))
    (error,) = m.features.errors(obj)
    assert "no curve" in error


def test_edit_curve_brings_a_deleted_curve_back_and_the_panel_shows_the_sweep(m):
    from test_ui_live_export import draw, operators, texts
    panel = load("ui.panels").VIEW3D_PT_manifold_features
    obj = make(m)
    before = m.blender_mesh.evaluated_feature(obj).mesh.vertices.copy()
    bpy.data.objects.remove(m.sweep_curve.curve_object(obj))
    bpy.context.view_layer.update()
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    log = draw(panel)
    assert "object.manifold_edit_sweep_curve" in operators(log)
    assert any("no curve" in t for t in texts(log))
    assert bpy.ops.object.manifold_edit_sweep_curve() == {"FINISHED"}
    curve = bpy.context.active_object
    assert curve.mode == "EDIT" and curve is m.sweep_curve.curve_object(obj)
    assert curve.parent is obj
    # the curve, active in Edit Mode, shows its sweep
    log = draw(panel)
    assert obj.name in texts(log) and not any("no curve" in t for t in texts(log))
    bpy.ops.object.mode_set(mode="OBJECT")
    assert np.allclose(m.blender_mesh.evaluated_feature(obj).mesh.vertices, before, atol=1e-6)


def test_undo_takes_back_an_added_sweep_and_its_curve(m):
    window = bpy.context.window_manager.windows[0]
    bpy.ops.ed.undo_push(message="Start")
    assert bpy.ops.object.manifold_add_sweep(segments=12) == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Add Sweep")
    obj = bpy.context.active_object
    curve_name = m.sweep_curve.curve_object(obj).name
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert "Sweep" not in bpy.data.objects and curve_name not in bpy.data.objects
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.redo() == {"FINISHED"}
    obj = bpy.data.objects["Sweep"]
    assert m.sweep_curve.curve_object(obj).name == curve_name
    assert m.features.errors(obj) == []


def test_a_sweep_in_a_sculpture_builds_and_says_single_sided(m):
    """New Sculpture takes the sweep's curve along; a Möbius sweep builds into a
    valid solid whose control mesh is single-sided; a sweep too wide for its
    curve stops the build with the error."""
    sculpture = load("model.sculpture")
    obj = make(m, segments=24, segments_across=3, twist=math.pi)
    m.sweep_curve.write(m.sweep_curve.curve_data(obj), loop_points(24), True)
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.object.manifold_sculpture_new(name="Loop") == {"FINISHED"}
    coll = bpy.data.collections["Loop"]
    assert m.sweep_curve.curve_object(obj).users_collection == (coll,)
    s = sculpture.settings(coll)
    s.levels = 1
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    import json
    report = json.loads(s.last_report)
    assert (report["borders"], report["sides"], report["euler"]) == (1, 1, 0)
    assert report["solid"]["valid"], report["solid"]["problems"]
    m.features.set_params(obj, {"width": 3.0, "width_end": 3.0})
    with pytest.raises(RuntimeError, match="too wide for the bend"):
        bpy.ops.object.manifold_build()


def test_the_moebius_rim_rebuilt_with_sculpt_sweep_has_its_topology(m):
    """``Sculpt.sweep`` along the Möbius rim's figure-8 (its level frame the
    fixed up-vector, its half-twist the twist) gives, through Geometry Nodes,
    the topology the Möbius rim feature has; a path it cannot follow is refused."""
    Sculpt = load("modeling").Sculpt
    moebius = load("generators.moebius_rim")
    s = Sculpt("Rebuilt", levels=1)
    rim = s.feature("moebius_rim", segments=32)
    p = m.features.get_params(rim)
    u = np.arange(48) / 48
    centre, _ = moebius.frame(load("generators.expr").NumpyMath(), u, p)
    swept = s.sweep(np.stack(centre, 1), cyclic=True, frame=1, twist=math.pi, width=0.3,
                    width_end=0.3, segments=48, segments_across=2)

    def topology(obj):
        got = m.classify(m.validate(m.blender_mesh.evaluated_feature(obj).mesh)[0]).summary()
        return {k: got[k] for k in ("borders", "sides", "euler", "genus", "components")}
    assert topology(swept) == topology(rim) == {"borders": 1, "sides": 1, "euler": 0,
                                                "genus": 1, "components": 1}
    before = (set(bpy.data.objects), set(bpy.data.curves), set(bpy.data.meshes))
    with pytest.raises(ValueError, match="does not close up"):
        s.sweep(np.stack(centre, 1), cyclic=True, twist=1.0)
    assert (set(bpy.data.objects), set(bpy.data.curves), set(bpy.data.meshes)) == before
    with pytest.raises(ValueError, match="unknown profile"):
        s.sweep(np.stack(centre, 1), profile="star")


def test_batch_refuses_a_sweep_too_wide_for_its_path_with_one_error_line():
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[2]
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", "--feature",
                          "sweep", "--set", "width=3", "--levels", "1", "--quiet"],
                         cwd=root, capture_output=True, text=True)
    assert run.returncode == 2
    (line,) = [x for x in run.stderr.splitlines() if x.startswith("error:")]
    assert "too wide for the bend" in line and "% along the path" in line


def test_editing_the_curve_rebuilds_a_live_sculpture(m):
    from test_sculpture import result_points
    sculpture, live = load("model.sculpture"), load("services.live")
    coll = sculpture.new("Swept")
    sculpture.settings(coll).levels = 1
    obj = m.features.create(m.kind, {"segments": 16, "segments_across": 3}, collection=coll)
    building().build(coll)
    live.remember(coll)
    bpy.context.view_layer.update()
    live.rebuild_pending()
    before = result_points(sculpture, coll).copy()
    curve = m.sweep_curve.curve_object(obj)
    lift_point_in_edit_mode(curve, 5, 0.3)
    bpy.context.view_layer.update()
    assert live.pending() == [coll]
    assert live.rebuild_pending() == [coll]
    assert sculpture.settings(coll).last_error == ""
    after = result_points(sculpture, coll)
    assert len(after) == len(before) and np.abs(after - before).max() > 0.1
    bpy.ops.object.mode_set(mode="OBJECT")


def test_a_tube_sweeps_ends_take_a_band_to_a_funnel(m):
    """An open tube sweep's ports are its end loops: ``Sculpt.band`` joins one
    to a funnel's top and the whole builds, an annulus longer by the band."""
    Sculpt = load("modeling").Sculpt
    s = Sculpt("Piped", levels=1)
    funnel = s.feature("funnel", bottom_radius=0.5, top_radius=0.3, height=0.8, segments=8,
                       rings=2)
    t = np.linspace(0.0, 1.0, 9)
    pipe = s.sweep(np.c_[1.5 * (1 - np.cos(2 * t)), 0 * t, 1.2 + 1.5 * np.sin(2 * t)],
                   profile="tube", twist=0.0, width=0.6, width_end=0.6, segments=12,
                   segments_across=8)
    assert s.port_length(pipe, "end_a") == s.port_length(funnel, "top") == 8
    # the pipe's end loop runs the other way round, its first slot 5 on from the funnel's
    s.band(funnel, "top", pipe, "end_a", rows=2, reverse=True, twist=5)
    report = building().build(s.collection).report.data
    assert (report["borders"], report["sides"], report["euler"]) == (2, 2, 0)
    assert report["solid"]["valid"], report["solid"]["problems"]
