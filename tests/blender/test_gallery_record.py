"""The recorded gallery builds match the examples as they are now (the README
gallery is generated from them: rerun ``python3.11 dev.py gallery`` when an
example changes)."""

import importlib
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
examples = importlib.import_module("blender_manifold_addon.examples")


def test_the_gallery_records_each_example_as_it_is_now():
    """The README gallery is generated from docs/gallery/gallery.json; rerun
    ``python3.11 dev.py gallery`` when an example changes."""
    record = {e["name"]: e for e in json.loads((ROOT / "docs/gallery/gallery.json").read_text())}
    for name in examples.available():
        mod = examples.module(name)
        entry = record[name]
        assert {k: entry["topology"][k] for k in mod.EXPECT} == mod.EXPECT, name
        assert entry["levels"] == mod.LEVELS, name
        assert entry["paper"] == getattr(mod, "PAPER", {}), name
        # the stages its figures show, pictured beside its skeleton
        assert tuple(entry.get("stages", {})) == getattr(mod, "STAGES", ()), name
        for stage, png in entry.get("stages", {}).items():
            assert png == f"docs/gallery/{name}-{stage}.png" and (ROOT / png).is_file(), name


def test_the_recorded_print_checks_are_those_of_a_fresh_build():
    """The gallery's print columns, for the example with the fewest solid faces,
    rebuilt at its gallery level with the same options as scripts/gallery.py."""
    import os
    import subprocess

    import numpy as np
    import pytest

    record = json.loads((ROOT / "docs/gallery/gallery.json").read_text())
    entry = min((e for e in record if e["name"] in examples.available()),
                key=lambda e: e["solid"]["faces"])
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", entry["name"],
                          "--levels", str(entry["levels"]), "--json", "--quiet",
                          "--print-checks", "--pose", entry["print"]["pose_mode"],
                          "--allow-invalid"],
                         cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    fresh = json.loads(run.stdout)["print"]
    recorded = entry["print"]
    assert np.allclose(fresh["pose"], recorded["pose"], atol=1e-6), entry["name"]
    assert fresh["stable"] == recorded["stable"]
    for key in ("support_area_mm2", "support_volume_mm3", "support_filament_mm3", "min_gap_mm",
                "min_bore_mm"):
        if recorded[key] is None:
            assert fresh[key] is None, key
        else:
            assert fresh[key] == pytest.approx(recorded[key], rel=1e-6), key
    assert fresh["size_mm"] == pytest.approx(recorded["size_mm"], rel=1e-6)
