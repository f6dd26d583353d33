"""stdout of the batch holds the JSON report and nothing else, whatever Blender prints
from C: render and save lines, and (from 5.2 on) a colour-management line as bpy is
imported when the OCIO variable is set, as it is in studios with their own colour config."""

import json
import os
import subprocess
import sys
from pathlib import Path

import bpy
import pytest

ROOT = Path(__file__).resolve().parents[2]
# Blender's own colour configuration, named the way a studio names its own
OCIO = Path(bpy.utils.system_resource("DATAFILES")) / "colormanagement" / "config.ocio"


@pytest.mark.parametrize("args", [
    ["--feature", "funnel", "--levels", "1"],
    ["dyck_ring_5", "--levels", "1", "--blend", "{tmp}/ring.blend"],
])
def test_stdout_is_only_the_report_with_ocio_set(args, tmp_path):
    assert OCIO.exists()
    env = os.environ | {"OCIO": str(OCIO)}
    args = [a.format(tmp=tmp_path) for a in args]
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", *args, "--json", "--quiet"],
                         cwd=ROOT, env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["solid"]["valid"]
