"""Our proof decides, manifold3d referees what leaves (issue 27), in Blender:
Build says printable from our proof at once, the panel shows manifold3d's
verdict as it comes from the helper process, and where the two disagree
nothing is exported, even with Export Anyway, and the solid is kept."""

import json
from pathlib import Path

import bpy
import numpy as np
import pytest

from addon_state import building, refereed
from test_sculpture import load, tube
from test_ui_live_export import draw, texts


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("services.connect"), load("model.features"), \
        load("generators").KINDS


def checks_rows(ui):
    found = texts(draw(ui.VIEW3D_PT_manifold_checks))
    return dict(zip(found[::2], found[1::2]))


def refused_then_exported(coll, path, refusal):
    """Export refuses with ``refusal`` even with Export Anyway and writes
    nothing; after a new Build manifold3d confirms it and Export writes it."""
    with pytest.raises(RuntimeError, match=refusal):
        bpy.ops.export_mesh.manifold_stl(filepath=str(path), anyway=True)
    assert not path.exists()
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    solid = refereed(coll).solid
    assert solid.manifold == "NoError" and solid.disagreement == ""
    assert bpy.ops.export_mesh.manifold_stl(filepath=str(path)) == {"FINISHED"}
    assert path.stat().st_size > 0


def test_build_is_printable_at_once_and_the_panel_shows_manifold3d_confirming(mods):
    ui, live = load("ui.panels"), load("services.live")
    coll, low, _ = tube(mods)
    bpy.context.view_layer.objects.active = low
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    report = mods[0].report_of(coll)
    assert report.printable and report.solid.manifold == "checking"
    assert live.checking(coll)
    rows = checks_rows(ui)
    assert rows["Printable"] == "Yes" and rows["manifold3d"] == "Checking…"
    assert refereed(coll).solid.manifold == "NoError"
    assert not live.checking(coll)
    assert checks_rows(ui)["manifold3d"] == "Confirms"


def test_a_disagreement_writes_nothing_even_anyway_and_a_new_build_clears_it(mods, tmp_path):
    sculpture = mods[0]
    ui, referee, build = load("ui.panels"), load("core.referee"), building()
    coll, low, _ = tube(mods)
    bpy.context.view_layer.objects.active = low
    outcome = build.build(coll)
    assert refereed(coll).solid.manifold == "NoError"
    # manifold3d's answer on the solid with one triangle turned over: what a
    # defect of our proof (or of manifold3d) would look like
    mesh = outcome.deferred.solid.mesh
    triangles = mesh.triangles(np.int32)
    triangles[5] = triangles[5, ::-1]
    status = referee.in_process(mesh.vertices, triangles)
    assert status != "NoError"
    build.finish_checks(coll, outcome, status=status)

    report = sculpture.report_of(coll)
    assert report.printable  # our proof decides; the referee holds the files back
    words = report.solid.disagreement
    assert "closed and consistently oriented" in words and status in words
    kept = Path(words.split("kept in ")[1].split(" for a bug report")[0])
    with np.load(kept) as case:
        assert json.loads(str(case["verdicts"]))["manifold3d"] == status
        assert len(case["triangles"]) == len(triangles)

    rows = checks_rows(ui)
    assert rows["Printable"] == "Yes" and rows["manifold3d"] == "Disagrees: nothing is exported"
    # the message, wrapped over several lines
    said = " ".join(texts(draw(ui.VIEW3D_PT_manifold_checks)))
    assert "our proof finds the solid closed and consistently oriented, manifold3d" in said
    assert "Export refuses it" in " ".join(texts(draw(ui.VIEW3D_PT_manifold_export)))

    refused_then_exported(coll, tmp_path / "tube.stl", "Nothing written: Tube: our proof finds")


def test_a_result_saved_before_manifold3d_answered_asks_for_a_build(mods, tmp_path):
    sculpture = mods[0]
    ui = load("ui.panels")
    coll, low, _ = tube(mods)
    name = coll.name
    bpy.context.view_layer.objects.active = low
    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    # saved before the timer wrote manifold3d's answer: the file keeps "checking"
    blend = tmp_path / "saved.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    coll = bpy.data.collections[name]
    assert sculpture.report_of(coll).solid.manifold == "checking"
    bpy.context.view_layer.objects.active = sculpture.settings(coll).result
    assert checks_rows(ui)["manifold3d"] == "Not answered: build again"
    refused_then_exported(coll, tmp_path / "tube.stl",
                          "manifold3d has not answered yet: build it again")
