"""Our proof decides, manifold3d referees (issue 27): what manifold3d is asked,
what it answers beside our proof on solids built and damaged in every way we
know, what a disagreement does (both verdicts said, nothing written, the solid
kept), and the regression corpus of solids the two have differed on."""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.core import cli
from blender_manifold_addon.core.io import write_obj
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.referee import in_process
from blender_manifold_addon.core.refereeing import (CONFIRMED, judged,
                                                    referee_problem)
from blender_manifold_addon.core.shells import watertight_problem

from . import surfaces
from .strategies import any_surfaces

CORPUS = Path(__file__).parent.parent / "regressions" / "referee"


def our_proof(points, triangles):
    """Our proof's answer to manifold3d's question, as ``quick_checks`` gives it:
    the faces close up into consistently oriented shells, on finite float32 points."""
    tri = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    if len(tri) and (tri.min() < 0 or tri.max() >= len(points)):
        return False
    mesh = PolyMesh(np.asarray(points, dtype=np.float64), tri.ravel(),
                    np.arange(0, 3 * len(tri) + 1, 3))
    with np.errstate(over="ignore"):
        finite = np.isfinite(np.asarray(points, dtype=np.float32)).all()
    return watertight_problem(mesh) is None and bool(finite)


#: damage that leaves a directed edge without its opposite: both must reject it
UNPAIRED = ("drop", "flip one", "swap a corner", "repeat a corner")
#: damage that keeps every edge paired one to one: both must take it
KEPT = ("none", "turn every face", "rotate a face's corners", "pinch two shells",
        "an unused point")
#: damage manifold3d mends as it reads it (it drops or cancels triangles): our
#: proof rejects it, and manifold3d must not answer that it takes the solid
MENDED = ("collapse an edge", "a reversed twin")


def damaged(points, triangles, damage, at):
    p, t = points.copy(), triangles.copy()
    i = at % len(t)
    if damage == "drop":
        t = np.delete(t, i, axis=0)
    elif damage == "flip one":
        t[i] = t[i, ::-1]
    elif damage == "swap a corner":
        t[i, 0] = t[(i + len(t) // 2) % len(t), 0] if t[i, 0] != t[(i + len(t) // 2) % len(t), 0] \
            else t[i, 1]
    elif damage == "repeat a corner":
        t[i, 1] = t[i, 0]
    elif damage == "turn every face":
        t = t[:, ::-1].copy()
    elif damage == "rotate a face's corners":
        t[i] = t[i, [1, 2, 0]]
    elif damage == "pinch two shells":
        # a copy beside it sharing one point: every edge still has its two faces
        off = len(p)
        copy = t + off
        copy[copy == off + t[0, 0]] = t[0, 0]
        p = np.vstack([p, p + 3 * np.ptp(p, axis=0).max()])
        t = np.concatenate([t, copy])
    elif damage == "an unused point":
        p = np.vstack([p, p.max(axis=0) + 1])
    elif damage == "collapse an edge":
        t[t == t[i, 1]] = t[i, 0]
    elif damage == "a reversed twin":
        t = np.concatenate([t, t[:, ::-1]])
    return p, np.ascontiguousarray(t, dtype=np.int32)


@settings(max_examples=40, deadline=None)
@given(any_surfaces(), st.integers(0, 2), st.sampled_from(UNPAIRED + KEPT + MENDED),
       st.integers(0, 10 ** 6))
def test_manifold3d_takes_exactly_what_our_proof_calls_closed(surface, levels, damage, at):
    solid = build(surface.mesh, levels, 0.05, check=False).solid.mesh
    points, triangles = damaged(solid.vertices, solid.triangles(np.int32), damage, at)
    ours, status = our_proof(points, triangles), in_process(points, triangles)
    assert ours == (status == CONFIRMED), (damage, status)
    assert ours == (damage in KEPT)


def glued_on_an_edge(points, triangles):
    """The solid and an inside-out copy sharing one edge: four faces on it,
    two each way. manifold3d pairs them and takes it; our proof does not (an
    edge of a 2-manifold has two faces), and no build makes one."""
    off = len(points)
    copy = triangles[:, ::-1] + off
    a, b = triangles[0, 0], triangles[0, 1]
    copy[copy == off + a], copy[copy == off + b] = a, b
    return np.vstack([points, points + 1e-3]), np.concatenate([triangles, copy])


def test_an_edge_of_four_faces_is_where_manifold3d_is_more_lenient():
    solid = build(surfaces.torus(8, 5).mesh, 1, 0.05, check=False).solid.mesh
    points, triangles = glued_on_an_edge(solid.vertices, solid.triangles(np.int32))
    assert not our_proof(points, triangles)
    assert in_process(points, triangles) == CONFIRMED


def a_checked_build():
    return build(surfaces.twisted_ring(1).mesh, 1, 0.05)


def test_a_build_our_proof_passes_is_confirmed_and_may_leave():
    report = a_checked_build().report
    assert report.valid and report.watertight and report.manifold == CONFIRMED
    assert report.disagreement == "" and referee_problem(report.manifold) is None
    assert report.as_dict()["watertight"] is True


@pytest.mark.parametrize("damage", ["flip one", "drop"])
def test_manifold3d_rejecting_what_our_proof_passed_names_both_and_blocks_the_files(
        damage, tmp_path, monkeypatch):
    """A referee that disagrees, made by asking manifold3d about a damaged copy
    of the solid our proof passed (what a defect in either would look like)."""
    result = a_checked_build()
    mesh = result.solid.mesh
    status = in_process(*damaged(mesh.vertices, mesh.triangles(np.int32), damage, 7))
    assert status != CONFIRMED
    result.report = judged(result.report, status)
    assert result.report.valid  # our proof still decides printability
    words = result.report.disagreement
    assert "closed and consistently oriented" in words and status in words
    monkeypatch.setattr(cli, "DISAGREEMENTS", tmp_path / "kept")
    problem = cli.unconfirmed(result)
    assert problem.startswith(words)
    kept, = (tmp_path / "kept").glob("disagreement-*.npz")
    assert str(kept) in problem
    with np.load(kept) as case:
        assert np.array_equal(case["vertices"], mesh.vertices.astype(np.float32))
        assert np.array_equal(case["triangles"], mesh.triangles(np.int64).reshape(-1, 3))
        verdicts = json.loads(str(case["verdicts"]))
    assert verdicts == {"watertight": True, "manifold3d": status, "disagreement": words}
    # the same case again is the same file
    assert cli.unconfirmed(result) == problem
    assert len(list((tmp_path / "kept").iterdir())) == 1


def test_a_solid_our_proof_rejects_and_manifold3d_confirms_is_a_disagreement_too():
    report = replace(a_checked_build().report, watertight=False)
    judged_report = judged(report, CONFIRMED)
    assert "not closed" in judged_report.disagreement and "takes it" in judged_report.disagreement


@pytest.mark.parametrize("status, says", [("checking", "not answered"),
                                           ("unchecked", "not installed")])
def test_no_file_leaves_without_manifold3d_s_answer(status, says):
    report = judged(a_checked_build().report, status)
    assert report.disagreement == ""
    assert says in referee_problem(report.manifold, report.disagreement)


def test_the_command_line_writes_nothing_and_exits_1_where_manifold3d_is_missing(
        tmp_path, monkeypatch, capsys):
    """The real missing library: manifold3d cannot be imported."""
    import sys
    path = tmp_path / "band.obj"
    write_obj(str(path), surfaces.twisted_ring(1).mesh)
    monkeypatch.setitem(sys.modules, "manifold3d", None)  # import manifold3d fails
    stl = tmp_path / "band.stl"
    assert cli.main([str(path), "--stl", str(stl), "--levels", "1", "--quiet",
                     "--allow-invalid"]) == 1
    assert not stl.exists()
    assert "manifold3d, which referees every file that leaves, is not installed" \
        in capsys.readouterr().err


def corpus():
    return sorted(CORPUS.glob("*.npz"))


@pytest.mark.parametrize("case", corpus(), ids=lambda p: p.stem)
def test_every_kept_case_our_proof_passes_manifold3d_takes(case):
    """The regression corpus (``tests/regressions/referee``): solids the two verdicts
    have differed on. Our proof gives the verdict it gave when the case was
    kept, and never passes a solid manifold3d rejects."""
    with np.load(case) as data:
        points, triangles = data["vertices"], data["triangles"]
        kept = json.loads(str(data["verdicts"]))
    ours = our_proof(points, triangles)
    assert ours == kept["watertight"]
    if ours:
        assert in_process(points, triangles) == CONFIRMED


def test_the_corpus_is_not_empty():
    assert len(corpus()) >= 3
