"""Graded symmetry breaking (Fig. 19): the Grade operator, ``Sculpt.grade``
and the batch's ``--grade SCALE[,TURN]``. The k-th copy is scaled by
SCALEᵏ and turned by k·TURN; the topology is kept, the solid valid; a
grading that does not keep leaves the sculpture as it was; undo takes it
back."""

import importlib
import json
import math

import numpy as np
import pytest

from addon_state import MODULE
from test_examples import batch, error_lines, examples
from test_jitter import SIXTHS, TWINS, lighthouse, state  # noqa: F401  (the fixture)


def test_grade_operator_scales_and_turns_copy_k_by_its_step(lighthouse):  # noqa: F811
    import bpy
    sculpture = importlib.import_module(f"{MODULE}.model.sculpture")
    grade = importlib.import_module(f"{MODULE}.services.grade")
    symmetry = importlib.import_module(f"{MODULE}.assembly.symmetry")
    s = sculpture.settings(lighthouse)
    elements = symmetry.group(s.symmetry, s.symmetry_order)
    first = np.array(lighthouse.objects["Cross Tunnel"].matrix_world)
    faces = len(s.connector.data.polygons)
    assert bpy.ops.object.manifold_grade(scale=0.98, turn=math.radians(1.0)) == {"FINISHED"}
    assert s.symmetry == "NONE" and not s.last_error
    for k, twin in TWINS.items():
        twin = np.array(lighthouse.objects[twin].matrix_world)
        want = grade.step(k, 0.98, 1.0) @ elements[k] @ first[:3, :3]
        assert np.allclose(twin[:3, :3], want, atol=1e-6)
        assert np.allclose(twin[:3, 3], grade.step(k, 0.98, 1.0) @ elements[k] @ first[:3, 3],
                           atol=1e-6)
        assert np.linalg.norm(twin[:3, 0]) == pytest.approx(0.98 ** k, rel=1e-6)
    assert len(s.connector.data.polygons) == len(elements) * faces
    report = json.loads(s.last_report)
    expect = examples.module(SIXTHS).EXPECT
    assert {k: report[k] for k in expect} == expect
    assert report["solid"]["valid"]


def test_undo_takes_a_grade_back(lighthouse):  # noqa: F811
    import bpy
    window = bpy.context.window_manager.windows[0]
    before = state(lighthouse)
    name = lighthouse.name
    bpy.ops.ed.undo_push(message="Before")
    assert bpy.ops.object.manifold_grade(scale=0.98) == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Grade")
    assert state(lighthouse) != before
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert state(bpy.data.collections[name]) == before


def test_a_grade_that_does_not_keep_leaves_the_sculpture_as_it_was(lighthouse,  # noqa: F811
                                                                    no_errors_printed):
    import bpy
    before = state(lighthouse)
    # the copies shrink onto the ribbon and funnel, which stay: the film tears
    with pytest.raises(RuntimeError, match="does not keep.*as it was"):
        bpy.ops.object.manifold_grade(scale=0.3)
    no_errors_printed.forget()  # the operator's error report, said on purpose
    assert state(lighthouse) == before


def test_grade_needs_a_symmetry(empty_scene):
    import bpy
    sculpture = importlib.import_module(f"{MODULE}.model.sculpture")
    coll = sculpture.new("Plain")
    bpy.context.view_layer.objects.active = None
    assert sculpture.settings(coll).symmetry == "NONE"
    grade = importlib.import_module(f"{MODULE}.services.grade")
    with pytest.raises(grade.GradeError, match="no symmetry"):
        grade.apply(coll, 0.9)


def test_batch_grade_keeps_topology_and_reports_the_grading(tmp_path):
    run = batch(SIXTHS, "--levels", 2, "--grade", "0.98,1", "--json", "--quiet")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    expect = examples.module(SIXTHS).EXPECT
    assert {k: report[k] for k in expect} == expect and report["solid"]["valid"]
    assert report["grade"] == {"scale": 0.98, "turn": 1.0,
                               "twins": sorted(TWINS.values())}


@pytest.mark.parametrize("value, says", [("0.9,x", "SCALE,TURN"), ("1,2,3", "SCALE,TURN"),
                                         ("0.01", "scale per step"), ("1", "change nothing"),
                                         ("0.9,400", "turn per step")])
def test_bad_grades_are_named_in_one_line(value, says):
    run = batch(SIXTHS, "--grade", value)
    assert run.returncode == 2
    (line,) = error_lines(run)
    assert says in line and "--grade" in line


def test_grade_of_a_sculpture_without_symmetry_is_bad_input():
    run = batch("dyck_ring_5", "--levels", 1, "--grade", "0.9")
    assert run.returncode == 2
    (line,) = error_lines(run)
    assert "no symmetry" in line


def test_step_is_a_scaled_turn_about_z(addon):
    grade = importlib.import_module(f"{MODULE}.services.grade")
    m = grade.step(2, 0.9, 30.0)
    assert np.allclose(m @ (1.0, 0.0, 0.0), 0.81 * np.array([math.cos(math.pi / 3),
                                                             math.sin(math.pi / 3), 0.0]))
    assert np.allclose(grade.step(0, 0.5, 90.0), np.eye(3))


def test_sculpt_grade_in_a_build_script(tmp_path):
    """``Sculpt.grade`` in a script: three copies of a funnel, graded, are
    three funnels of other sizes (the same topology, another volume)."""
    reports = {}
    for graded in (False, True):
        script = tmp_path / f"funnels_{graded}.py"
        script.write_text(
            "from blender_manifold_addon.modeling import Sculpt\n"
            "def build():\n"
            "    s = Sculpt('Funnels', levels=1, thickness_mm=1.0, mm_per_unit=20.0,\n"
            "               symmetry='CYCLIC', order=3)\n"
            "    s.feature('funnel', name='F', location=(3, 0, 0), segments=8, rings=2)\n"
            + ("    s.grade(0.8, 10.0)\n" if graded else "")
            + "    return s.collection\n")
        run = batch(script, "--json", "--quiet", cwd=tmp_path)
        assert run.returncode == 0, run.stderr
        reports[graded] = json.loads(run.stdout)
    plain, graded = reports[False], reports[True]
    for key in ("components", "borders", "euler", "faces"):
        assert plain[key] == graded[key], key
    assert graded["components"] == 3
    assert graded["solid"]["volume"] < 0.9 * plain["solid"]["volume"]
