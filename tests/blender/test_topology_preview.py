"""The topology preview of the connecting operators: what their redo panel and
report say before the change is made is what the build then reports."""

import importlib
import re

import bpy
import numpy as np
import pytest

from addon_state import MODULE, building
from test_units import reports

FIGURES = re.compile(r"b (-?\d+) → (-?\d+), s (\d) → (\d), χ (-?\d+) → (-?\d+), "
                     r"genus (-?\d+) → (-?\d+)")


def load(name):
    return importlib.import_module(f"{MODULE}.{name}")


def after(line):
    """(b, s, χ, genus) after the change, from a preview line."""
    found = FIGURES.search(line)
    assert found, line
    return tuple(int(found.group(k)) for k in (2, 4, 6, 8))


def built(sculpture, coll):
    """(b, s, χ, genus) the build reports, whose solid has the genus the
    surface's topology asks for (a twisted band may run through itself:
    that fails the print checks, not the topology)."""
    r = building().build(coll).report.data
    assert r["solid"]["genus"] == r["solid"]["expected_genus"]
    return r["borders"], r["sides"], r["euler"], r["genus"]


def said(printed):
    """The preview at the end of the operator's last report line."""
    lines = reports(printed)
    assert lines, "the operator said nothing"
    return lines[-1]


class Button:
    """The options a button holds, for an operator's tooltip."""
    port_a, port_b, twist, reverse, rows, curved = "top", "bottom", 0, False, 1, False
    use_arcs, start_a, count_a, start_b, count_b = False, 0, 4, 0, 4

    def __init__(self, **options):
        self.__dict__.update(options)


@pytest.fixture
def two_funnels(empty_scene):
    sculpture, features, kinds = load("model.sculpture"), load("model.features"), load("generators").KINDS
    coll = sculpture.new("Pair")
    s = sculpture.settings(coll)
    s.levels, s.thickness_mm, s.mm_per_unit, s.live = 1, 2.0, 20.0, False
    low = features.create(kinds["funnel"], {"segments": 8, "rings": 2}, collection=coll)
    high = features.create(kinds["funnel"], {"segments": 8, "rings": 2, "bottom_radius": 1.5,
                                             "top_radius": 0.6},
                           location=(0.0, 0.0, 2.5), collection=coll)
    for obj in bpy.context.selected_objects:
        obj.select_set(False)
    low.select_set(True)
    high.select_set(True)
    bpy.context.view_layer.objects.active = high
    bpy.context.view_layer.update()
    return sculpture, coll, low, high


@pytest.mark.parametrize("options", [{}, {"reverse": True, "twist": 3}, {"curved": True},
                                     {"use_arcs": True, "start_a": 0, "count_a": 3,
                                      "start_b": 0, "count_b": 3}])
def test_bridge_ports_says_what_the_build_then_reports(two_funnels, options,
                                                      no_errors_printed):
    """The tooltip before, the report after: the same figures, which the build
    then reports (and an open band is told apart from a closed one)."""
    sculpture, coll, low, high = two_funnels
    op = load("operators.sculpt").OBJECT_OT_manifold_bridge
    before = built(sculpture, coll)
    tooltip = op.description(bpy.context, Button(**options))
    assert tooltip.startswith(op.bl_description) and f"b {before[0]} → " in tooltip
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_bridge(port_a="top", port_b="bottom", **options) \
        == {"FINISHED"}
    line = said(no_errors_printed)
    assert after(line) == after(tooltip) == built(sculpture, coll)
    words = line.split(": ")[-1]
    assert words == ("joins two pieces into one, joins two rims into one" if options.get(
        "use_arcs") else "joins two pieces into one, closes two rims"), line


def connector_in_edit_mode(sculpture, coll):
    conn = sculpture.settings(coll).connector
    for obj in bpy.context.selected_objects:
        obj.select_set(False)
    bpy.context.view_layer.objects.active = conn
    conn.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    return conn


def test_make_facet_says_what_the_build_then_reports(two_funnels, no_errors_printed):
    import bmesh
    sculpture, coll, low, high = two_funnels
    connect = load("services.connect")
    depsgraph = bpy.context.evaluated_depsgraph_get()
    top = connect.port_loop(low, connect.port_number(low, "top"), depsgraph)
    bottom = connect.port_loop(high, connect.port_number(high, "bottom"), depsgraph)
    conn = connector_in_edit_mode(sculpture, coll)
    bm = bmesh.from_edit_mesh(conn.data)
    for p in (top[0], top[1], bottom[1], bottom[0]):
        bm.select_history.add(bm.verts.new(p))
    bmesh.update_edit_mesh(conn.data)
    op = load("operators.sculpt").OBJECT_OT_manifold_facet
    tooltip = op.description(bpy.context, Button(snap_distance=1e-4))
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_make_facet() == {"FINISHED"}
    line = said(no_errors_printed)
    assert line.endswith("joins two pieces into one, joins two rims into one"), line
    bpy.ops.object.mode_set(mode="OBJECT")
    assert after(line) == after(tooltip) == built(sculpture, coll)


def test_anchor_says_what_the_build_then_reports(two_funnels, no_errors_printed):
    """A strip of two quads from the low funnel's top to the high one's bottom,
    drawn by hand: anchoring its ends joins the funnels."""
    sculpture, coll, low, high = two_funnels
    connect = load("services.connect")
    depsgraph = bpy.context.evaluated_depsgraph_get()
    top = connect.port_loop(low, connect.port_number(low, "top"), depsgraph)
    bottom = connect.port_loop(high, connect.port_number(high, "bottom"), depsgraph)
    middle = (top[:2] + bottom[:2]) / 2
    conn = sculpture.settings(coll).connector
    conn.data.from_pydata(np.vstack([top[:2], middle, bottom[:2]]).tolist(), [],
                          [[0, 1, 3, 2], [2, 3, 5, 4]])
    connector_in_edit_mode(sculpture, coll)
    bpy.ops.mesh.select_all(action="SELECT")
    op = load("operators.sculpt").OBJECT_OT_manifold_anchor
    tooltip = op.description(bpy.context, Button(max_distance=0.01))
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_anchor_selected(max_distance=0.01) == {"FINISHED"}
    line = said(no_errors_printed)
    assert "Anchored 4 of 6 vertices" in line
    assert line.endswith("joins three pieces into one, turns three rims into one"), line
    bpy.ops.object.mode_set(mode="OBJECT")
    assert after(line) == after(tooltip) == built(sculpture, coll)


def test_count_coinciding_says_what_merging_then_builds(empty_scene, no_errors_printed):
    sculpture, features, kinds = load("model.sculpture"), load("model.features"), \
        load("generators").KINDS
    coll = sculpture.new("Stack")
    s = sculpture.settings(coll)
    s.levels, s.live = 1, False
    low = features.create(kinds["funnel"], {"segments": 10, "rings": 2}, collection=coll)
    features.create(kinds["funnel"], {"segments": 10, "rings": 2, "bottom_radius": 1.5,
                                      "top_radius": 0.7}, location=(0, 0, 1.5), collection=coll)
    bpy.context.view_layer.objects.active = low
    bpy.context.view_layer.update()
    op = load("operators.sculpt").OBJECT_OT_manifold_count_coinciding
    tooltip = op.description(bpy.context, None)
    reports(no_errors_printed)
    assert bpy.ops.object.manifold_count_coinciding() == {"FINISHED"}
    line = said(no_errors_printed)
    assert "10 border vertices of Stack coincide" in line
    assert "joins two pieces into one, closes two rims)" in line
    s.weld_features = True
    assert after(line) == after(tooltip) == built(sculpture, coll)


@pytest.mark.parametrize("name", ["bridge", "anchor_selected", "make_facet", "add_handle",
                                  "split_tunnel", "punch_hole", "grow_funnel", "grow_bulb"])
def test_each_redo_panel_draws_its_options_then_the_topology(empty_scene, name):
    """The redo panel of every previewing operator, drawn on a recording layout
    that fails on a property, icon or call Blender does not have."""
    from types import SimpleNamespace

    from test_ui_live_export import Layout, texts
    operator = getattr(bpy.ops.object, f"manifold_{name}")
    rna = operator.get_rna_type()
    cls = next(c for c in load("operators").classes if c.bl_idname == operator.idname_py())
    log = []
    values = {p.identifier: getattr(p, "default", None) for p in rna.properties
              if p.identifier != "rna_type"}
    values["topology"] = "b 1 → 1, s 2 → 1, χ 0 → -1, genus 0 → 3\nadds a handle"
    stand_in = SimpleNamespace(layout=Layout(log), bl_rna=rna, **values,
                               **({"shown": cls.shown} if hasattr(cls, "shown") else {}))
    cls.draw(stand_in, bpy.context)
    drawn = [kw["property"] for kind, kw in log if kind == "prop"]
    assert drawn and "topology" not in drawn
    assert texts(log)[-2:] == values["topology"].split("\n")
