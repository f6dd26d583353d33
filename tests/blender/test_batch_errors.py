"""Issue 12: the batch exits 2 with one ``error:`` line, never a traceback,
for every kind of bad input, and its JSON says the scale."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

SMALL = ("from blender_manifold_addon.modeling import Sculpt\n"
         "def build():\n"
         "    s = Sculpt('Pair', levels=1, thickness_mm=2.0, mm_per_unit=20.0)\n"
         "    low = s.feature('funnel', name='Low', segments=12, rings=2)\n"
         "    high = s.feature('funnel', name='High', location=(0, 0, 2.5), segments=12,\n"
         "                     rings=2, bottom_radius=1.5, top_radius=0.6)\n"
         "    s.band(low, 'top', high, 'bottom', rows=2)\n"
         "    return s.collection\n")


def batch(*args, cwd=ROOT):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", *map(str, args)],
                          cwd=cwd, env=env, capture_output=True, text=True)


@pytest.mark.parametrize("case,says", [
    ("not a blend", "cannot open"),
    ("raises at import", "ValueError: boom"),
    ("exits in build", "SystemExit"),
    ("set inf", "not a finite number"),
    ("set 1e400", "not a finite number"),
    ("set nan", "not a finite number"),
    ("blend into a missing folder", "does not exist"),
    ("levels above the sculpture's", "at most"),
])
def test_bad_input_is_one_error_line(tmp_path, case, says):
    script = tmp_path / "pair.py"
    script.write_text(SMALL)
    blend = tmp_path / "x.blend"
    blend.write_text("not a blend")
    args = {
        "not a blend": [blend],
        "raises at import": [tmp_path / "boom.py"],
        "exits in build": [tmp_path / "quits.py"],
        "set inf": [script, "--set", "Low.segments=inf"],
        "set 1e400": [script, "--set", "Low.segments=1e400"],
        "set nan": [script, "--set", "Low.top_radius=nan"],
        "blend into a missing folder": [script, "--blend", tmp_path / "no" / "x.blend"],
        "levels above the sculpture's": [script, "--levels", 9],
    }[case]
    (tmp_path / "boom.py").write_text("raise ValueError('boom')\n")
    (tmp_path / "quits.py").write_text("import sys\ndef build():\n    sys.exit(0)\n")
    run = batch(*args, "--stl", tmp_path / "out.stl", "--quiet")
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr
    errors = [line for line in run.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and says in errors[0], run.stderr
    assert not (tmp_path / "out.stl").exists()


def test_the_json_gives_the_scale_and_the_sizes_in_millimetres(tmp_path):
    script = tmp_path / "pair.py"
    script.write_text(SMALL)
    stl = tmp_path / "pair.stl"
    run = batch(script, "--stl", stl, "--json", "--quiet")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    k = report["mm_per_unit"]
    assert k == 20.0
    solid, mm = report["solid"], report["solid"]["mm"]
    assert mm["volume"] == pytest.approx(solid["volume"] * k ** 3)
    assert mm["thickness"] == pytest.approx(2.0, rel=1e-6)
    # the STL is in millimetres: its bounding box is the one in mm
    from blender_manifold_addon.core.io import read_stl
    written = read_stl(stl).vertices
    assert written.min(axis=0) == pytest.approx(mm["bbox"][0], rel=1e-5, abs=1e-4)
    assert written.max(axis=0) == pytest.approx(mm["bbox"][1], rel=1e-5, abs=1e-4)


def test_print_checks_on_a_sculpture_report_its_print_block_and_write_it_posed(tmp_path):
    from blender_manifold_addon.core.io import read_stl
    from blender_manifold_addon.core.printing import check_print
    from tests.core.test_threemf import manifold_status, read

    script, out, stl = tmp_path / "pair.py", tmp_path / "pair.3mf", tmp_path / "pair.stl"
    script.write_text(SMALL)
    run = batch(script, "--pose", "auto", "--fit-mm", 80, "--3mf", out, "--stl", stl, "--json",
                "--quiet", "--allow-invalid")
    assert run.returncode == 0, run.stderr
    printed = json.loads(run.stdout)["print"]
    assert printed["pose_mode"] == "auto" and max(printed["size_mm"]) == pytest.approx(80)
    timings = json.loads(run.stdout)["timings"]
    assert {"print", "print_pose", "print_gaps", "print_bores"} <= timings.keys()
    # the same checks on the written solid (millimetres) give the same report
    mesh = read_stl(stl)
    posed, again = check_print(mesh.vertices, mesh.triangles(), pose="auto", fit_mm=80)
    for key in ("support_area_mm2", "min_gap_mm", "min_bore_mm", "stability_margin_mm"):
        assert (printed[key] is None) == (again.as_dict()[key] is None), key
        if printed[key] is not None:
            assert printed[key] == pytest.approx(again.as_dict()[key], rel=1e-3, abs=1e-3), key
    # the STL rounds to float32 after the scale: near-coplanar hull facets of a flat top
    # may merge a little differently, so the pose agrees to a fraction of a degree
    assert np.allclose(printed["pose"], again.as_dict()["pose"], atol=5e-3)
    _, _, vertices, triangles = read(out)
    assert len(triangles) == len(mesh.triangles())
    assert vertices[:, 2].min() == pytest.approx(0, abs=1e-4)
    assert np.ptp(vertices, axis=0) == pytest.approx(np.ptp(posed, axis=0), rel=1e-3)
    assert manifold_status(vertices, triangles) == "NoError"


def test_a_sculpture_failing_a_print_check_exits_1_and_writes_nothing(tmp_path):
    script, out = tmp_path / "pair.py", tmp_path / "pair.3mf"
    script.write_text(SMALL)
    run = batch(script, "--fit-mm", 400, "--3mf", out, "--quiet")
    assert run.returncode == 1
    assert [line for line in run.stderr.splitlines()
            if line.startswith("check failed: Pair") and "larger than the bed" in line]
    assert not out.exists()


def test_a_wall_shrunk_below_the_printers_minimum_fails_as_in_the_core(tmp_path):
    """The pair's 2 mm wall at 5 mm long: the core's wording, and nothing written;
    a scale beyond what the checks take is refused in one line."""
    script, out = tmp_path / "pair.py", tmp_path / "pair.3mf"
    script.write_text(SMALL)
    run = batch(script, "--fit-mm", 5, "--3mf", out, "--quiet")
    assert run.returncode == 1, run.stderr
    (line,) = [x for x in run.stderr.splitlines() if "thinnest wall" in x]
    assert line.startswith("check failed: Pair: the thinnest wall is") and "less than 0.8 mm" in line
    assert not out.exists()
    run = batch(script, "--fit-mm", "1e300", "--3mf", out, "--quiet")
    assert run.returncode == 2 and run.stderr.startswith("error: --fit-mm must be from")
    assert len(run.stderr.splitlines()) == 1 and not out.exists()


def test_a_feature_test_piece_is_written_as_3mf_when_it_passes(tmp_path):
    out = tmp_path / "funnel.3mf"
    run = batch("--feature", "funnel", "--levels", 1, "--pose", "stand", "--fit-mm", 50,
                "--3mf", out, "--json", "--quiet")
    report = json.loads(run.stdout)
    errors = [f for f in report["print"]["findings"] if f["severity"] == "error"]
    assert run.returncode == (1 if errors else 0), run.stderr
    assert out.exists() == (not errors)
    assert max(report["print"]["size_mm"]) == pytest.approx(50.0)


def test_min_wall_and_max_memory_reach_a_sculptures_build(tmp_path):
    script = tmp_path / "pair.py"
    script.write_text(SMALL)
    strict = batch(script, "--min-wall", 1.0, "--quiet")
    assert strict.returncode == 1 and "check failed:" in strict.stderr and "wall" in strict.stderr
    tiny = batch(script, "--max-memory", 1e-6, "--quiet")
    assert tiny.returncode == 2
    assert [line for line in tiny.stderr.splitlines() if line.startswith("error:")]
    assert "memory" in tiny.stderr
