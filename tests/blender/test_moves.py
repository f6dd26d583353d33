"""The two-sided → single-sided moves and the topology explorer through the
real operators (issue 23): each says the change before it is made, the build
then reports that topology (and the thickened solid one shell of genus
1 − χ), undo takes it back, a move that cannot apply changes nothing, and
Edit Mode is left as it was found. Cheap: level-1 builds."""

import importlib.util
import json
import re
from pathlib import Path
from types import SimpleNamespace

import bpy
import pytest

from test_sculpture import load
from blender_manifold_addon import names

ROOT = Path(__file__).resolve().parents[2]
FIGURES = ("borders", "sides", "euler", "genus")


@pytest.fixture
def mods(empty_scene):
    return SimpleNamespace(sculpture=load("model.sculpture"), moves=load("services.moves"),
                           connect=load("services.connect"), ops=load("operators.moves"),
                           plans=load("assembly.moves"))


def example(name):
    coll = load(f"examples.{name}").build()
    return coll


def demo(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / "moves" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def activate(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)


def built(m, coll):
    """The topology the build reports (level 1)."""
    m.sculpture.settings(coll).levels = 1
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    report = json.loads(m.sculpture.settings(coll).last_report)
    solid = report["solid"]
    # the thickened wall of a connected surface with a border: genus 1 − χ
    assert solid["genus"] == solid["expected_genus"] == 1 - report["euler"]
    return {k: report[k] for k in FIGURES}


def said_after(text):
    """The after-figures of a change line ("b 1 → 1, s 2 → 1, χ -3 → -3, genus 2 → 4: …")."""
    found = dict(re.findall(r"(b|s|χ|genus) -?\d+ → (-?\d+)", text))
    return {"borders": int(found["b"]), "sides": int(found["s"]), "euler": int(found["χ"]),
            "genus": int(found["genus"])}


def state(m, coll):
    """What a move changes: the features and the connector's faces and records."""
    conn = m.sculpture.connector_of(coll)
    return (sorted(o.name for o in m.sculpture.feature_objects(coll)), len(conn.data.polygons),
            conn.data.get(names.CONNECTIONS_PROPERTY))


def undo_redo(m, name, before, after):
    """Undo goes back to ``before`` (a ``state``), redo to ``after``."""
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert state(m, bpy.data.collections[name]) == before
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.redo() == {"FINISHED"}
    assert state(m, bpy.data.collections[name]) == after


def tooltip(m, op, **props):
    return getattr(m.ops, op).description(bpy.context, SimpleNamespace(**props))


def test_flip_connection_end_turns_fig_20a_into_20b_as_it_said(mods):
    m = mods
    coll = example("dyck_disk4_same_side")
    activate(bpy.data.objects["Disk"])
    assert built(m, coll) == {"borders": 1, "sides": 2, "euler": -3, "genus": 2}
    said = tooltip(m, "OBJECT_OT_manifold_flip_end", connection="1", end="B", target="NEAREST")
    assert "b 1 → 1, s 2 → 1, χ -3 → -3, genus 2 → 4: makes the surface single-sided" in said
    bpy.ops.ed.undo_push(message="Start")
    before = state(m, coll)
    assert bpy.ops.object.manifold_flip_end(connection="1", end="B") == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Flip Connection End")
    after = state(m, coll)
    name = coll.name
    undo_redo(m, name, before, after)
    coll = bpy.data.collections[name]  # undo reloads the file's data: fresh Python objects
    ends = {(c.id, c.a.port, c.b.port)
            for c in m.connect.records(m.sculpture.connector_of(coll).data)}
    # the nearest down stub of stub 4 was held by tube 2: the two swapped
    assert ends == {(1, "stub_1_up", "stub_2_down"), (2, "stub_4_up", "stub_3_down")}
    assert built(m, coll) == said_after(said)
    # the re-routed tubes go round the disk's rim, not through the disk: it prints
    assert json.loads(m.sculpture.settings(coll).last_report)["solid"]["valid"]
    assert all(c.options["via"] for c in m.connect.records(m.sculpture.connector_of(coll).data))


def test_swap_rim_for_moebius_rim_makes_interruption_single_sided(mods):
    m = mods
    coll = example("interruption")
    activate(bpy.data.objects["Rim"])
    said = tooltip(m, "OBJECT_OT_manifold_swap_rim", rim="Rim", size=1.2, lift=0.64,
                   stretch=3.5, undulation=0.45, bridge=1, rows=5, notch_depth=0.1, rows_back=2)
    assert said_after(said) == {"borders": 2, "sides": 1, "euler": -7, "genus": 7}, said
    bpy.ops.ed.undo_push(message="Start")
    before = state(m, coll)
    assert bpy.ops.object.manifold_swap_rim(rim="Rim") == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Swap Rim")
    after = state(m, coll)
    names = after[0]
    assert "Rim" not in names and "Möbius Rim" in names
    assert not [o for o in bpy.data.objects if o.type == "CURVE"]  # the rim's curve went too
    name = coll.name
    undo_redo(m, name, before, after)
    activate(bpy.data.objects["Möbius Rim"])
    assert built(m, bpy.data.collections[name]) == said_after(said)


def test_insert_dyck_disk_and_make_single_sided_close_a_ring_of_four_into_five(mods):
    m = mods
    s = demo("dyck_ring_4_plus_one").ring_of_four()
    coll = s.collection
    activate(bpy.data.objects["Disk 1"])
    said = tooltip(m, "OBJECT_OT_manifold_insert_dyck_disk", connection="4", scale=1.0)
    assert said_after(said) == {"borders": 5, "sides": 1, "euler": -5, "genus": 2}, said
    bpy.ops.ed.undo_push(message="Start")
    before = state(m, coll)
    # Make Single-Sided lists the four tubes' disks, the one furthest back from the view first
    found = m.ops._candidates(bpy.context)
    assert sorted(c.args["connection"] for c in found) == [1, 2, 3, 4]
    view = m.moves.view_direction(bpy.context)
    if view is not None:
        assert [c.depth for c in found] == sorted((c.depth for c in found), reverse=True)
    fourth = next(k for k, c in enumerate(found) if c.args == {"connection": 4})
    assert bpy.ops.object.manifold_make_single_sided("EXEC_DEFAULT", move=str(fourth)) \
        == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Make Single-Sided")
    after = state(m, coll)
    assert len(after[0]) == 5
    name = coll.name
    undo_redo(m, name, before, after)
    assert built(m, bpy.data.collections[name]) == said_after(said)
    bpy.ops.ed.undo_push(message="Build")
    # the same through Insert Dyck Disk, from the start again
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert state(m, bpy.data.collections[name]) == before
    activate(bpy.data.objects["Disk 1"])
    assert bpy.ops.object.manifold_insert_dyck_disk(connection="4") == {"FINISHED"}
    assert state(m, bpy.data.collections[name]) == after


def test_every_variant_the_explorer_lists_builds_to_its_topology(mods):
    m = mods
    coll = example("dyck_disk4_same_side")
    activate(bpy.data.objects["Disk"])
    scene, found, groups = m.moves.explore(coll)
    assert len(found) == 9 and {k[1] for k in groups} == {1, 2}
    bpy.ops.ed.undo_push(message="Start")
    before = state(m, coll)
    window = bpy.context.window_manager.windows[0]
    for v in found[1:]:
        assert bpy.ops.object.manifold_explore("EXEC_DEFAULT", variant=v.number) == {"FINISHED"}
        assert built(m, coll) == dict(zip(FIGURES, v.key()))
        bpy.ops.ed.undo_push(message=f"Variant {v.number}")
        # back to the sculpture as it was: the next variant is of the same list
        with bpy.context.temp_override(window=window, screen=window.screen):
            assert bpy.ops.ed.undo() == {"FINISHED"}
        coll = bpy.data.collections["Dyck Disk Same Side"]
        assert state(m, coll) == before
        activate(bpy.data.objects["Disk"])


def test_moves_refuse_with_the_reason_and_change_nothing(mods, capfd):
    m = mods
    s = load("modeling").Sculpt("Pair")
    low, high = s.feature("funnel"), s.feature("funnel", location=(0.0, 0.0, 3.0))
    s.band(low, "top", high, "bottom", rows=2)
    coll = s.collection
    activate(high)
    before = state(m, coll)
    with pytest.raises(RuntimeError, match="Funnel has no port on the other side of top"):
        bpy.ops.object.manifold_flip_end(connection="1", end="A")
    with pytest.raises(RuntimeError, match="has no recorded tube"):
        bpy.ops.object.manifold_insert_dyck_disk()
    with pytest.raises(RuntimeError, match="has no rim"):
        bpy.ops.object.manifold_swap_rim()
    with pytest.raises(RuntimeError, match="No move makes this sculpture single-sided"):
        bpy.ops.object.manifold_make_single_sided("EXEC_DEFAULT")
    assert state(m, coll) == before
    # an older connector, without records: the explorer says so
    del m.sculpture.connector_of(coll).data[names.CONNECTIONS_PROPERTY]
    with pytest.raises(RuntimeError, match="has no recorded connections"):
        bpy.ops.object.manifold_explore("EXEC_DEFAULT")
    capfd.readouterr()


def test_a_move_leaves_the_connector_in_edit_mode_as_it_found_it(mods):
    m = mods
    coll = example("dyck_disk4_same_side")
    conn = m.sculpture.connector_of(coll)
    activate(conn)
    bpy.ops.object.mode_set(mode="EDIT")
    assert bpy.ops.object.manifold_flip_end(connection="2", end="A") == {"FINISHED"}
    assert bpy.context.mode == "EDIT_MESH" and bpy.context.edit_object == conn
    bpy.ops.object.mode_set(mode="OBJECT")
    assert {c.a.port for c in m.connect.records(conn.data)} >= {"stub_1_up"}
    assert len(m.moves.scene_of(coll).connections) == 2  # both still as made


def test_the_batch_lists_the_variants_and_builds_one(tmp_path):
    from test_batch_errors import batch
    listed = batch("dyck_disk4_same_side", "--explore", "--json")
    assert listed.returncode == 0, listed.stderr
    table = json.loads(listed.stdout)
    assert [(g["sides"], g["count"]) for g in table["groups"]] == [(2, 5), (1, 4)]
    single = next(v for v in table["variants"] if v["sides"] == 1)
    out = tmp_path / "variant.stl"
    built = batch("dyck_disk4_same_side", "--variant", single["variant"], "--levels", "0",
                  "--json", "--quiet", "--allow-invalid", "--stl", out)
    assert built.returncode == 0, built.stderr
    report = json.loads(built.stdout)
    assert {k: report[k] for k in FIGURES} == {k: single[k] for k in FIGURES}
    assert report["variant"]["number"] == single["variant"] and out.stat().st_size > 84
    refused = batch("dyck_disk4_same_side", "--explore", "--stl", out)
    assert refused.returncode == 2 and refused.stderr.strip().splitlines()[-1].startswith(
        "error: --explore lists variants and builds nothing")


@pytest.mark.parametrize("name", ["interruption_made_single_sided", "dyck_ring_4_plus_one"])
def test_the_demo_scripts_build_to_the_topology_they_assert(mods, name):
    """scripts/moves: each build() makes its move (asserting the foreseen change) and
    the build then reports what the script expects."""
    mod = demo(name)
    coll = mod.build()
    activate(mods.sculpture.feature_objects(coll)[0])
    assert built(mods, coll) == mod.EXPECT


def test_a_band_or_tube_edited_by_hand_is_left_out_of_the_moves(mods):
    import bmesh
    m = mods
    coll = example("dyck_disk4_same_side")
    mesh = m.sculpture.connector_of(coll).data
    tags = m.connect.face_tags(mesh)
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bm.faces.ensure_lookup_table()
    bmesh.ops.delete(bm, geom=[bm.faces[int(tags.tolist().index(1))]], context="FACES_ONLY")
    bm.to_mesh(mesh)
    bm.free()
    assert [c.id for c in m.connect.records(mesh)] == [1, 2]  # still recorded
    assert [c.id for c in m.moves.scene_of(coll).connections] == [2]  # but not as made
