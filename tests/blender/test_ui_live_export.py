"""The sidebar panels, live rebuild and export, through the bpy module.

A real UILayout exists only in a window, so panels draw into ``Layout``, which
records the calls and checks each against UILayout's own RNA description."""

import json
import os
from dataclasses import replace
from types import SimpleNamespace

import bpy
import lib3mf
import manifold3d
import numpy as np
import pytest

from conftest import MANIFEST
from test_sculpture import load, result_points, tube
from addon_state import building

UILAYOUT = bpy.types.UILayout.bl_rna
ICONS = set(UILAYOUT.functions["label"].parameters["icon"].enum_items.keys())


class Layout:
    """Records what a panel draws. A property, operator, icon, keyword or layout
    attribute that Blender does not have fails the test, as it would fail in
    Blender's own drawing."""

    def __init__(self, log):
        object.__setattr__(self, "log", log)

    def __setattr__(self, name, value):
        assert name in UILAYOUT.properties, f"UILayout has no attribute {name}"
        object.__setattr__(self, name, value)

    def __getattr__(self, name):
        assert name in UILAYOUT.functions, f"UILayout has no {name}()"
        params = [p for p in UILAYOUT.functions[name].parameters.keys() if p != "layout"]

        def call(*args, **kwargs):
            kwargs.update(zip(params, args))
            for key in kwargs:
                assert key in params, f"UILayout.{name}() takes no {key}"
            assert kwargs.get("icon", "NONE") in ICONS, kwargs["icon"]
            if name == "prop":
                data, path = kwargs["data"], kwargs["property"]
                if path.startswith('["'):
                    assert path[2:-2] in data.keys(), path
                else:
                    assert path in data.bl_rna.properties, f"{data} has no {path}"
            self.log.append((name, kwargs))
            if name == "operator":
                category, op = kwargs["operator"].split(".")
                rna = getattr(getattr(bpy.ops, category), op).get_rna_type()  # raises if unknown
                return OperatorProperties(rna, kwargs.setdefault("set", {}))
            return Layout(self.log)
        return call


class OperatorProperties:
    """What ``layout.operator()`` returns: the button's operator properties, which
    the panel may set (recorded in the call's ``set``); one it does not have fails."""

    def __init__(self, rna, values):
        object.__setattr__(self, "rna", rna)
        object.__setattr__(self, "values", values)

    def __setattr__(self, name, value):
        assert name in self.rna.properties, f"{self.rna.identifier} has no property {name}"
        self.values[name] = value


def value_of(data, path):
    """What ``layout.prop(data, path)`` shows: an ID property or an RNA one."""
    return data[path[2:-2]] if path.startswith('["') else getattr(data, path)


def draw(panel):
    log = []
    panel.draw(SimpleNamespace(layout=Layout(log)), bpy.context)
    return log


def texts(log, kind="label"):
    return [kw.get("text", "") for name, kw in log if name == kind]


def operators(log):
    return [kw["operator"] for name, kw in log if name == "operator"]


def shown(panel):
    return not hasattr(panel, "poll") or panel.poll(bpy.context)


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("services.connect"), load("model.features"), load("generators").KINDS


@pytest.fixture
def ui(mods):
    return load("ui.panels")


@pytest.fixture
def live(mods):
    module = load("services.live")
    module.rebuild_pending()  # what earlier steps of a test's setup left pending
    return module


def built_tube(mods):
    coll, low, high = tube(mods)
    building().build(coll)
    bpy.context.view_layer.objects.active = low
    return coll, low, high


# ---------------------------------------------------------------- panels

def test_panels_sit_in_the_manifold_tab_of_the_sidebar(ui):
    defined = {c for c in vars(ui).values() if isinstance(c, type)
               and issubclass(c, bpy.types.Panel) and c.__module__ == ui.__name__}
    assert defined == set(ui.classes)  # every panel registered
    for panel in ui.classes:
        assert panel.is_registered
        assert (panel.bl_space_type, panel.bl_region_type, panel.bl_category) == \
            ("VIEW_3D", "UI", "Manifold")


def test_without_a_sculpture_only_features_and_new_sculpture_show(ui, mods):
    assert [p.__name__ for p in ui.classes if shown(p)] == [
        "VIEW3D_PT_manifold_features", "VIEW3D_PT_manifold_sculpture"]
    features_log = draw(ui.VIEW3D_PT_manifold_features)
    kinds = mods[3]
    assert operators(features_log) == [f"object.manifold_add_{k}" for k in kinds]
    assert "Select a feature to edit it" in texts(features_log)
    assert operators(draw(ui.VIEW3D_PT_manifold_sculpture)) == ["object.manifold_sculpture_new"]


def test_every_panel_draws_a_built_sculpture(ui, mods):
    sculpture, _, features, kinds = mods
    coll, low, _ = built_tube(mods)
    assert all(shown(p) for p in ui.classes)
    logs = {p.bl_label: draw(p) for p in ui.classes}

    drawn = [(kw["text"], kw["data"], kw["property"]) for name, kw in logs["Features"] if name == "prop"]
    assert [label for label, *_ in drawn] == [p.label for p in kinds["funnel"].params]
    assert {label: value_of(*held) for label, *held in drawn}["Segments"] == 12

    s = sculpture.settings(coll)
    settings = [kw["property"] for name, kw in logs["Sculpture"] if name == "prop"]
    assert settings == ["connector", "symmetry", "symmetry_order", "levels", "thickness_mm",
                        "mm_per_unit", "even", "keep_corners", "weld_features", "live",
                        "live_levels"]
    assert "object.manifold_build" in operators(logs["Sculpture"])
    assert f"Last build: {s.last_build_ms:,.0f} ms" in texts(logs["Sculpture"])

    assert operators(logs["Connect"]) == ["object.manifold_bridge",
                                          "object.manifold_count_coinciding"]
    topology = texts(logs["Topology"])
    assert "Two-sided" in topology and "Solid" in topology
    assert texts(logs["Print Checks"])[:2] == ["Printable", "Yes"]
    assert operators(logs["Print Checks"]) == ["object.manifold_select_problem",
                                               "object.manifold_override_printer",
                                               "object.manifold_print_checks"]
    assert operators(logs["Export"]) == ["export_mesh.manifold_stl", "export_mesh.manifold_obj",
                                         "export_mesh.manifold_3mf"]


def test_connect_panel_offers_the_connector_tools_in_edit_mode(ui, mods):
    sculpture = mods[0]
    coll, _, _ = built_tube(mods)
    bpy.context.view_layer.objects.active = sculpture.settings(coll).connector
    bpy.ops.object.mode_set(mode="EDIT")
    try:
        assert operators(draw(ui.VIEW3D_PT_manifold_connect)) == [
            "object.manifold_anchor_selected", "object.manifold_make_facet",
            "object.manifold_add_handle", "object.manifold_split_tunnel",
            "object.manifold_punch_hole",
            "object.manifold_grow_funnel", "object.manifold_grow_bulb"]
    finally:
        bpy.ops.object.mode_set(mode="OBJECT")


def test_a_failed_build_shows_its_message_and_keeps_the_last_checks(ui, mods):
    coll, low, high = built_tube(mods)
    bpy.data.objects.remove(high)
    with pytest.raises(building().BuildError):
        building().build(coll)
    message = " ".join(texts(draw(ui.VIEW3D_PT_manifold_sculpture)))
    assert "no longer exists" in message
    checks = texts(draw(ui.VIEW3D_PT_manifold_checks))
    assert checks[0].startswith("The last build failed") and "Printable" in checks


def test_readout_rows_from_a_report(ui, mods):
    coll, _, _ = built_tube(mods)
    report = load("model.sculpture").report_of(coll)
    assert ui.topology_rows(report) == [
        ("Borders", "2"), ("Sided", "Two-sided"), ("Euler Characteristic χ", "0"),
        ("Genus", "0"), ("Components", "1"), ("Faces", "60")]
    assert ui.topology_rows(replace(report, sides=1, borders=1, euler=-1, genus=2))[1] == \
        ("Sided", "One-sided")
    solid = report.solid
    assert ui.solid_rows(report) == [
        ("Faces", f"{solid.faces:,}"), ("Vertices", f"{solid.vertices:,}"),
        ("Shells", "1"), ("Genus", "1")]

    rows = {label: (value, icon) for label, value, icon in ui.check_rows(report, 20.0)}
    assert rows["Printable"] == ("Yes", "CHECKMARK")
    (lx, ly, lz), (hx, hy, hz) = solid.bbox
    assert rows["Size"][0] == f"{20 * (hx - lx):.1f} × {20 * (hy - ly):.1f} × {20 * (hz - lz):.1f} mm"
    assert rows["Volume"][0] == f"{solid.volume * 8000:,.0f} mm³"
    assert rows["Minimum Wall"][0].endswith("of 2.00 mm")
    assert rows["Folds"] == rows["Self-Intersections"] == ("None", "CHECKMARK")

    bad = replace(report, solid=replace(solid, valid=False, folds=3, self_intersections=None))
    rows = {label: (value, icon) for label, value, icon in ui.check_rows(bad, 20.0)}
    assert rows["Printable"] == ("No", "ERROR")
    assert rows["Folds"] == ("3 faces", "ERROR")
    assert rows["Self-Intersections"] == ("Not checked", "NONE")


def test_the_report_is_parsed_once_per_build(ui, mods):
    sculpture, _, features, _ = mods
    coll, low, _ = built_tube(mods)
    first = sculpture.report_of(coll)
    assert sculpture.report_of(coll) is first
    features.set_params(low, {"segments": 16})
    building().build(coll)
    second = sculpture.report_of(coll)
    assert second is not first and second.faces == first.faces + 8


def test_the_inputs_shown_are_the_feature_parameters(mods):
    _, _, features, kinds = mods
    node_inputs = load("bl.node_inputs")
    coll, low, _ = built_tube(mods)
    inputs = node_inputs.shown(features.modifier(low))
    assert [label for label, *_ in inputs] == [p.label for p in kinds["funnel"].params]
    values = {label: value_of(*held) for label, *held in inputs}
    params = features.get_params(low)
    assert values == {p.label: params[p.name] for p in kinds["funnel"].params}
    assert node_inputs.shown(None) == []


# ---------------------------------------------------------------- live rebuild

def test_dirty_sculptures_given_updated_names(live, mods, prefs):
    sculpture = mods[0]
    coll, low, _ = built_tube(mods)
    s = sculpture.settings(coll)
    live.remember(coll)
    assert s.live
    assert live.dirty_sculptures({low.name}) == [coll]
    # the build's own writes: the result, the connector's anchored vertices, the status
    assert live.dirty_sculptures({s.result.name, s.connector.name}, {coll.name}) == []
    assert live.dirty_sculptures({"Nonesuch"}) == []
    s.levels = 1
    assert live.dirty_sculptures(set(), {coll.name}) == [coll]
    live.remember(coll)
    s.connector.location.x += 0.5
    bpy.context.view_layer.update()  # as before any handler sees it: matrix_world follows
    assert live.dirty_sculptures({s.connector.name}) == [coll]
    prefs.live_rebuild = False
    assert live.dirty_sculptures({low.name}) == []
    prefs.live_rebuild = True
    s.live = False
    assert live.dirty_sculptures({low.name}) == []


def test_a_parameter_change_rebuilds_a_live_sculpture_once(live, mods):
    sculpture, _, features, _ = mods
    coll, low, _ = built_tube(mods)
    live.remember(coll)
    view_layer = bpy.context.view_layer
    view_layer.update()
    assert live.pending() == []
    before = result_points(sculpture, coll).copy()

    features.set_params(low, {"top_radius": 1.2})
    view_layer.update()
    assert live.pending() == [coll]
    assert live.rebuild_pending() == [coll]
    after = result_points(sculpture, coll)
    assert len(after) == len(before) and np.abs(after - before).max() > 0.1
    conn = sculpture.settings(coll).connector
    co = np.array([conn.matrix_world @ v.co for v in conn.data.vertices])
    assert np.allclose(np.sort(np.linalg.norm(co[:, :2], axis=1))[:12], 1.2, atol=1e-5)

    # what that build wrote comes back as updates, and starts nothing
    view_layer.update()
    assert live.pending() == []
    assert live.rebuild_pending() == []


def test_settings_and_the_live_switch_count_as_changes(live, mods):
    # in a window the message bus calls on_settings_change; headless, the test does
    sculpture, _, features, _ = mods
    coll, low, _ = built_tube(mods)
    s = sculpture.settings(coll)
    live.remember(coll)
    live.on_settings_change()
    assert live.pending() == []
    s.thickness_mm = 3.0
    live.on_settings_change()
    assert live.pending() == [coll]
    live.rebuild_pending()
    assert json.loads(s.last_report)["solid"]["thickness"] == pytest.approx(3.0 / 20.0)

    s.live = False
    features.set_params(low, {"height": 2.0})
    bpy.context.view_layer.update()
    assert live.pending() == []
    s.live = True  # changed while off: switching on brings it up to date
    live.on_settings_change()
    assert live.pending() == [coll]


def test_a_failing_live_build_goes_to_last_error(live, mods):
    sculpture = mods[0]
    coll, _, high = built_tube(mods)
    live.remember(coll)
    data = sculpture.settings(coll).result.data
    bpy.data.objects.remove(high)
    view_layer = bpy.context.view_layer
    view_layer.update()
    assert live.pending() == [coll]
    assert live.rebuild_pending() == [coll]  # raises nothing
    s = sculpture.settings(coll)
    assert "no longer exists" in s.last_error and s.result.data is data
    view_layer.update()
    assert live.pending() == []


def test_a_build_by_the_operator_is_not_rebuilt_live(live, mods):
    coll, _, _ = tube(mods)
    bpy.context.view_layer.objects.active = coll.objects[0]
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    bpy.context.view_layer.update()
    assert live.pending() == []


def test_a_new_live_sculpture_builds_once_it_has_a_feature(live, mods):
    sculpture, _, features, kinds = mods
    coll = sculpture.new("Fresh")
    bpy.context.view_layer.update()
    assert live.pending() == [] and live.rebuild_pending() == []
    assert sculpture.settings(coll).last_error == ""
    features.create(kinds["funnel"], {"segments": 8, "rings": 1}, collection=coll)
    bpy.context.view_layer.update()
    assert live.rebuild_pending() == [coll]
    assert sculpture.settings(coll).result is not None


def test_written_meshes_pass_blenders_own_validation(mods):
    sculpture = mods[0]
    blender_mesh, PolyMesh = load("bl.mesh"), load("core.mesh").PolyMesh
    coll, _, _ = built_tube(mods)
    result = sculpture.settings(coll).result.data
    solid = json.loads(sculpture.settings(coll).last_report)["solid"]
    assert result.validate(verbose=True) is False  # nothing needed fixing
    assert (len(result.vertices), len(result.polygons)) == (solid["vertices"], solid["faces"])
    # a closed solid of genus g: V - E + F = 2 - 2g
    assert len(result.vertices) - len(result.edges) + len(result.polygons) == 2 - 2 * solid["genus"]

    points = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0.5]], dtype=float)
    quad_and_triangle = PolyMesh(points, np.array([0, 1, 2, 3, 1, 4, 2]), np.array([0, 4, 7]))
    mesh = blender_mesh.write_polymesh(quad_and_triangle, "quad and triangle")
    assert mesh.validate(verbose=True) is False
    assert [list(p.vertices) for p in mesh.polygons] == [[0, 1, 2, 3], [1, 4, 2]]
    assert len(mesh.edges) == 6
    assert np.array_equal(blender_mesh.to_polymesh(mesh).vertices, points)
    empty = PolyMesh(np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(1, np.int64))
    assert len(blender_mesh.write_polymesh(empty, "empty").vertices) == 0


# ---------------------------------------------------------------- export

def result_millimetres(sculpture, coll):
    return result_points(sculpture, coll) * sculpture.settings(coll).mm_per_unit


def test_stl_export_is_in_millimetres(mods, tmp_path):
    sculpture = mods[0]
    io = load("core.io")
    coll, _, _ = built_tube(mods)
    assert sculpture.settings(coll).mm_per_unit == 20.0
    path = tmp_path / "tube.stl"
    assert bpy.ops.export_mesh.manifold_stl(filepath=str(path)) == {"FINISHED"}
    back = io.read_stl(path)
    expected = np.unique(result_millimetres(sculpture, coll).astype(np.float32), axis=0)
    assert np.array_equal(np.unique(back.vertices.astype(np.float32), axis=0), expected)
    mesh = sculpture.settings(coll).result.data
    assert back.n_faces == sum(len(p.vertices) - 2 for p in mesh.polygons)


def test_obj_export_is_in_millimetres(mods, tmp_path):
    sculpture = mods[0]
    io = load("core.io")
    coll, _, _ = built_tube(mods)
    path = tmp_path / "tube.obj"
    assert bpy.ops.export_mesh.manifold_obj(filepath=str(path)) == {"FINISHED"}
    back = io.read_obj(path)
    assert np.array_equal(back.vertices, result_millimetres(sculpture, coll))
    mesh = sculpture.settings(coll).result.data
    assert back.faces() == [list(p.vertices) for p in mesh.polygons]


def test_3mf_export_is_the_solid_in_millimetres_on_the_bed(mods, tmp_path):
    """Read back with lib3mf: the result's points in mm, moved as one onto the bed
    (lowest point at z = 0, centred), its triangles, and a closed manifold."""
    sculpture = mods[0]
    coll, _, _ = built_tube(mods)
    path = tmp_path / "tube.3mf"
    assert bpy.ops.export_mesh.manifold_3mf(filepath=str(path)) == {"FINISHED"}
    model = lib3mf.get_wrapper().CreateModel()
    model.QueryReader("3mf").ReadFromFile(str(path))
    assert model.GetUnit() == lib3mf.ModelUnit.MilliMeter
    objects = model.GetMeshObjects()
    assert objects.MoveNext()
    mesh = objects.GetCurrentMeshObject()
    back = np.array([v.Coordinates[0:3] for v in mesh.GetVertices()])
    triangles = np.array([t.Indices[0:3] for t in mesh.GetTriangleIndices()])
    mm = result_millimetres(sculpture, coll)
    shift = back - mm
    assert np.allclose(shift, shift[0], atol=1e-3) and back[:, 2].min() == pytest.approx(0, abs=1e-4)
    result = sculpture.settings(coll).result.data
    assert len(triangles) == sum(len(p.vertices) - 2 for p in result.polygons)
    solid = manifold3d.Manifold(manifold3d.Mesh(vert_properties=back.astype(np.float32),
                                                tri_verts=triangles.astype(np.uint32)))
    assert solid.status() == manifold3d.Error.NoError


def test_a_failed_export_leaves_the_previous_file(mods, tmp_path):
    sculpture = mods[0]
    coll, _, _ = built_tube(mods)
    path = tmp_path / "tube.stl"
    bpy.ops.export_mesh.manifold_stl(filepath=str(path))
    previous = path.read_bytes()
    bpy.data.objects.remove(sculpture.settings(coll).result)
    with pytest.raises(RuntimeError, match="no printable result yet"):
        bpy.ops.export_mesh.manifold_stl(filepath=str(path))
    assert path.read_bytes() == previous


def test_an_export_that_fails_while_writing_leaves_nothing_behind(mods, tmp_path):
    built_tube(mods)
    target = tmp_path / "taken.obj"
    target.mkdir()  # the finished file cannot replace a folder
    with pytest.raises(RuntimeError, match="taken.obj"):
        bpy.ops.export_mesh.manifold_obj(filepath=str(target))
    assert target.is_dir() and os.listdir(tmp_path) == ["taken.obj"]


def test_the_manifest_asks_for_file_access_naming_every_format_it_writes(mods):
    said = MANIFEST["permissions"]["files"]
    for op in load("operators.export").OPERATORS:
        assert op.filename_ext[1:].upper() in said, op.bl_idname
