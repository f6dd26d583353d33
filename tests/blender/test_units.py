"""The artist's units (issue 11, 9): feature lengths shown in the scene's unit system,
printed sizes in millimetres and volumes in mm³ wherever they are said, mm per unit
from the scene's unit scale, and check findings on the artist's objects. Real
operators on real scenes set to millimetres, inches and Blender's default."""

import json
import re

import bpy
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from blender_manifold_addon.generators import KINDS, feature, sweep  # the plain kinds, no bpy
from test_sculpture import load
from test_ui_live_export import draw, texts
from addon_state import building

#: scenes as an artist sets them: (system, unit scale, length unit)
SCENES = {"millimetres": ("METRIC", 0.001, "MILLIMETERS"),
          "inches": ("IMPERIAL", 0.0254, "INCHES"),
          "default": ("METRIC", 1.0, "METERS")}


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("model.features"), load("generators").KINDS, load("bl.units")


def set_units(scene, system, scale, unit):
    units = scene.unit_settings
    units.system, units.scale_length, units.length_unit = system, scale, unit


def reports(printed):
    """Operator reports printed since the last call: in the background Blender writes
    them to standard output ("Info: …"); standard error stays with the harness."""
    out, err = printed.capfd.readouterr()
    printed.text += err
    return [line for line in out.splitlines()
            if line.startswith(("Info: ", "Warning: ", "Error: "))]


def modifier_subtype(node_inputs, mod, identifier):
    """The subtype Blender draws the modifier's input with: the ID property's UI
    data up to 5.1, the RNA property's from 5.2."""
    struct, prop = node_inputs.holder(mod, identifier)
    if struct is mod:
        return mod.id_properties_ui(identifier).as_dict()["subtype"]
    return struct.bl_rna.properties[prop].subtype


# ---------------------------------------------------------------- feature lengths

@pytest.mark.parametrize("kind_name", ["funnel", "bulb", "rim", "tunnel_chain"])
def test_feature_inputs_are_distances_and_angles_in_the_panel_and_the_redo_panel(
        mods, kind_name):
    _, features, kinds, _ = mods
    node_inputs = load("bl.node_inputs")
    kind = kinds[kind_name]
    assert getattr(bpy.ops.object, f"manifold_add_{kind_name}")() == {"FINISHED"}
    obj = bpy.context.active_object
    mod = features.modifier(obj)
    items = {i.name: i for i in mod.node_group.interface.items_tree
             if i.item_type == "SOCKET" and i.in_out == "INPUT"}
    ids = node_inputs.identifiers(mod.node_group)
    op = getattr(bpy.ops.object, f"manifold_add_{kind_name}").get_rna_type().properties
    expected = {"LENGTH": "DISTANCE", "ANGLE": "ANGLE", "FACTOR": "FACTOR", "NONE": "NONE"}
    assert {p.unit for p in kind.params} & {"LENGTH", "ANGLE"}
    for p in kind.params:
        if p.integer:
            assert items[p.label].socket_type == "NodeSocketInt"
            continue
        assert items[p.label].subtype == expected[p.unit], p.name
        assert modifier_subtype(node_inputs, mod, ids[p.label]) == expected[p.unit], p.name
        assert op[p.name].subtype == expected[p.unit], p.name


def test_the_socket_identifiers_are_those_old_files_and_drivers_use(mods):
    _, features, kinds, _ = mods
    assert bpy.ops.object.manifold_add_tunnel() == {"FINISHED"}
    tree = features.modifier(bpy.context.active_object).node_group
    ids = load("bl.node_inputs").identifiers(tree)
    # the identifiers new_socket gives in interface order; the saved files rely on them
    assert list(ids.values()) == [f"Socket_{k + 1}" for k in range(len(kinds["tunnel"].params))]


@pytest.mark.parametrize("name", sorted(KINDS))
def test_length_inputs_are_the_lengths_of_the_shape(name):
    """Scaling every LENGTH input (and every CURVATURE inversely) scales the whole
    mesh: an input shown in the scene's length unit is a length, and the others
    (ratios, angles, counts) are not, or the shape would not keep its proportions."""
    kind = KINDS[name]
    base = kind.values()
    lengths = [p for p in kind.params if p.unit == "LENGTH"]
    assert lengths, name
    factor = min(1.5, *(p.max / base[p.name] for p in lengths))
    assert factor > 1.05, name
    scaled = dict(base, **{p.name: base[p.name] * factor for p in lengths},
                  **{p.name: base[p.name] / factor for p in kind.params if p.unit == "CURVATURE"})
    a = feature.reference_mesh(kind, base).mesh
    b = feature.reference_mesh(kind, scaled).mesh
    if name == "sweep":  # its curve is a length too: scaled with the inputs
        path = sweep.default_path()
        b = sweep.reference_mesh(scaled, sweep.Path(path.points * factor)).mesh
    assert np.array_equal(a.corner_verts, b.corner_verts)
    size = np.abs(a.vertices).max()
    assert np.abs(b.vertices - factor * a.vertices).max() < 1e-9 * factor * size


# the test sets the scene's units itself for every example
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(value=st.floats(1e-3, 1e3), scene_name=st.sampled_from(sorted(SCENES)))
def test_a_length_is_said_as_the_scene_shows_it(mods, scene_name, value):
    units = mods[3]
    system, scale, unit = SCENES[scene_name]
    scene = bpy.context.scene
    for length_unit in (unit, "ADAPTIVE"):
        set_units(scene, system, scale, length_unit)
        text = units.length(scene, value)
        # it reads back as the value times the unit scale, to the digits shown
        metres = bpy.utils.units.to_value(system, "LENGTH", text)
        assert metres == pytest.approx(value * scale, rel=6e-3), text
        if length_unit == "ADAPTIVE":
            assert text == bpy.utils.units.to_string(system, "LENGTH", value * scale,
                                                     precision=3)
        else:
            assert text.rstrip("0123456789.e+- ").endswith(units.LENGTH_UNITS[unit][0]) \
                or text.endswith(units.LENGTH_UNITS[unit][0]), text


# ---------------------------------------------------------------- print sizes and volume

def sculpture_of_a_funnel(mods, **values):
    """A funnel added by its operator, taken into a sculpture by New Sculpture."""
    assert bpy.ops.object.manifold_add_funnel(segments=12, rings=2, **values) == {"FINISHED"}
    funnel = bpy.context.active_object
    assert bpy.ops.object.manifold_sculpture_new(name="Piece") == {"FINISHED"}
    sculpture = mods[0]
    coll = sculpture.of_object(funnel)
    sculpture.settings(coll).levels = 1
    return coll, funnel


def result_extent(sculpture, coll):
    mesh = sculpture.settings(coll).result.data
    co = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    return co.max(axis=0) - co.min(axis=0)


def numbers(text):
    return [float(x.replace(",", "")) for x in re.findall(r"\d[\d,]*\.?\d*", text)]


#: funnel sizes that print well at each scene's scale (Blender units)
FUNNELS = {"millimetres": dict(bottom_radius=10.0, top_radius=18.0, height=15.0),
           "inches": dict(bottom_radius=0.5, top_radius=1.0, height=0.8),
           "default": {}}


@pytest.mark.parametrize("scene_name", sorted(SCENES))
def test_build_report_and_panels_say_print_sizes_in_mm_and_one_volume_unit(
        mods, scene_name, no_errors_printed):
    sculpture, _, _, units = mods
    ui = load("ui.panels")
    system, scale, unit = SCENES[scene_name]
    set_units(bpy.context.scene, system, scale, unit)
    coll, funnel = sculpture_of_a_funnel(mods, **FUNNELS[scene_name])
    s = sculpture.settings(coll)
    k = 25.0 if scale == 1.0 else 1000.0 * scale  # a chosen unit scale prints as it is
    assert s.mm_per_unit == pytest.approx(k)
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    built = [r for r in reports(no_errors_printed) if r.startswith("Info: Built Piece")]
    assert len(built) == 1, built
    extent = result_extent(sculpture, coll) * k
    report = sculpture.report_of(coll)
    volume_mm3 = report.solid.volume * k ** 3
    size_text = re.search(r"([\d.]+ × [\d.]+ × [\d.]+ mm)", built[0]).group(1)
    assert numbers(size_text) == pytest.approx(extent, abs=0.051)
    volume_text = re.search(r"([\d,.]+) mm³", built[0]).group(1)
    assert float(volume_text.replace(",", "")) == pytest.approx(volume_mm3, rel=5e-3, abs=0.5)

    rows = {label: value for label, value, _ in ui.check_rows(report, s.mm_per_unit)}
    assert rows["Size"] == size_text
    assert rows["Volume"] == f"{volume_text} mm³"
    drawn = texts(draw(ui.VIEW3D_PT_manifold_checks))
    assert rows["Volume"] in drawn and rows["Size"] in drawn
    assert not any("cm³" in t or "m³" in t.replace("mm³", "") for t in drawn + built)
    # the batch JSON's print volume is the same figure, in the same unit
    batch_report = report.in_millimetres(s.mm_per_unit)
    assert batch_report["solid"]["mm"]["volume"] == pytest.approx(volume_mm3)

    export = " ".join(texts(draw(ui.VIEW3D_PT_manifold_export)))
    one_unit = units.length(bpy.context.scene, 1.0)
    assert f"{one_unit} in the scene prints as {k:.4g} mm" in export
    assert one_unit == {"millimetres": "1 mm", "inches": '1"', "default": "1 m"}[scene_name]


def test_a_sculpture_keeps_a_scale_it_was_given(mods):
    sculpture = mods[0]
    set_units(bpy.context.scene, "METRIC", 0.001, "MILLIMETERS")
    coll = sculpture.new("Given")
    sculpture.settings(coll).mm_per_unit = 20.0
    bpy.context.scene.unit_settings.scale_length = 0.01  # the scene changes afterwards
    assert sculpture.settings(coll).mm_per_unit == 20.0
    assert sculpture.settings(sculpture.new("Later")).mm_per_unit == pytest.approx(10.0)


def test_anchor_says_its_distance_in_the_scene_units(mods, no_errors_printed):
    sculpture, _, _, _ = mods
    set_units(bpy.context.scene, "IMPERIAL", 0.0254, "INCHES")
    coll, funnel = sculpture_of_a_funnel(mods)
    conn = sculpture.settings(coll).connector
    conn.data.from_pydata([(5.0, 0.0, 0.0), (0.5, 0.0, 0.0)], [], [])  # far, and on the port
    bpy.context.view_layer.objects.active = conn
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_anchor_selected(max_distance=0.1) == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    said = reports(no_errors_printed)
    assert any("Anchored 1 of 2 vertices" in r and '0.1"' in r for r in said), said


# ---------------------------------------------------------------- undo

def test_undo_takes_back_an_added_feature_and_a_build(mods):
    """Blender's undo works in the background once a window is in the context (the
    headless file has one): undo steps are pushed as the interface would push them."""
    sculpture = mods[0]
    window = bpy.context.window_manager.windows[0]
    bpy.ops.ed.undo_push(message="Start")
    coll, funnel = sculpture_of_a_funnel(mods)
    bpy.ops.ed.undo_push(message="New Sculpture")
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Build Printable Solid")
    assert "Piece Result" in bpy.data.objects
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert "Piece Result" not in bpy.data.objects
    coll = bpy.data.collections["Piece"]  # undo reloads the file's data: fresh Python objects
    assert sculpture.settings(coll).last_report == ""
    assert [o.name for o in sculpture.feature_objects(coll)] == ["Funnel"]
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert "Piece" not in bpy.data.collections and "Funnel" not in bpy.data.objects
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.redo() == {"FINISHED"}
        assert bpy.ops.ed.redo() == {"FINISHED"}
    assert json.loads(sculpture.settings(bpy.data.collections["Piece"]).last_report)["solid"]


# ---------------------------------------------------------------- findings on the objects

#: a strip of six quads along x with a sharp ridge at x = 3: a thick wall folds there
RIDGE_X = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
RIDGE_Z = [0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0]


def ridge_sculpture(mods, thickness_mm):
    sculpture = mods[0]
    assert bpy.ops.object.manifold_sculpture_new(name="Ridge") == {"FINISHED"}
    coll = bpy.data.collections["Ridge"]
    s = sculpture.settings(coll)
    s.levels, s.mm_per_unit, s.thickness_mm = 2, 20.0, thickness_mm
    verts = np.array([(x, y, z) for x, z in zip(RIDGE_X, RIDGE_Z) for y in (0.0, 1.0)])
    faces = [(2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1) for i in range(len(RIDGE_X) - 1)]
    free = np.zeros(len(verts), np.int64)
    # (not Mesh.from_pydata: in Blender 5.0.1 its edges' selection cannot be written)
    load("services.connect").append_faces(s.connector, verts, faces, (free, free, np.zeros(len(verts))))
    bpy.context.view_layer.objects.active = s.connector
    return coll, s.connector


def said_faces(text, name):
    """Every face index the messages list for ``name`` ("<name> faces 2, 3")."""
    return {int(i) for run in re.findall(rf"{re.escape(name)} faces ([\d, ]+\d)", text)
            for i in run.split(",")}


def test_check_findings_name_the_connector_faces_that_select_problem_selects(
        mods, no_errors_printed):
    sculpture = mods[0]
    coll, conn = ridge_sculpture(mods, thickness_mm=40.0)
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    said = " ".join(reports(no_errors_printed))
    assert said.startswith("Warning: Built Ridge, but print checks failed")
    problems = ui_problems = load("model.sculpture").report_of(coll).solid.problems
    assert any("turn over" in p for p in problems), problems
    text = " ".join(problems)
    assert "subdivided-surface" not in text and "surface vertex" not in text
    # the ridge's faces: those with a corner on the ridge line x = 3
    ridge = {f.index for f in conn.data.polygons
             if any(conn.data.vertices[v].co.x == 3.0 for v in f.vertices)}
    assert said_faces(text, conn.name) == ridge == {2, 3}
    assert f"Select Problem shows it on {conn.name}" in said
    # sizes in millimetres of the print: half the 40 mm wall
    assert "against a half thickness of 20 mm" in text and "mm" in said
    assert list(ui_problems) == json.loads(sculpture.settings(coll).last_report)["solid"]["problems"]

    assert bpy.ops.object.manifold_select_problem() == {"FINISHED"}
    assert bpy.context.active_object == conn and conn.mode == "EDIT"
    bpy.ops.object.mode_set(mode="OBJECT")
    assert {f.index for f in conn.data.polygons if f.select} == ridge


def test_check_findings_name_the_features(mods):
    sculpture = mods[0]
    from test_sculpture import tube
    coll, low, high = tube((sculpture, load("services.connect"), mods[1], mods[2]))
    sculpture.settings(coll).thickness_mm = 40.0
    problems = building().build(coll).report.data["solid"]["problems"]
    text = " ".join(problems)
    assert "turn over, on Funnel" in text and "subdivided-surface" not in text
    assert json.loads(sculpture.settings(coll).last_problem)["object"] in (low.name, high.name)


def test_the_command_line_core_says_its_indices_are_of_the_subdivided_surface():
    from blender_manifold_addon.core.mesh import PolyMesh
    from blender_manifold_addon.core.pipeline import build

    verts = np.array([(x, y, z) for x, z in zip(RIDGE_X, RIDGE_Z) for y in (0.0, 1.0)])
    faces = np.array([(2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1) for i in range(6)])
    mesh = PolyMesh(verts, faces.ravel(), np.arange(0, faces.size + 1, 4))
    problems = build(mesh, 2, 2.0).report.problems
    fold = next(p for p in problems if "turn over" in p)
    assert "on subdivided-surface faces" in fold and "near subdivided-surface vertex" in fold
    assert "against a half thickness of 1 " in fold + " "  # model units, no unit said


def test_the_slow_checks_of_a_live_build_name_the_connector_faces_too(mods):
    """Live rebuild runs manifold3d and the self-intersection test later, on a worker
    thread: their finding names the artist's faces as the quick checks' do, and Select
    Problem then points at both."""
    sculpture = mods[0]
    coll, conn = ridge_sculpture(mods, thickness_mm=40.0)
    outcome = building().build(coll, defer_checks=True)
    assert outcome.report.data["solid"]["pending"]
    building().finish_checks(coll, outcome, outcome.deferred.pending.run())
    problems = json.loads(sculpture.settings(coll).last_report)["solid"]["problems"]
    crossing = next(p for p in problems if "pairs of triangles intersect" in p)
    assert crossing.endswith(f"offsets of {conn.name} faces 2, 3")
    problem = json.loads(sculpture.settings(coll).last_problem)
    assert problem == {"object": conn.name, "element": "face", "indices": [2, 3]}


def test_a_bad_assembly_is_said_at_the_objects_vertices_not_the_combined_meshs(
        mods, no_errors_printed):
    """A bow-tie in the connector (two triangles meeting at one vertex), reported by the
    Build operator: the vertex by its index in the connector, which Select Problem selects,
    and not by its index in the mesh gathered from all the objects."""
    sculpture = mods[0]
    from test_sculpture import tube
    coll, low, _ = tube((sculpture, load("services.connect"), mods[1], mods[2]))
    conn = sculpture.settings(coll).connector
    pts = [(5.0, 0.0, 0.0), (6.0, 0.0, 0.0), (5.0, 1.0, 0.0), (4.0, 0.0, 0.0), (5.0, -1.0, 0.0)]
    load("services.connect").append_faces(conn, np.array(pts), [[0, 1, 2], [0, 3, 4]],
                                 (np.zeros(5, np.int64), np.zeros(5, np.int64), np.zeros(5)))
    tie = len(conn.data.vertices) - 5
    combined = building().gather(coll, bpy.context.evaluated_depsgraph_get())
    at = int(np.flatnonzero((combined.vertex_origin[:, 0] == len(combined.parts) - 1)
                            & (combined.vertex_origin[:, 1] == tie))[0])
    assert at != tie
    bpy.context.view_layer.objects.active = low
    reports(no_errors_printed)
    with pytest.raises(RuntimeError) as info:  # an operator's ERROR report raises
        bpy.ops.object.manifold_build()
    message = str(info.value).strip()
    assert message.endswith(f"NonManifoldVertex: non-manifold (bow-tie) vertices, where "
                            f"separate fans of faces touch — at {conn.name} vertex {tie}"), message
    assert f" {at}" not in message
    assert bpy.ops.object.manifold_select_problem() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    assert [v.index for v in conn.data.vertices if v.select] == [tie]
