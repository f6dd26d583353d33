"""Print checks in Blender, through the real bpy module and the add-on's
operators: printer settings, findings and their Select buttons, the overhang
map, the posed 3MF, Make Printable on any mesh, and the findings kept in the
.blend."""

import json
import math

import bmesh
import bpy
import numpy as np
import pytest

from conftest import ROOT
from test_sculpture import load, tube
from test_ui_live_export import draw, operators, texts
from addon_state import building
from blender_manifold_addon import names

lib3mf = pytest.importorskip("lib3mf")
manifold3d = pytest.importorskip("manifold3d")


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("services.connect"), load("model.features"), load("generators").KINDS


@pytest.fixture
def built(mods):
    """The two-funnel tube, built, with its lower funnel active."""
    coll, low, _ = tube(mods)
    building().build(coll)
    bpy.context.view_layer.objects.active = low
    return coll


def checks():
    return load("services.print_checks")


def findings_of(coll, check=None):
    return [f for f in checks().report_of(coll).data["findings"] if check in (None, f["check"])]


def mesh_arrays(mesh):
    co = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3), [tuple(p.vertices) for p in mesh.polygons]


def solid_of(vertices, triangles):
    return manifold3d.Manifold(manifold3d.Mesh(vert_properties=np.asarray(vertices, np.float32),
                                               tri_verts=np.asarray(triangles, np.uint32)))


def read_3mf(path):
    """(model, vertices, triangles, per-triangle property ids) read with lib3mf."""
    model = lib3mf.get_wrapper().CreateModel()
    model.QueryReader("3mf").ReadFromFile(str(path))
    objects = model.GetMeshObjects()
    assert objects.MoveNext()
    mesh = objects.GetCurrentMeshObject()
    vertices = np.array([v.Coordinates[0:3] for v in mesh.GetVertices()])
    triangles = np.array([t.Indices[0:3] for t in mesh.GetTriangleIndices()])
    props = [mesh.GetTriangleProperties(i).PropertyIDs[0] for i in range(len(triangles))]
    return model, vertices, triangles, np.array(props)


# ---------------------------------------------------------------- settings

def test_preferences_start_from_the_core_printer_and_a_sculpture_can_override(prefs, built):
    core = load("core.printer").PrinterSettings()
    for name in ("min_wall", "min_gap", "min_bore", "overhang_angle"):
        assert getattr(prefs, name) == pytest.approx(getattr(core, name))
    assert tuple(prefs.bed_size) == pytest.approx(core.bed_size)
    for name in ("min_wall", "min_gap", "min_bore", "overhang_angle", "bed_size"):
        assert type(prefs).bl_rna.properties[name].description

    sculpture = load("model.sculpture")
    p = sculpture.settings(built).printing
    size = np.array(checks().run(built).data["size_mm"])
    assert not findings_of(built, "bed")
    prefs.bed_size = tuple(size.min() / 2 for _ in range(3))  # too small every way
    prefs.min_bore = 50.0  # the tube's bore is about 21 mm
    assert checks().stale(built)
    checks().run(built)
    [bed] = findings_of(built, "bed")
    assert bed["severity"] == "error" and f"{size.min() / 2:g} mm" in bed["message"]
    bores = findings_of(built, "bore")
    assert bores and all("less than 50 mm" in f["message"] for f in bores
                         if f["element"] == "face")

    assert bpy.ops.object.manifold_override_printer(on=True) == {"FINISHED"}
    assert p.override_printer  # and starts from the preferences' printer
    assert tuple(p.bed_size) == pytest.approx(tuple(prefs.bed_size)) and p.min_bore == 50
    p.bed_size, p.min_bore = (1000.0, 1000.0, 1000.0), 5.0
    checks().run(built)
    assert not findings_of(built, "bed") and not findings_of(built, "bore")
    assert checks().report_of(built).data["bed_size_mm"] == [1000.0] * 3


def test_the_thinnest_wall_is_held_to_the_printers_minimum(prefs, built):
    sculpture = load("model.sculpture")
    s = sculpture.settings(built)
    thinnest = json.loads(s.last_report)["solid"]["min_wall"]["value"] * s.mm_per_unit
    prefs.min_wall = thinnest * 0.99
    checks().run(built)
    assert not findings_of(built, "wall")
    prefs.min_wall = thinnest * 1.01
    checks().run(built)
    [wall] = findings_of(built, "wall")
    assert wall["severity"] == "error" and f"{thinnest:.2f} mm" in wall["message"]


def test_pose_and_fit_decide_the_print_size(built):
    sculpture = load("model.sculpture")
    s = sculpture.settings(built)
    as_modelled = np.array(checks().run(built).data["size_mm"])
    bbox = np.array(json.loads(s.last_report)["solid"]["bbox"])
    assert as_modelled == pytest.approx(s.mm_per_unit * (bbox[1] - bbox[0]), rel=1e-6)
    s.printing.scale, s.printing.fit_mm = "FIT", 60.0
    fitted = np.array(checks().run(built).data["size_mm"])
    assert fitted.max() == pytest.approx(60.0) and fitted == pytest.approx(
        as_modelled * 60.0 / as_modelled.max())
    s.printing.pose = "auto"
    report = checks().run(built).data
    rotation = np.array(report["pose"])
    assert rotation @ rotation.T == pytest.approx(np.eye(3), abs=1e-9)
    assert max(report["size_mm"]) == pytest.approx(60.0)


def test_the_panel_shows_the_support_volume_of_the_report(built):
    """Beside the support area, the volume of the support columns (what the
    automatic pose minimises), as the JSON report has it."""
    ui = load("ui.panels")
    assert bpy.ops.object.manifold_print_checks() == {"FINISHED"}
    volume = checks().report_of(built).data["support_volume_mm3"]
    assert volume > 0  # the tube's funnels overhang
    shown = texts(draw(ui.VIEW3D_PT_manifold_checks))
    at = shown.index("Support volume")
    assert shown[at + 1] == f"{volume:.0f} mm³"
    # a report kept before the volume was measured says so, not a number
    assert ui.support_volume_text(None) == "Not measured: run again"


# ---------------------------------------------------------------- findings

def test_findings_are_listed_with_select_buttons_that_select_their_faces(mods, built):
    sculpture = mods[0]
    ui = load("ui.panels")
    log = draw(ui.VIEW3D_PT_manifold_checks)
    assert "object.manifold_print_checks" in operators(log)
    assert "Print size" in texts(log)  # before any print check: the size as modelled
    assert bpy.ops.object.manifold_print_checks() == {"FINISHED"}
    found = findings_of(built)
    [overhang] = [i for i, f in enumerate(found) if f["check"] == "overhang"]

    log = draw(ui.VIEW3D_PT_manifold_checks)
    shown = texts(log)
    for f in found:
        assert any(f["message"][:20] in line for line in shown), f["message"]
    selects = [kw for name, kw in log if name == "operator"
               and kw["operator"] == "object.manifold_select_finding"]
    assert [kw["set"]["index"] for kw in selects] == \
        [i for i, f in enumerate(found) if f["indices"]]

    assert bpy.ops.object.manifold_select_finding(index=overhang) == {"FINISHED"}
    result = sculpture.settings(built).result
    assert bpy.context.active_object == result and result.mode == "EDIT"
    bpy.ops.object.mode_set(mode="OBJECT")
    mesh = result.data
    picked = np.flatnonzero([p.select for p in mesh.polygons])
    assert picked.tolist() == found[overhang]["indices"] and len(picked)

    # the overhang map is the same faces, and they look down (the pose is as modelled)
    flags = np.zeros(len(mesh.polygons), bool)
    mesh.attributes[checks().OVERHANG_ATTRIBUTE].data.foreach_get("value", flags)
    assert np.flatnonzero(flags).tolist() == picked.tolist()
    normals = np.array([p.normal for p in mesh.polygons])
    low = np.array([min(mesh.vertices[v].co.z for v in p.vertices) for p in mesh.polygons])
    on_bed = low <= low.min() + 1e-4
    assert (normals[picked, 2] < -math.sin(math.radians(40))).all()
    steep = (normals[:, 2] < -math.sin(math.radians(50))) & ~on_bed
    assert set(np.flatnonzero(steep)) <= set(picked)
    colour = mesh.color_attributes[checks().OVERHANG_COLOR]
    assert colour.domain == "CORNER" and len(colour.data) == len(mesh.loops)
    red = np.array([colour.data[p.loop_start].color[0] > 0.85 and colour.data[p.loop_start]
                    .color[1] < 0.3 for p in mesh.polygons])
    assert np.array_equal(red, flags)


def test_select_refuses_a_stale_check(mods, built):
    sculpture = mods[0]
    checks().run(built)
    sculpture.settings(built).printing.pose = "stand"
    with pytest.raises(RuntimeError, match="changed since its print checks"):
        bpy.ops.object.manifold_select_finding(index=0)


# ---------------------------------------------------------------- 3MF

def test_3mf_is_posed_and_fitted_on_the_bed_in_millimetres(mods, built, tmp_path, prefs):
    sculpture = mods[0]
    s = sculpture.settings(built)
    s.printing.pose, s.printing.scale, s.printing.fit_mm = "stand", "FIT", 80.0
    path = tmp_path / "tube.3mf"
    assert bpy.ops.export_mesh.manifold_3mf(filepath=str(path)) == {"FINISHED"}
    model, back, triangles, _ = read_3mf(path)
    assert model.GetUnit() == lib3mf.ModelUnit.MilliMeter
    assert back[:, 2].min() == pytest.approx(0.0, abs=1e-4)
    assert np.ptp(back, axis=0).max() == pytest.approx(80.0, rel=1e-5)
    centre = (back.min(axis=0) + back.max(axis=0)) / 2
    assert centre[:2] == pytest.approx(np.array(prefs.bed_size[:2]) / 2, abs=1e-3)
    solid = solid_of(back, triangles)
    assert solid.status() == manifold3d.Error.NoError
    # the same solid, scaled: volumes in the cube of the scale
    points, faces = mesh_arrays(s.result.data)
    tris = [(f[0], f[k], f[k + 1]) for f in faces for k in range(1, len(f) - 1)]
    original = solid_of(points, tris)
    k = checks().report_of(built).data["mm_per_unit"]
    assert solid.volume() == pytest.approx(original.volume() * k ** 3, rel=1e-4)
    assert sorted(np.ptp(back, axis=0)) == pytest.approx(
        sorted(checks().report_of(built).data["size_mm"]), abs=1e-3)


def test_3mf_with_two_materials_gives_each_sheet_its_own(mods, built, tmp_path):
    sculpture = mods[0]
    path = tmp_path / "sheets.3mf"
    assert bpy.ops.export_mesh.manifold_3mf(filepath=str(path), two_materials=True) == \
        {"FINISHED"}
    _, _, triangles, props = read_3mf(path)
    mesh = sculpture.settings(built).result.data
    sheet = np.zeros(len(mesh.polygons), np.int32)
    mesh.attributes[names.SHEET_ATTRIBUTE].data.foreach_get("value", sheet)
    per_triangle = np.repeat(sheet, [len(p.vertices) - 2 for p in mesh.polygons])
    assert len(set(props)) == 2
    first, second = sorted(set(props))
    assert np.array_equal(props == second, per_triangle == 2)


def test_3mf_export_refuses_error_findings_unless_anyway(mods, built, tmp_path, prefs):
    prefs.bed_size = (5.0, 5.0, 5.0)
    path = tmp_path / "big.3mf"
    with pytest.raises(RuntimeError, match="Nothing written: .*larger than the bed"):
        bpy.ops.export_mesh.manifold_3mf(filepath=str(path))
    assert not path.exists()
    assert findings_of(built, "bed")  # the export ran the checks and kept them
    assert bpy.ops.export_mesh.manifold_3mf(filepath=str(path), anyway=True) == {"FINISHED"}
    _, back, triangles, _ = read_3mf(path)
    assert solid_of(back, triangles).status() == manifold3d.Error.NoError


# ---------------------------------------------------------------- Make Printable

def moebius_band(name="Band", segments=24, radius=1.0, width=0.4):
    """A Möbius band modelled by hand: a ring of quads, two rows across, whose
    last row joins the first turned over."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    rows = []
    for i in range(segments):
        t = 2 * math.pi * i / segments
        centre = np.array([math.cos(t), math.sin(t), 0.0]) * radius
        across = (math.cos(t / 2) * np.array([math.cos(t), math.sin(t), 0.0])
                  + math.sin(t / 2) * np.array([0.0, 0.0, 1.0]))
        rows.append([bm.verts.new(centre + s * width / 2 * across) for s in (-1, 0, 1)])
    for i in range(segments):
        a, b = rows[i], rows[(i + 1) % segments]
        if i == segments - 1:
            b = b[::-1]  # the half twist
        for j in range(2):
            bm.faces.new((a[j], b[j], b[j + 1], a[j + 1]))
    bm.to_mesh(mesh)
    bm.free()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def assert_printable_from(obj, sides):
    sculpture = load("model.sculpture")
    coll = sculpture.of_object(obj)
    assert coll is not None and coll.name == f"{obj.name} Printable"
    report = json.loads(sculpture.settings(coll).last_report)
    assert report["sides"] == sides and report["solid"]["valid"]
    points, faces = mesh_arrays(sculpture.settings(coll).result.data)
    tris = [(f[0], f[k], f[k + 1]) for f in faces for k in range(1, len(f) - 1)]
    assert solid_of(points, tris).status() == manifold3d.Error.NoError
    found = findings_of(coll)
    assert found and all(f["severity"] in ("error", "warning") and f["message"] for f in found)
    assert set(checks().report_of(coll).data) >= {"pose", "support_area_mm2", "stable", "min_gap_mm",
                                             "min_bore_mm", "size_mm"}
    return coll


def test_make_printable_on_a_hand_made_moebius_band(mods, tmp_path):
    obj = moebius_band()
    obj.location = (0.5, 0.0, 1.0)
    bpy.context.view_layer.update()
    before = mesh_arrays(obj.data)
    homes = [c.name for c in obj.users_collection]
    assert bpy.ops.object.manifold_make_printable(levels=2, thickness_mm=2.0) == {"FINISHED"}
    coll = assert_printable_from(obj, sides=1)
    after = mesh_arrays(obj.data)
    assert np.array_equal(after[0], before[0]) and after[1] == before[1]
    assert set(homes) < {c.name for c in obj.users_collection}
    # its export is a sculpture's
    bpy.context.view_layer.objects.active = obj
    path = tmp_path / "band.3mf"
    bpy.ops.export_mesh.manifold_3mf(filepath=str(path), anyway=True)
    _, back, triangles, _ = read_3mf(path)
    assert solid_of(back, triangles).status() == manifold3d.Error.NoError
    assert back[:, 2].min() == pytest.approx(0.0, abs=1e-4)
    assert load("model.sculpture").settings(coll).printing.pose == "model"


def test_make_printable_on_an_imported_obj(mods):
    path = ROOT / "examples" / "trefoil_band.obj"
    assert bpy.ops.wm.obj_import(filepath=str(path)) == {"FINISHED"}
    obj = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.object.manifold_make_printable(levels=1, thickness_mm=1.5, mm_per_unit=1.0,
                                                  pose="stand") == {"FINISHED"}
    control = load("core.pipeline").build(load("core.io").read_obj(path), 0).topology.summary()
    coll = assert_printable_from(obj, sides=control["sides"])
    s = load("model.sculpture").settings(coll)
    assert (s.mm_per_unit, s.printing.pose) == (1.0, "stand")
    assert checks().report_of(coll).data["pose_mode"] == "stand"


def t_junction(name="Fin"):
    """Three quads on one edge: not a surface."""
    mesh = bpy.data.meshes.new(name)
    verts = [(0, 0, 0), (0, 0, 1), (1, 0, 0), (1, 0, 1), (-1, 0, 0), (-1, 0, 1),
             (0, 1, 0), (0, 1, 1)]
    mesh.from_pydata(verts, [], [(0, 2, 3, 1), (0, 1, 5, 4), (0, 6, 7, 1)])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    return obj


def snapshot():
    return (sorted(bpy.data.objects.keys()), sorted(bpy.data.meshes.keys()),
            sorted(bpy.data.collections.keys()))


@pytest.mark.parametrize("make, options, said", [
    (t_junction, {}, "cannot be made printable: .*Fin"),
    (lambda: moebius_band(segments=96), {"levels": 7},
     "cannot be made printable: .*6,291,456 faces"),
])
def test_bad_input_is_refused_and_the_object_left_as_it_was(mods, make, options, said):
    obj = make()
    before, data, homes = mesh_arrays(obj.data), snapshot(), list(obj.users_collection)
    with pytest.raises(RuntimeError, match=said):
        bpy.ops.object.manifold_make_printable(**options)
    after = mesh_arrays(obj.data)
    assert np.array_equal(after[0], before[0]) and after[1] == before[1]
    assert snapshot() == data and list(obj.users_collection) == homes
    assert load("model.sculpture").of_object(obj) is None


def test_make_printable_is_only_offered_for_a_plain_mesh(mods, built):
    assert not bpy.ops.object.manifold_make_printable.poll()  # a feature is active
    obj = moebius_band()
    assert bpy.ops.object.manifold_make_printable.poll()
    assert "object.manifold_make_printable" in operators(draw(load("ui.panels").VIEW3D_PT_manifold_sculpture))
    bpy.context.view_layer.objects.active = None
    assert not bpy.ops.object.manifold_make_printable.poll()
    assert obj.name in bpy.data.objects


# ---------------------------------------------------------------- saved

def test_findings_and_the_overhang_map_survive_save_and_reload(mods, built, tmp_path):
    report = checks().run(built).data
    path = str(tmp_path / "checked.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    coll = bpy.data.collections["Tube"]
    assert checks().report_of(coll).data == report
    assert not checks().stale(coll)
    mesh = load("model.sculpture").settings(coll).result.data
    flags = np.zeros(len(mesh.polygons), bool)
    mesh.attributes[checks().OVERHANG_ATTRIBUTE].data.foreach_get("value", flags)
    [overhang] = findings_of(coll, "overhang")
    assert np.flatnonzero(flags).tolist() == overhang["indices"]
