"""The command-line tool: JSON report, outputs, and exit 2 with one clear
line (and nothing written) for every kind of bad input."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from blender_manifold_addon.core.io import read_stl, write_obj

from . import surfaces
from .test_validate import bad_meshes

ROOT = Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "examples" / "trefoil_band.obj"


def cli(*args):
    return subprocess.run([sys.executable, "-m", "blender_manifold_addon.core", *map(str, args)],
                          cwd=ROOT, capture_output=True, text=True)


def test_sample_builds_a_valid_solid(tmp_path):
    stl = tmp_path / "band.stl"
    run = cli(SAMPLE, "--levels", 2, "--thickness", 2, "--stl", stl, "--json")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    for key in ("borders", "sides", "euler", "genus", "components", "vertices", "faces"):
        assert key in report
    assert (report["borders"], report["sides"], report["euler"]) == (1, 1, 0)
    solid = report["solid"]
    assert solid["valid"] and solid["genus"] == 1 - report["euler"]
    assert solid["folds"]["count"] == 0 and solid["self_intersections"]["count"] == 0
    written = read_stl(stl)
    assert written.n_faces == solid["triangles"]
    assert "%]" in run.stderr  # progress lines


def test_topology_only_without_thickness(tmp_path):
    obj = tmp_path / "ring.obj"
    write_obj(obj, surfaces.twisted_ring(2).mesh)
    run = cli(obj, "--json", "--quiet")
    assert run.returncode == 0
    report = json.loads(run.stdout)
    assert "solid" not in report
    assert (report["borders"], report["sides"], report["genus"]) == (2, 2, 0)
    assert run.stderr == ""


def _obj_text(mesh):
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in mesh.vertices.tolist()]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in mesh.faces()]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("case", [c for c in bad_meshes() if c[0] != "index out of range"],
                         ids=lambda c: c[0])
def test_bad_input_exits_2_and_writes_nothing(tmp_path, case):
    name, mesh, error, indices = case
    obj = tmp_path / "bad.obj"
    obj.write_text(_obj_text(mesh))
    stl = tmp_path / "out.stl"
    stl.write_bytes(b"previous good file")
    run = cli(obj, "--thickness", 1, "--stl", stl, "--obj", tmp_path / "new.obj")
    assert run.returncode == 2
    errors = [line for line in run.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, run.stderr
    assert str(np.ravel(indices)[0]) in errors[0]
    assert stl.read_bytes() == b"previous good file"
    assert not (tmp_path / "new.obj").exists()
    assert sorted(os.listdir(tmp_path)) == ["bad.obj", "out.stl"]


def test_unreadable_obj_exits_2_with_the_line(tmp_path):
    obj = tmp_path / "broken.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
    run = cli(obj, "--json")
    assert run.returncode == 2
    assert run.stderr.startswith("error:") and "line 4" in run.stderr
    assert run.stdout == ""


def test_missing_file_and_bad_options_exit_2(tmp_path):
    assert cli(tmp_path / "nope.obj").returncode == 2
    assert cli(SAMPLE, "--thickness", "-1").returncode == 2
    assert cli(SAMPLE, "--levels", "-2").returncode == 2


def test_failed_check_exits_1_and_writes_nothing(tmp_path):
    obj = tmp_path / "tube.obj"
    write_obj(obj, surfaces.torus(16, 6, tube=0.2).mesh)
    stl = tmp_path / "tube.stl"
    run = cli(obj, "--levels", 1, "--thickness", 1, "--stl", stl, "--no-intersections")
    assert run.returncode == 1
    assert "fold" in run.stderr
    assert not stl.exists()
    forced = cli(obj, "--levels", 1, "--thickness", 1, "--stl", stl, "--no-intersections",
                 "--allow-invalid")
    assert forced.returncode == 0 and stl.exists()
    assert "fold" in forced.stderr
