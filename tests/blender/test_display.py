"""Seeing the topology (display.py, the Topology panel, the skeleton pictures): the labels on
every built result, the sheets' colours and the seam, the rims listed, coloured and
selectable, the seam moved where the artist wants it, features coloured by kind."""

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import bpy
import numpy as np
import pytest

from addon_state import MODULE, building
from test_ui_live_export import draw, texts
from blender_manifold_addon.names import DISPLAY_MODES

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
surfaces = importlib.import_module("tests.core.surfaces")
examples = importlib.import_module("blender_manifold_addon.examples")


@pytest.fixture
def mods(empty_scene):
    return {n.rsplit(".", 1)[-1]: importlib.import_module(f"{MODULE}.{n}")
            for n in ("model.sculpture", "services.display", "ui.panels", "generators")}


def ints(mesh, name, domain):
    attr = mesh.attributes[name]
    assert (attr.data_type, attr.domain) == ("INT", domain)
    out = np.zeros(len(attr.data), dtype=np.int32)
    attr.data.foreach_get("value", out)
    return out


def corner_verts(mesh):
    out = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.attributes[".corner_vert"].data.foreach_get("value", out)
    return out


def corner_faces(mesh):
    starts = np.empty(len(mesh.polygons), dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    return np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(mesh.loops))))


def edges_between_sheets(mesh):
    """Vertex pairs of the edges whose two faces are of different sheets, neither a rim,
    from the face attribute alone."""
    sheet = ints(mesh, "manifold_sheet", "FACE")
    cv, cf = corner_verts(mesh), corner_faces(mesh)
    starts = np.r_[0, np.flatnonzero(np.diff(cf)) + 1]
    nxt = np.arange(len(cv)) + 1
    ends = np.append(starts[1:], len(cv))
    nxt[ends - 1] = starts
    faces = {}
    for a, b, f in zip(cv.tolist(), cv[nxt].tolist(), cf.tolist()):
        faces.setdefault((min(a, b), max(a, b)), []).append(f)
    return {e for e, fs in faces.items()
            if 0 not in sheet[fs] and sheet[fs[0]] != sheet[fs[1]]}


def seam_pairs(mesh):
    on = ints(mesh, "manifold_seam", "EDGE").astype(bool)
    verts = np.empty(2 * len(mesh.edges), dtype=np.int64)
    mesh.edges.foreach_get("vertices", verts)
    return {tuple(sorted(e)) for e in verts.reshape(-1, 2)[on].tolist()}


def colors(mesh):
    attr = mesh.color_attributes["manifold_display"]
    assert (attr.domain, attr.data_type) == ("CORNER", "BYTE_COLOR")
    assert mesh.color_attributes.active_color.name == "manifold_display"
    out = np.empty(4 * len(attr.data), dtype=np.float32)
    attr.data.foreach_get("color_srgb", out)
    return out.reshape(-1, 4)[:, :3]


def connector_sculpture(mods, surface, levels=2):
    """A sculpture of nothing but a connector holding ``surface``, built."""
    sculpture = mods["sculpture"]
    coll = sculpture.new("Plain")
    conn = sculpture.settings(coll).connector
    mesh = surface.mesh
    conn.data.from_pydata(mesh.vertices.tolist(), [], [list(f) for f in mesh.faces()])
    conn.data.update()
    sculpture.settings(coll).levels = levels
    report = building().build(coll).report.data
    bpy.context.view_layer.objects.active = sculpture.settings(coll).result
    return coll, report


def check_labels(mods, coll, report):
    """What every built result carries: sheets, border loops, kinds and the seam."""
    s = mods["sculpture"].settings(coll)
    mesh = s.result.data
    sheet = ints(mesh, "manifold_sheet", "FACE")
    assert {1, 2} <= set(np.unique(sheet)) <= {0, 1, 2}
    assert (0 in sheet) == (report["borders"] > 0)
    border = ints(mesh, "manifold_border", "POINT")
    assert set(np.unique(border)) - {0} == set(range(1, report["borders"] + 1))
    assert len(report["border_lengths"]) == report["borders"]
    kinds = ints(mesh, "manifold_kind", "FACE")
    assert set(np.unique(kinds)) <= set(mods["display"].KIND_COLORS)
    seam = seam_pairs(mesh)
    assert seam == edges_between_sheets(mesh)
    assert bool(seam) == (report["sides"] == 1)
    # marked for Edit Mode too
    marked = np.zeros(len(mesh.edges), dtype=bool)
    mesh.edges.foreach_get("use_seam", marked)
    assert np.array_equal(marked, ints(mesh, "manifold_seam", "EDGE").astype(bool))


@pytest.mark.parametrize("name", examples.available())
def test_every_example_result_carries_its_labels(mods, name):
    sculpture = mods["sculpture"]
    coll = examples.module(name).build()
    sculpture.settings(coll).levels = 1
    check_labels(mods, coll, building().build(coll).report.data)


@pytest.mark.parametrize("surface, sides", [(surfaces.torus(12, 6), 2),
                                            (surfaces.klein_bottle(), 1)],
                         ids=["torus", "klein bottle"])
def test_closed_surfaces_two_sheets_and_a_seam_exactly_when_single_sided(mods, surface, sides):
    coll, report = connector_sculpture(mods, surface)
    assert (report["borders"], report["sides"]) == (0, sides)
    check_labels(mods, coll, report)
    mesh = mods["sculpture"].settings(coll).result.data
    assert set(np.unique(ints(mesh, "manifold_sheet", "FACE"))) == {1, 2}
    # shown: the two sheets in their colours, the faces along the seam dark
    assert bpy.ops.object.manifold_display(mode="SHEETS") == {"FINISHED"}
    rgb = colors(mesh)
    display = mods["display"]
    dark = np.all(np.abs(rgb - display.SEAM_COLOR) < 2 / 255, axis=1)
    assert dark.any() == (sides == 1)
    for label in (1, 2):
        assert np.all(np.abs(rgb[~dark] - display.SHEET_COLORS[label]) < 2 / 255, axis=1).any()
    assert bpy.context.scene.display.shading.color_type == "VERTEX"
    assert bpy.ops.object.manifold_display(mode="PLAIN") == {"FINISHED"}
    assert "manifold_display" not in mesh.color_attributes
    assert bpy.context.scene.display.shading.color_type == "MATERIAL"


def rim_lengths(mesh):
    """Each border loop's length along the middle of its rim faces, from the mesh alone:
    a rim quad joins points 2v, 2v + 1 of border vertex v to those of its neighbour."""
    sheet = ints(mesh, "manifold_sheet", "FACE")
    border = ints(mesh, "manifold_border", "POINT")
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3).astype(np.float64)
    cv, cf = corner_verts(mesh), corner_faces(mesh)
    lengths = np.zeros(border.max())
    for f in np.flatnonzero(sheet == 0):
        a, b = sorted(set((cv[cf == f] // 2).tolist()))
        mid = [(co[2 * v] + co[2 * v + 1]) / 2 for v in (a, b)]
        lengths[border[2 * a] - 1] += np.linalg.norm(mid[0] - mid[1])
    return lengths


def test_rims_listed_with_their_lengths_coloured_and_selected(mods):
    sculpture, ui, display = mods["sculpture"], mods["panels"], mods["display"]
    assert bpy.ops.object.manifold_add_example(example="dyck_ring_5") == {"FINISHED"}
    [coll] = [c for c in bpy.data.collections if sculpture.is_sculpture(c)]
    s = sculpture.settings(coll)
    report = sculpture.report_of(coll)
    rows = ui.rim_rows(report, bpy.context.scene)
    assert [k for k, _, _ in rows] == list(range(1, report.borders + 1))
    assert report.borders > 1
    mesh = s.result.data
    assert np.allclose(report.border_lengths, rim_lengths(mesh), rtol=1e-4)
    units = importlib.import_module(f"{MODULE}.bl.units")
    assert [length for _, length, _ in rows] == [units.length(bpy.context.scene, x)
                                                 for x in report.border_lengths]
    # each rim in its own colour, the rest plain
    assert bpy.ops.object.manifold_display(mode="RIMS") == {"FINISHED"}
    assert s.display == "RIMS"
    rgb = colors(mesh)
    border = ints(mesh, "manifold_border", "POINT")[corner_verts(mesh)]
    for k in range(1, report.borders + 1):
        assert np.allclose(rgb[border == k], display.RIM_COLORS[(k - 1) % 8], atol=2 / 255)
    assert np.allclose(rgb[border == 0], display.PLAIN_COLOR, atol=2 / 255)
    for k in (1, report.borders):
        assert bpy.ops.object.manifold_select_rim(index=k) == {"FINISHED"}
        assert bpy.context.active_object == s.result and s.result.mode == "EDIT"
        bpy.ops.object.mode_set(mode="OBJECT")
        picked = np.zeros(len(mesh.vertices), dtype=bool)
        mesh.vertices.foreach_get("select", picked)
        assert np.array_equal(np.flatnonzero(picked),
                              np.flatnonzero(ints(mesh, "manifold_border", "POINT") == k))
    with pytest.raises(RuntimeError, match="no rim"):
        bpy.ops.object.manifold_select_rim(index=report.borders + 1)
    # the Topology panel: the display option, and a Select button per rim
    log = draw(ui.VIEW3D_PT_manifold_topology)
    modes = [kw for name, kw in log
             if name == "operator" and kw["operator"] == "object.manifold_display"]
    assert [(kw["set"]["mode"], kw["depress"]) for kw in modes] == [
        (mode, mode == "RIMS") for mode, _, _ in DISPLAY_MODES]
    buttons = [kw for name, kw in log
               if name == "operator" and kw["operator"] == "object.manifold_select_rim"]
    assert [kw["set"]["index"] for kw in buttons] == list(range(1, report.borders + 1))
    assert [length for _, length, _ in rows] == [t for t in texts(log) if t in
                                                 {length for _, length, _ in rows}]


def test_features_coloured_by_kind(mods):
    sculpture, display, generators = mods["sculpture"], mods["display"], mods["generators"]
    classes = {k.colour for k in generators.KINDS.values()} | {
        patch.colour for k in generators.KINDS.values() for patch in k.patches if patch.colour}
    assert classes == set(display.KIND_CODES)
    assert bpy.ops.object.manifold_add_example(example="interruption") == {"FINISHED"}
    [coll] = [c for c in bpy.data.collections if sculpture.is_sculpture(c)]
    s = sculpture.settings(coll)
    assert bpy.ops.object.manifold_display(mode="KINDS") == {"FINISHED"}
    mesh = s.result.data
    kinds = ints(mesh, "manifold_kind", "FACE")
    # Interruption: a rim, a funnel, three tunnels and the connecting mesh
    assert set(np.unique(kinds)) == {display.RIM, display.FUNNEL, display.TUNNEL,
                                     display.CONNECTING}
    rgb = colors(mesh)
    face = corner_faces(mesh)
    for code, color in display.KIND_COLORS.items():
        assert np.allclose(rgb[kinds[face] == code], color, atol=2 / 255)


def nearest(points, targets):
    d = np.linalg.norm(points[:, None, :] - targets[None, :, :], axis=2)
    return d.argmin(axis=1)


def seam_points_near(mesh, conn, faces):
    """Whether every point on the result's seam is nearest to a vertex of the connector's
    ``faces`` (a point on a subdivided control edge lies nearest one of its ends)."""
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    on = sorted({v for e in seam_pairs(mesh) for v in e})
    mid = (co[[2 * (v // 2) for v in on]] + co[[2 * (v // 2) + 1 for v in on]]) / 2
    cverts = np.array([v.co[:] for v in conn.data.vertices])
    ours = {v for f in faces for v in conn.data.polygons[f].vertices}
    return all(int(i) in ours for i in nearest(mid, cverts))


def test_move_seam_here_runs_it_along_the_selected_faces(mods):
    sculpture = mods["sculpture"]
    around, across = 24, 3
    coll, report = connector_sculpture(mods, surfaces.twisted_ring(1, around, across))
    assert report["sides"] == 1
    s = sculpture.settings(coll)
    conn = s.connector
    mesh = s.result.data
    # a strip across the band, where the seam is not yet
    columns = [list(range(across * j, across * j + across)) for j in range(around)]
    strip = next(c for c in columns[::-1] if not seam_points_near(mesh, conn, c))
    bpy.context.view_layer.objects.active = conn
    conn.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.object.mode_set(mode="OBJECT")
    picked = np.zeros(len(conn.data.polygons), dtype=bool)
    picked[strip] = True
    conn.data.polygons.foreach_set("select", picked)
    bpy.ops.object.mode_set(mode="EDIT")
    assert bpy.ops.object.manifold_move_seam() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    mesh = s.result.data
    assert seam_points_near(mesh, conn, strip)
    # still a valid labelling: the seam is where the sheets meet, and shown
    check_labels(mods, coll, json.loads(s.last_report))
    assert s.display == "SHEETS"


def test_move_seam_here_needs_selected_connector_faces(mods):
    coll, _ = connector_sculpture(mods, surfaces.twisted_ring(1, 16, 2), levels=1)
    conn = mods["sculpture"].settings(coll).connector
    bpy.context.view_layer.objects.active = conn
    assert not bpy.ops.object.manifold_move_seam.poll()
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="DESELECT")
    with pytest.raises(RuntimeError, match="Select the faces of"):
        bpy.ops.object.manifold_move_seam()
    bpy.ops.object.mode_set(mode="OBJECT")


def picture(path):
    image = bpy.data.images.load(str(path))
    try:
        px = np.empty(image.size[0] * image.size[1] * image.channels, dtype=np.float32)
        image.pixels.foreach_get(px)
        return px.reshape(image.size[1], image.size[0], image.channels)[..., :3]
    finally:
        bpy.data.images.remove(image)


def kind_pixels(rgb, display):
    """How many pixels are near each kind's colour as lit (its hue, roughly)."""
    flat = rgb.reshape(-1, 3)
    out = {}
    for code, color in display.KIND_COLORS.items():
        c = np.array(color) / max(color)
        shade = flat / np.maximum(flat.max(axis=1, keepdims=True), 1e-6)
        out[code] = int((np.linalg.norm(shade - c, axis=1) < 0.25).sum())
    return out


def test_batch_skeleton_picture_shows_every_kind(mods, tmp_path):
    png = tmp_path / "skeleton.png"
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", "interruption",
                          "--levels", "1", "--skeleton-png", png, "--quiet"],
                         cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    counts = kind_pixels(picture(png), mods["display"])
    assert all(n > 200 for n in counts.values()), counts


def test_gallery_skeleton_pictures_exist_and_are_not_blank(mods):
    record = json.loads((ROOT / "docs" / "gallery" / "gallery.json").read_text())
    for entry in record:
        png = ROOT / entry["skeleton"]
        assert png.name == f"{entry['name']}-skeleton.png"
        rgb = picture(png)
        background = rgb[0, 0]
        assert (np.abs(rgb - background).max(axis=2) > 0.1).mean() > 0.05, entry["name"]
        counts = kind_pixels(rgb, mods["display"])
        assert sum(n > 100 for n in counts.values()) >= 1, entry["name"]
