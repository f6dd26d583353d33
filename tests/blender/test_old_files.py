"""A file saved by Blender 4.2 LTS, when modifier inputs were ID properties, opened on
the Blender this venv holds: the rim's inputs read the same, its curve still drives it
(from 5.2 on through data paths Blender migrated), and the sculpture builds again.
The file and the script that made it are in tests/blender/data/."""

import importlib
import json
from pathlib import Path

import bpy
import pytest

from addon_state import MODULE, building

OLD_FILE = Path(__file__).with_name("data") / "rim-4.2.blend"


def load(name):
    return importlib.import_module(f"{MODULE}.{name}")


@pytest.fixture
def rim(empty_scene):
    assert bpy.ops.wm.open_mainfile(filepath=str(OLD_FILE)) == {"FINISHED"}
    return bpy.data.objects["Rim"]


def test_the_old_rim_reads_its_saved_inputs(rim):
    features = load("model.features")
    values = features.get_params(rim)
    assert values["radius"] == pytest.approx(1.5)
    assert values["out_3"] == pytest.approx(1.2, abs=1e-6)
    assert values["up_5"] == pytest.approx(0.2, abs=1e-6)
    assert features.problems(rim) == []


def test_the_old_curve_still_drives_the_rim(rim):
    features, rim_curve = load("model.features"), load("model.rim_curve")
    drivers = rim_curve.drivers(rim, features.input_paths(rim))
    assert None not in drivers and all(d.is_valid for d in drivers)
    point = rim_curve.curve_data(rim).splines[0].points[2]  # control point 3
    point.co = (point.co[0] * 0.9 / 1.2, point.co[1] * 0.9 / 1.2, point.co[2], point.co[3])
    bpy.context.view_layer.update()
    assert features.get_params(rim)["out_3"] == pytest.approx(0.9, abs=1e-5)
    features.set_params(rim, {"out_3": 1.1})
    bpy.context.view_layer.update()
    assert features.get_params(rim)["out_3"] == pytest.approx(1.1, abs=1e-5)


def test_the_old_sculpture_builds_as_it_was_saved(rim):
    sculpture = load("model.sculpture")
    coll = sculpture.of_object(rim)
    saved = json.loads(sculpture.settings(coll).last_report)
    report = building().build(coll).report.data
    assert report["solid"]["valid"]
    for key in ("faces", "borders", "sides", "genus"):
        assert report[key] == saved[key], key
    assert report["solid"]["volume"] == pytest.approx(saved["solid"]["volume"], rel=1e-6)
