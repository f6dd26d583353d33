"""The README gallery is generated from the recorded gallery builds and covers
every example (rebuild it with ``python3.11 dev.py gallery``)."""

import importlib.util
import json
from pathlib import Path

import numpy as np

from blender_manifold_addon import examples
from blender_manifold_addon.core.support import SPARSE

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("gallery", ROOT / "scripts" / "gallery.py")
gallery = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gallery)


def recorded():
    return json.loads(gallery.RECORD.read_text())


def test_every_example_has_a_recorded_valid_build_and_a_picture():
    """(That the records match each example's EXPECT is tested with bpy, in
    tests/blender/test_examples.py.)"""
    record = {e["name"]: e for e in recorded()}
    assert sorted(record) == sorted(examples.available())
    for name, entry in record.items():
        assert entry["solid"]["valid"], name
        picture = ROOT / entry["picture"]
        assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_readme_gallery_is_the_generated_section():
    readme = (ROOT / "README.md").read_text()
    assert gallery.section(recorded()) in readme
    for name in examples.available():
        assert f"`{name}`" in readme


def test_the_recorded_print_checks_give_pose_support_gap_and_bore():
    """Every recorded example has the print checks of its gallery build (the
    automatic pose, support area, narrowest gap and bore). (That they agree
    with a fresh build is tested with bpy, in tests/blender/test_gallery_record.py.)"""
    for entry in recorded():
        assert "print" in entry, f"{entry['name']}: no print checks recorded (rebuild it)"
        p = entry["print"]
        # the verdict (the checks that failed or warned) since the print column came
        assert set(gallery.PRINT_FIELDS) <= set(p) <= set(gallery.PRINT_FIELDS + gallery.VERDICT), \
            entry["name"]
        assert p["pose_mode"] == gallery.PRINT_POSE, entry["name"]
        r = np.array(p["pose"])
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-9) and np.linalg.det(r) > 0, entry["name"]
        assert p["support_area_mm2"] >= 0 and len(p["size_mm"]) == 3, entry["name"]
        # the filament prints at least the columns' sparse share (core/support.py)
        assert p["support_filament_mm3"] >= SPARSE * p["support_volume_mm3"] >= 0, entry["name"]
        for key in ("min_gap_mm", "min_bore_mm"):
            assert p[key] is None or p[key] > 0, (entry["name"], key)


def test_a_turn_is_said_in_degrees_about_an_axis_without_minus_zero():
    """A turn about z, the axis a hair off it: (0.00, 0.00, 1.00), never -0.00."""
    axis = np.array([-1e-4, 0.0, 1.0]) / np.linalg.norm([-1e-4, 0.0, 1.0])
    k = -np.cross(np.eye(3), axis).T  # k @ v = axis × v
    quarter = np.eye(3) + k + k @ k
    half = 2 * np.outer(axis, axis) - np.eye(3)
    assert gallery.turn(quarter) == "90° about (0.00, 0.00, 1.00)"
    assert gallery.turn(half) == "180° about (0.00, 0.00, 1.00)"
    assert gallery.turn(np.eye(3)) == "as modelled"


def test_the_print_column_says_printable_or_names_the_failing_checks():
    findings = [{"check": "gap", "severity": "error"}, {"check": "bore", "severity": "warning"},
                {"check": "gap", "severity": "error"}, {"check": "wall", "severity": "error"}]
    p = gallery.verdict(findings)
    assert p == {"errors": ["gap", "wall"], "warnings": ["bore"]}
    assert gallery.printable(p) == "**no**: gap, wall (warns: bore)"
    assert gallery.printable(gallery.verdict(findings[1:2])) == "printable (warns: bore)"
    assert gallery.printable(gallery.verdict([])) == "printable"
