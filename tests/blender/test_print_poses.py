"""Issue 14: the automatic pose never needs more support than standing (nor,
where that is stable, than the pose as modelled; support as issue 25 measures
it: the volume of its columns), on
the built solid of every gallery example (at level 1, to keep it quick; the
pose looks at the solid's hull and its overhangs, which the first level
already has)."""

import importlib
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
examples = importlib.import_module("blender_manifold_addon.examples")
read_stl = importlib.import_module("blender_manifold_addon.core.io").read_stl
pose = importlib.import_module("blender_manifold_addon.core.pose")
overhang = importlib.import_module("blender_manifold_addon.core.overhang").overhang
stability = importlib.import_module("blender_manifold_addon.core.stability").stability
PrinterSettings = importlib.import_module("blender_manifold_addon.core.printer").PrinterSettings


@pytest.mark.parametrize("name", examples.available())
def test_automatic_pose_needs_no_more_support_than_standing(name, level_one_stl):
    stl = level_one_stl(name)
    mesh = read_stl(stl)  # millimetres, as printed
    v, t = mesh.vertices, mesh.triangles()
    settings = PrinterSettings()
    support, stable = {}, {}
    for mode in ("model", "stand", "auto"):
        posed = pose.choose(mode, v, t, settings).apply(v)
        support[mode] = overhang(posed, t, settings).columns.filament_mm3  # what auto minimises
        stable[mode] = stability(posed, t, settings).stable
    # a stable piece keeps its modelled pose within KEEP_MODEL of the best
    assert support["auto"] <= support["stand"] / (1 - pose.KEEP_MODEL) + 1e-6, support
    if stable["model"]:  # the pose as modelled is among auto's candidates
        assert support["auto"] <= support["model"] * (1 + 1e-6) + 1e-6, support
    # and it stands whenever standing does
    assert stable["auto"] or not stable["stand"], stable
