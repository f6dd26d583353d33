"""Surgery on the connecting sheet through the real operators, in the
connector's Edit Mode: what each says before it cuts is what the build then
reports; it stays in Edit Mode, refuses with a reason and changes nothing
where it cannot apply, and undo takes it back."""

import importlib

import bmesh
import bpy
import numpy as np
import pytest

from addon_state import MODULE, building
from test_topology_preview import after, said
from test_units import reports

NX, NY = 6, 3


def load(name):
    return importlib.import_module(f"{MODULE}.{name}")


@pytest.fixture
def sheet(empty_scene):
    """A sculpture of one wavy connector sheet of NX × NY quads (face j*NX+i
    at column i, row j), the connector active."""
    sculpture = load("model.sculpture")
    coll = sculpture.new("Sheet")
    s = sculpture.settings(coll)
    s.levels, s.thickness_mm, s.mm_per_unit, s.live = 1, 2.0, 20.0, False
    conn, _ = sculpture.ensure_connector(coll)
    m = NX + 1
    verts = [(i, j, 0.2 * np.sin(i + 2 * j)) for j in range(NY + 1) for i in range(m)]
    faces = [(j * m + i, j * m + i + 1, (j + 1) * m + i + 1, (j + 1) * m + i)
             for j in range(NY) for i in range(NX)]
    conn.data.from_pydata(verts, [], faces)
    conn.data.update()
    for obj in bpy.context.selected_objects:
        obj.select_set(False)
    conn.select_set(True)
    bpy.context.view_layer.objects.active = conn
    return sculpture, coll, conn


def edit_with(conn, faces):
    """Edit Mode on the connector with ``faces`` selected (only), in face select mode."""
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    bpy.context.tool_settings.mesh_select_mode = (False, False, True)
    bpy.ops.object.mode_set(mode="EDIT")
    bm = bmesh.from_edit_mesh(conn.data)
    for elements in (bm.verts, bm.edges, bm.faces):
        for e in elements:
            e.select_set(False)
    bm.faces.ensure_lookup_table()
    for f in faces:
        bm.faces[f].select_set(True)
    bmesh.update_edit_mesh(conn.data)


def built(sculpture, coll):
    bpy.ops.object.mode_set(mode="OBJECT")
    r = building().build(coll).report.data
    assert r["solid"]["genus"] == r["solid"]["expected_genus"]
    return r["borders"], r["sides"], r["euler"], r["genus"]


@pytest.mark.parametrize("run, words", [
    (lambda: bpy.ops.object.manifold_add_handle(side_a="FRONT", side_b="FRONT"),
     "adds a handle"),
    (lambda: bpy.ops.object.manifold_add_handle(side_a="FRONT", side_b="BACK"),
     "makes the surface single-sided"),
    (lambda: bpy.ops.object.manifold_punch_hole(), "opens a new rim"),
    (lambda: bpy.ops.object.manifold_grow_funnel(length=1.5, side="BACK"), "opens a new rim"),
    (lambda: bpy.ops.object.manifold_grow_bulb(), "keeps the topology"),
])
def test_surgery_says_what_the_build_then_reports(sheet, run, words, no_errors_printed):
    sculpture, coll, conn = sheet
    faces = [7, 10] if "handle" in words or "single" in words else [8]
    edit_with(conn, faces)
    reports(no_errors_printed)
    assert run() == {"FINISHED"}
    assert bpy.context.mode == "EDIT_MESH"  # Edit Mode as it was found
    line = said(no_errors_printed)
    assert line.endswith(words), line
    assert after(line) == built(sculpture, coll)


def test_the_tooltip_says_before_what_the_cut_then_does(sheet, no_errors_printed):
    """Add Handle's tooltip, for a button's options, on the faces selected now."""
    sculpture, coll, conn = sheet
    op = load("operators.surgery").OBJECT_OT_manifold_add_handle

    class Button:
        side_a, side_b, rows = "FRONT", "BACK", 0

    edit_with(conn, [7, 10])
    tooltip = op.description(bpy.context, Button())
    assert tooltip.startswith(op.bl_description)
    assert tooltip.endswith("makes the surface single-sided"), tooltip
    assert len(bmesh.from_edit_mesh(conn.data).faces) == NX * NY  # nothing cut for a tooltip
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_add_handle(side_a="FRONT", side_b="BACK") == {"FINISHED"}
    assert after(said(no_errors_printed)) == after(tooltip) == built(sculpture, coll)


def test_sculpt_methods_cut_as_the_operators_do(sheet):
    sculpture, coll, conn = sheet
    Sculpt = load("modeling").Sculpt
    sculpt = Sculpt.__new__(Sculpt)  # over the fixture's sculpture
    sculpt.collection = coll
    change = sculpt.add_handle([10], [7], side_a=-1, side_b=1)
    assert change.words() == ["makes the surface single-sided"]
    assert tuple(change.after[1:5]) == built(sculpture, coll)


@pytest.mark.parametrize("faces, why", [
    ([], "Select faces"),
    ([0], "reach the connector's border"),
    ([7, 8], "touch"),
    ([7], "joins two patches"),
])
def test_surgery_refuses_with_a_reason_and_changes_nothing(sheet, faces, why,
                                                           no_errors_printed):
    sculpture, coll, conn = sheet
    if why == "touch":
        faces = [7, 14]  # corner to corner
    edit_with(conn, faces)
    reports(no_errors_printed)
    run = bpy.ops.object.manifold_add_handle if why in ("touch", "joins two patches") \
        else bpy.ops.object.manifold_punch_hole
    with pytest.raises(RuntimeError, match=why):
        run()
    assert bpy.context.mode == "EDIT_MESH"
    bpy.ops.object.mode_set(mode="OBJECT")
    assert len(conn.data.polygons) == NX * NY
    assert sorted(p.index for p in conn.data.polygons if p.select) == sorted(faces)


def test_surgery_outside_the_connector_says_how_to_get_there(sheet):
    op = load("operators.surgery").OBJECT_OT_manifold_punch_hole
    assert not op.poll(bpy.context)
    with pytest.raises(RuntimeError, match="Edit the sculpture's connector"):
        bpy.ops.object.manifold_punch_hole()


def test_undo_takes_back_a_handle(sheet):
    """As test_units.test_undo_takes_back_an_added_feature_and_a_build: undo steps
    pushed as the interface pushes them, undone with a window in the context."""
    sculpture, coll, conn = sheet
    window = bpy.context.window_manager.windows[0]
    edit_with(conn, [7, 10])
    bpy.ops.ed.undo_push(message="Select")
    assert bpy.ops.object.manifold_add_handle() == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Add Handle")
    bpy.ops.object.mode_set(mode="OBJECT")
    grown = len(bpy.data.objects[conn.name].data.polygons)
    assert grown > NX * NY
    bpy.ops.object.mode_set(mode="EDIT")
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    assert len(bpy.data.objects[conn.name].data.polygons) == NX * NY
    bpy.ops.object.mode_set(mode="EDIT")
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.redo() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    assert len(bpy.data.objects[conn.name].data.polygons) == grown


def band_sculpture(rows):
    """Two funnels and a band of ``rows`` rows between them, the connector
    active (its first row's 8 faces are 0-7, on the low funnel's port)."""
    sculpture, features = load("model.sculpture"), load("model.features")
    kinds, connect = load("generators").KINDS, load("services.connect")
    coll = sculpture.new("Band")
    s = sculpture.settings(coll)
    s.levels, s.thickness_mm, s.mm_per_unit, s.live = 1, 2.0, 20.0, False
    low = features.create(kinds["funnel"], {"segments": 8, "rings": 2}, collection=coll)
    high = features.create(kinds["funnel"], {"segments": 8, "rings": 2}, location=(0, 0, 3.0),
                           collection=coll)
    bpy.context.view_layer.update()
    connect.add_band(coll, low, "top", high, "bottom", rows=rows)
    conn = s.connector
    for obj in bpy.context.selected_objects:
        obj.select_set(False)
    conn.select_set(True)
    bpy.context.view_layer.objects.active = conn
    return sculpture, coll, conn, high


@pytest.mark.parametrize("split", [False, True])
def test_a_handle_on_a_bridged_band_follows_its_features(empty_scene, no_errors_printed, split):
    """Faces of a band between two features reach the ports (their rims run
    along port edges, which the features' faces join): the handle grows from
    them, and when a feature moves the rubber sheet carries the new faces.
    Split Tunnel's handle runs across the band's inside instead."""
    sculpture, coll, conn, high = band_sculpture(rows=2)
    edit_with(conn, [0, 4])  # opposite faces of the first row, on the low port
    reports(no_errors_printed)
    if split:
        assert bpy.ops.object.manifold_split_tunnel() == {"FINISHED"}
    else:
        assert bpy.ops.object.manifold_add_handle(side_a="FRONT", side_b="FRONT") \
            == {"FINISHED"}
    line = said(no_errors_printed)
    assert line.endswith("adds a handle"), line
    assert after(line) == built(sculpture, coll)
    if split:  # the new tube crosses the band's inside, about its axis (after the band's 24)
        new = sculpture.connector_sheet(coll)[0].vertices[24:]
        assert np.linalg.norm(new[:, :2].mean(axis=0)) < 0.05
        assert np.linalg.norm(new[:, :2], axis=1).max() < 1.0
    high.location.z = 4.0
    bpy.context.view_layer.update()
    assert after(line) == built(sculpture, coll)


def test_a_hole_across_a_one_row_band_keeps_the_port_vertex_between(empty_scene,
                                                                    no_errors_printed):
    """Two neighbouring faces of a one-row band: the port vertices they share
    with no other connector face stay, on the new rim."""
    sculpture, coll, conn, _ = band_sculpture(rows=1)
    edit_with(conn, [0, 1])
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_punch_hole() == {"FINISHED"}
    line = said(no_errors_printed)
    assert line.endswith("opens a new rim"), line
    assert after(line) == built(sculpture, coll)
