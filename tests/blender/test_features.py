"""Feature kinds in Blender: the Geometry Nodes group gives exactly the mesh
the numpy formulas give, the Add operators work like Blender's primitives,
and the batch entry builds a printable test piece."""

import importlib
import json
import random
import subprocess
import sys
from pathlib import Path

import bpy
import numpy as np
import pytest

from addon_state import MODULE

ROOT = Path(__file__).resolve().parents[2]


def addon_modules():
    """The add-on's own modules, as Blender imported them (bl_ext....)."""
    def load(name):
        return importlib.import_module(f"{MODULE}.{name}")
    return (load("model.features"), load("generators").KINDS, load("generators.feature"),
            load("bl.mesh"))


def kind_names():
    from blender_manifold_addon.generators import KINDS
    return list(KINDS)


def samples(kind, n, seed):
    """Defaults, both extremes of every parameter, and random mixes."""
    rng = random.Random(seed)
    out = [{}]
    for p in kind.params:
        top = min(p.max, p.min + 10) if p.integer else p.max
        out += [{p.name: p.min}, {p.name: top}]
    for _ in range(n):
        out.append({p.name: (rng.randint(int(p.min), int(min(p.max, p.min + 10))) if p.integer
                             else rng.uniform(p.min, p.max)) for p in kind.params})
    return out


@pytest.fixture
def modules(empty_scene):
    return addon_modules()


@pytest.mark.parametrize("name", kind_names())
def test_geometry_nodes_equal_the_formulas(modules, name):
    features, kinds, feature, blender_mesh = modules
    kind = kinds[name]
    obj = features.create(kind, {})
    for values in samples(kind, 4, seed=name):
        features.set_params(obj, kind.values(values))
        got = blender_mesh.evaluated_feature(obj)
        want = feature.reference_mesh(kind, values)
        assert np.array_equal(got.mesh.corner_verts, want.mesh.corner_verts), values
        assert np.array_equal(got.mesh.face_offsets, want.mesh.face_offsets), values
        size = float(kind.size(feature.NumpyMath(), kind.values(values)))
        assert np.abs(got.mesh.vertices - want.mesh.vertices).max() < 2e-5 * size, values
        assert np.array_equal(got.port, want.port), values
        assert np.array_equal(got.port_index, want.port_index), values


@pytest.mark.parametrize("name", kind_names())
def test_add_operator_places_a_live_feature_at_the_cursor(modules, name):
    features, kinds, _, blender_mesh = modules
    kind = kinds[name]
    scene = bpy.context.scene
    scene.cursor.location = (1.0, -2.0, 3.0)
    counts = {p.name: int(p.min) + 1 for p in kind.params if p.integer}
    op = getattr(bpy.ops.object, f"manifold_add_{name}")
    assert op(**counts) == {"FINISHED"}
    obj = bpy.context.active_object
    assert features.kind_of(obj) is kind
    assert tuple(obj.location) == (1.0, -2.0, 3.0)
    # a rim's curve stores its points in float32: the drivers read them back that close
    assert features.get_params(obj) == pytest.approx(kind.values(counts), abs=1e-6)
    # the group is shared by all features of a kind
    assert op() == {"FINISHED"}
    assert features.modifier(bpy.context.active_object).node_group is \
        features.modifier(obj).node_group
    before = blender_mesh.evaluated_feature(obj).mesh.n_vertices
    bigger = {n: v + 1 for n, v in counts.items()}
    features.set_params(obj, kind.values(bigger))
    assert blender_mesh.evaluated_feature(obj).mesh.n_vertices > before


def test_add_menu_lists_every_kind(modules):
    _, kinds, _, _ = modules
    menu = bpy.types.VIEW3D_MT_manifold_add
    assert menu.bl_label == "Manifold Feature"
    for name in kinds:
        assert hasattr(bpy.ops.object, f"manifold_add_{name}")


def batch(*args):
    return subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", *map(str, args)],
                          cwd=ROOT, capture_output=True, text=True)


def test_batch_builds_each_kind(tmp_path):
    for name in kind_names():
        stl = tmp_path / f"{name}.stl"
        run = batch("--feature", name, "--levels", 2, "--stl", stl, "--json", "--quiet")
        assert run.returncode == 0, run.stderr
        report = json.loads(run.stdout)
        assert report["solid"]["valid"]
        assert stl.stat().st_size > 84


def test_listed_ports_are_the_ports_each_feature_carries(modules):
    """--list-features names the ports Bridge Ports takes, one per port the
    evaluated feature marks on its vertices."""
    features, kinds, _, blender_mesh = modules
    listing = {k["name"]: k["ports"] for k in json.loads(batch("--list-features").stdout)}
    for name, kind in kinds.items():
        marked = set(blender_mesh.evaluated_feature(features.create(kind, {})).port.tolist())
        if kind.evaluate is not None:  # a sweep carries those its path and profile give it
            assert marked - {0} <= set(range(1, len(listing[name]) + 1)), name
        else:
            assert len(listing[name]) == len(marked - {0}), name
        assert len(set(listing[name])) == len(listing[name]), name


def test_batch_rejects_bad_input():
    listing = json.loads(batch("--list-features").stdout)
    assert [k["name"] for k in listing] == kind_names()
    name = listing[0]["name"]
    for args in (["--feature", "nonesuch"], ["--feature", name, "--set", "nonesuch=1"],
                 ["--feature", name, "--set", f"{listing[0]['params'][0]['name']}=abc"]):
        run = batch(*args)
        assert run.returncode == 2
        assert [line for line in run.stderr.splitlines() if line.startswith("error:")]


def test_batch_runs_as_a_script_like_blender_python():
    """``blender -b --python batch.py -- ARGS`` runs the file as __main__ and
    leaves Blender's own arguments before ``--``."""
    script = ROOT / "blender_manifold_addon" / "batch.py"
    run = subprocess.run([sys.executable, str(script), "--", "--feature", kind_names()[0],
                          "--levels", "1", "--json", "--quiet"],
                         cwd="/", capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["solid"]["valid"]
