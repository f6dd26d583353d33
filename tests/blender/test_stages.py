"""Stage pictures (``--stage`` of the batch's ``--skeleton-png``): each draws only
the faces of its stage of the modelling (``assembly/stages.py``), framed as the
whole skeleton, and a stage a sculpture cannot show is bad input. The pictures
are read back and their colours counted (``test_display.kind_pixels``): the
features alone have no connecting (yellow) pixels, the first quads and the
piece fewer than the whole."""

import importlib
import json

import pytest

from test_display import kind_pixels, picture
from test_examples import batch, error_lines

display = importlib.import_module("blender_manifold_addon.services.display")

#: the example the paper tells in stages with a symmetry (Figs. 11a, 11b),
#: modelled as one sixth with CYCLIC_MIRROR symmetry of order 3 (six copies)
EXAMPLE, COPIES = "lighthouse", 6


@pytest.fixture(scope="module")
def pictures(tmp_path_factory):
    """stage → (the batch's report, the picture's kind pixel counts, its bytes)."""
    out = tmp_path_factory.mktemp("stages")
    found = {}
    for stage in ("whole", "features", "quads", "piece"):
        png = out / f"{stage}.png"
        # level 1 is enough: the skeleton is the control mesh (and the thin
        # wall a level-1 Lighthouse has does not matter to it)
        run = batch(EXAMPLE, "--levels", 1, "--allow-invalid", "--json", "--quiet",
                    "--skeleton-png", png, *(["--stage", stage] if stage != "whole" else []))
        assert run.returncode == 0, run.stderr
        found[stage] = (json.loads(run.stdout), kind_pixels(picture(png), display),
                        png.read_bytes())
    return found


def test_each_stage_draws_only_its_faces(pictures):
    report = pictures["whole"][0]
    whole = report["skeleton"]
    assert whole == {"stage": "whole", "faces": report["faces"],
                     "control_faces": report["faces"]}
    drawn = {stage: pictures[stage][0]["skeleton"]["faces"] for stage in pictures}
    assert all(pictures[s][0]["skeleton"]["stage"] == s for s in pictures)
    assert drawn["features"] < drawn["quads"] < drawn["whole"]
    # the piece: every feature, and one of the COPIES of the connecting mesh
    # (the copies of a sheet are never kept once)
    connecting = drawn["whole"] - drawn["features"]
    assert connecting % COPIES == 0
    assert drawn["piece"] == drawn["features"] + connecting // COPIES


def test_stage_pictures_show_what_their_stage_says(pictures):
    pixels = {stage: pictures[stage][1] for stage in pictures}
    yellow = {stage: p[display.CONNECTING] for stage, p in pixels.items()}
    assert yellow["features"] < 20, pixels
    assert 200 < yellow["quads"] < yellow["whole"], pixels
    assert 200 < yellow["piece"] < yellow["whole"], pixels
    # the features are drawn in every stage (the first quads hide some of them)
    for stage in ("features", "quads", "piece"):
        assert all(pixels[stage][k] > 200 for k in (display.RIM, display.FUNNEL,
                                                     display.TUNNEL)), (stage, pixels)
    bytes_of = {stage: pictures[stage][2] for stage in pictures}
    assert len(set(bytes_of.values())) == len(bytes_of)


@pytest.mark.parametrize("name, stage, says", [
    ("sudanese_band", "features", "has no features"),
    ("sudanese_band", "quads", "has no features"),
    ("heptoroid", "piece", "no symmetry copies"),
])
def test_a_stage_the_sculpture_cannot_show_is_bad_input(name, stage, says, tmp_path):
    png = tmp_path / "stage.png"
    png.write_bytes(b"a previous good file")
    run = batch(name, "--levels", 1, "--skeleton-png", png, "--stage", stage, "--quiet")
    assert run.returncode == 2, run.stderr
    lines = error_lines(run)
    assert len(lines) == 1 and f"--stage {stage}:" in lines[0] and says in lines[0], lines
    assert png.read_bytes() == b"a previous good file"


def test_a_stage_needs_a_skeleton_picture(tmp_path):
    run = batch(EXAMPLE, "--stage", "features", "--stl", tmp_path / "x.stl", "--quiet")
    assert run.returncode == 2
    assert error_lines(run) == ["error: --stage features is a stage of the --skeleton-png "
                                "picture: give one"]
    assert not (tmp_path / "x.stl").exists()
