"""The meshes in ``tests/regressions/``, each with its expected outcome
(see the README there)."""

import contextlib
import io
import json
from pathlib import Path

import pytest

from blender_manifold_addon.core import cli

from . import readback

FOLDER = Path(__file__).resolve().parents[1] / "regressions"
CASES = sorted(FOLDER.glob("*.obj"))


def expectation(path):
    head = path.read_bytes().split(b"\n", 2)
    args = head[0].decode().removeprefix("# args:").split()
    status, _, text = head[1].decode().removeprefix("# expect:").strip().partition(" ")
    return args, int(status), text


def test_there_are_cases():
    assert len(CASES) >= 10


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_regression_mesh(path, tmp_path):
    args, status, text = expectation(path)
    stl = tmp_path / "out.stl"
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        got = cli.main([str(path), *args, "--stl", str(stl), "--json", "--quiet"])
    lines = err.getvalue().splitlines()
    assert got == status, lines
    if status == 2:
        errors = [line for line in lines if line.startswith("error:")]
        assert len(errors) == 1 and text in errors[0], lines
    elif status == 1:
        assert any(line.startswith("check failed:") and text in line for line in lines), lines
    else:
        readback.check(stl, json.loads(out.getvalue())["solid"])
    assert stl.exists() == (status == 0)
