"""The command line's print options: ``--print-checks``, ``--pose``, ``--fit-mm``, ``--3mf``.
The 3MF is read back with lib3mf; a failed print check writes nothing."""

import json

import numpy as np
import pytest

from blender_manifold_addon.core.io import write_obj

from . import surfaces
from .test_cli import cli
from .test_threemf import manifold_status, read


@pytest.fixture
def torus_obj(tmp_path):
    path = tmp_path / "torus.obj"
    write_obj(path, surfaces.torus(16, 8).mesh)
    return path


def test_a_posed_fitted_3mf_holds_the_reported_solid_on_the_bed(torus_obj, tmp_path):
    out = tmp_path / "torus.3mf"
    run = cli(torus_obj, "--levels", 1, "--thickness", 0.2, "--pose", "stand", "--fit-mm", 60,
              "--3mf", out, "--json", "--quiet")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    printed = report["print"]
    assert printed["pose_mode"] == "stand" and printed["stable"]
    parts = {f"print_{k}" for k in ("pose", "overhang", "stability", "gaps", "bores")}
    assert parts | {"print"} <= report["timings"].keys()
    assert report["timings"]["print"] == pytest.approx(
        sum(report["timings"][k] for k in parts), abs=1e-3)
    assert max(printed["size_mm"]) == pytest.approx(60.0)
    assert [f for f in printed["findings"] if f["severity"] == "error"] == []
    model, _, vertices, triangles = read(out)
    assert len(triangles) == report["solid"]["triangles"]
    assert np.ptp(vertices, axis=0).max() == pytest.approx(60.0, rel=1e-6)
    assert vertices[:, 2].min() == pytest.approx(0.0, abs=1e-4)
    assert manifold_status(vertices, triangles) == "NoError"
    rotation = np.array(printed["pose"])
    assert np.allclose(rotation @ rotation.T, np.eye(3)) and np.linalg.det(rotation) == pytest.approx(1.0)


def test_a_piece_larger_than_the_bed_fails_and_writes_nothing(torus_obj, tmp_path):
    out, stl = tmp_path / "big.3mf", tmp_path / "big.stl"
    stl.write_bytes(b"a previous good file")
    run = cli(torus_obj, "--levels", 1, "--thickness", 0.2, "--mm-per-unit", 500, "--3mf", out,
              "--stl", stl, "--quiet")
    assert run.returncode == 1
    assert [line for line in run.stderr.splitlines() if line.startswith("check failed:")
            and "larger than the bed" in line]
    assert not out.exists() and stl.read_bytes() == b"a previous good file"


@pytest.mark.parametrize("args, says", [
    (["--fit-mm", "-5"], "--fit-mm must be a positive number"),
    (["--mm-per-unit", "inf"], "--mm-per-unit must be a positive number"),
    (["--pose", "upside-down"], "invalid choice"),
])
def test_bad_print_options_exit_2(torus_obj, args, says):
    run = cli(torus_obj, "--levels", 1, *args)
    assert run.returncode == 2 and says in run.stderr


def test_print_checks_beyond_the_memory_budget_exit_2_and_write_nothing(torus_obj, tmp_path):
    out = tmp_path / "torus.3mf"
    run = cli(torus_obj, "--levels", 1, "--thickness", 0.2, "--3mf", out, "--max-memory", 0.1,
              "--quiet")
    assert run.returncode == 2, run.stderr
    (line,) = [x for x in run.stderr.splitlines() if x.startswith("error:")]
    assert "would sample" in line and "more than the limit given (0.1 GB)" in line
    assert not out.exists()


def test_a_wall_thinner_than_the_printers_minimum_fails_the_print_checks(torus_obj, tmp_path):
    """The build's thinnest wall, at the printed scale, against the printer's
    0.8 mm: a thin build, or a good one shrunk by --fit-mm."""
    out = tmp_path / "torus.3mf"
    for args in (["--thickness", 0.05, "--print-checks"],
                 ["--thickness", 0.2, "--fit-mm", 5, "--3mf", out]):
        run = cli(torus_obj, "--levels", 1, *args, "--quiet", "--json")
        assert run.returncode == 1, run.stderr
        (line,) = [x for x in run.stderr.splitlines() if "thinnest wall is" in x]
        assert line.startswith("check failed: the thinnest wall is") and "less than 0.8 mm" in line
        (wall,) = [f for f in json.loads(run.stdout)["print"]["findings"] if f["check"] == "wall"]
        assert wall["severity"] == "error" and wall["value"] < 0.8
    assert not out.exists()


@pytest.mark.parametrize("option", ["--fit-mm", "--mm-per-unit"])
@pytest.mark.parametrize("scale", ["1e-30", "1e30", "1e300"])
def test_an_extreme_scale_is_refused_in_one_line_before_any_work(torus_obj, option, scale):
    run = cli(torus_obj, "--levels", 1, "--thickness", 0.2, option, scale, "--print-checks")
    assert run.returncode == 2, run.stderr
    assert run.stderr.splitlines() == [line for line in run.stderr.splitlines()
                                       if line.startswith("error:")] and len(
        run.stderr.splitlines()) == 1
    assert option in run.stderr and "Traceback" not in run.stderr
