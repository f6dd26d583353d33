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
