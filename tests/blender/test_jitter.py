"""Jitter (Hild's broken symmetry): the batch's ``--jitter SEED`` and the
Jitter operator. A jittered sculpture keeps its topology and passes its
print checks, its solid moved, the same seed gives the same file bit for
bit, and the symmetry the example states no longer holds; a perturbation
too large to build leaves the sculpture as it was and names the seed."""

import importlib
import json

import numpy as np
import pytest
from scipy.spatial import cKDTree

from addon_state import MODULE, building
from test_examples import batch, error_lines, examples, manifold_of, read_stl
from test_symmetry import solid_of

#: a sculpture modelled as one sixth with CYCLIC_MIRROR symmetry (C3v), its
#: cross-tunnel on a mirror, and one modelled whole
SIXTHS, WHOLE = "lighthouse", "dyck_ring_5"
#: the lighthouse's features are packed tightly: small perturbations
AMOUNT = {SIXTHS: "0.02", WHOLE: "0.05"}
#: the lighthouse's cross-tunnel is kept once per coset of its mirror: its
#: copies are those of the first element of each coset, the turns by 120° and
#: 240° (the group's elements 1 and 3, ``assembly.symmetry.group``)
TWINS = {1: "Cross Tunnel 2", 3: "Cross Tunnel 4"}


def jittered(name, tmp_path, seed, *more, levels=2):
    stl = tmp_path / f"{name}-{seed}-{'-'.join(more)}.stl"
    run = batch(name, "--levels", levels, "--stl", stl, "--json", "--quiet",
                *(["--jitter", seed, "--jitter-amount", AMOUNT[name]] if seed is not None
                  else []), *more)
    return run, stl


@pytest.mark.parametrize("name", [SIXTHS, WHOLE])
def test_jitter_keeps_topology_and_validity_moves_the_solid_and_breaks_its_symmetry(
        name, tmp_path):
    plain, plain_stl = jittered(name, tmp_path, None)
    assert plain.returncode == 0, plain.stderr
    run, stl = jittered(name, tmp_path, 4)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    expect = examples.module(name).EXPECT
    assert {k: report[k] for k in expect} == expect
    assert report["solid"]["valid"], report["solid"]["problems"]
    assert manifold_of(stl).status().name == "NoError"
    info = report["jitter"]
    assert (info["seed"], info["amount"]) == (4, float(AMOUNT[name]))
    assert 1 <= info["attempt"] == len(info["rejected"]) + 1
    # the lighthouse's two copies of its cross-tunnel became features of their own
    assert info["twins"] == (sorted(TWINS.values()) if name == SIXTHS else [])
    before, after = (read_stl(p) for p in (plain_stl, stl))
    size = float(np.ptp(before.vertices, axis=0).max())
    assert cKDTree(before.vertices).query(after.vertices)[0].max() / size > 1e-3
    stated = examples.module(name).SYMMETRY
    assert not solid_of(before).failing(stated)
    assert solid_of(after).failing(stated)


def test_same_seed_gives_the_same_solid_bit_for_bit_and_another_seed_another(tmp_path):
    solids = {}
    for seed, copy in ((1, "a"), (1, "b"), (2, "a")):
        (tmp_path / copy).mkdir(exist_ok=True)
        run, stl = jittered(WHOLE, tmp_path / copy, seed)
        assert run.returncode == 0, run.stderr
        solids[seed, copy] = stl.read_bytes()
    assert solids[1, "a"] == solids[1, "b"]
    assert solids[1, "a"] != solids[2, "a"]


def test_a_perturbation_that_fails_its_print_checks_is_redrawn(tmp_path):
    """Seed 1 at amount 0.1 folds the ring's sheet on its first draws (found by
    trying seeds): those are rejected, and a later one is kept, valid."""
    stl = tmp_path / "ring.stl"
    run = batch(WHOLE, "--levels", 2, "--stl", stl, "--json", "--quiet", "--jitter", 1,
                "--jitter-amount", 0.1)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    rejected = report["jitter"]["rejected"]
    assert rejected and all(r.startswith("print checks failed: ") for r in rejected)
    assert report["jitter"]["attempt"] == len(rejected) + 1
    assert report["solid"]["valid"] and manifold_of(stl).status().name == "NoError"


def test_a_perturbation_too_large_to_build_is_a_clear_error_and_writes_nothing(tmp_path):
    stl = tmp_path / "out.stl"
    run = batch(WHOLE, "--levels", 1, "--stl", stl, "--quiet", "--jitter", 5,
                "--jitter-amount", 1)
    assert run.returncode == 2, run.stderr
    (line,) = error_lines(run)
    assert "seed 5" in line and "amount 1" in line and "none of 8 perturbations" in line
    assert "as it was" in line
    assert not stl.exists()


@pytest.mark.parametrize("options, message", [
    (["--jitter", "-1"], "a seed is a whole number"),
    (["--jitter-amount", "0.1"], "--jitter-amount needs --jitter SEED"),
    (["--jitter", "1", "--jitter-amount", "0"], "above 0 and at most 1"),
    (["--jitter", "1", "--jitter-amount", "3"], "above 0 and at most 1"),
])
def test_bad_jitter_options_are_named(options, message):
    run = batch(WHOLE, *options)
    assert run.returncode == 2
    (line,) = error_lines(run)
    assert message in line


def test_jitter_of_a_feature_test_piece_is_refused():
    run = batch("--feature", "funnel", "--jitter", "1")
    assert run.returncode == 2
    line = error_lines(run)[0]
    assert "--jitter" in line and "are for sculptures, not --feature test pieces" in line


# -- the operator, on an example added from the menu


def state(coll):
    """Everything of a sculpture the artist could tell apart."""
    sculpture = importlib.import_module(f"{MODULE}.model.sculpture")
    features = importlib.import_module(f"{MODULE}.model.features")
    s = sculpture.settings(coll)
    feats = {o.name: (np.array(o.matrix_world).round(9).tolist(), features.get_params(o))
             for o in sculpture.feature_objects(coll)}
    conn = s.connector.data
    co = np.empty(3 * len(conn.vertices))
    conn.vertices.foreach_get("co", co)
    result = s.result.data
    out = np.empty(3 * len(result.vertices))
    result.vertices.foreach_get("co", out)
    return (feats, sorted(o.name for o in coll.all_objects), co.tolist(), out.tolist(),
            s.symmetry, s.symmetry_order, s.weld_features, s.last_report, conn.name)


@pytest.fixture
def lighthouse(empty_scene):
    import bpy
    sculpture = importlib.import_module(f"{MODULE}.model.sculpture")
    assert bpy.ops.object.manifold_add_example(example=SIXTHS, build=False) == {"FINISHED"}
    coll = next(c for c in bpy.data.collections if sculpture.is_sculpture(c))
    sculpture.settings(coll).levels = 2
    building().build(coll)
    tunnel = coll.objects["Cross Tunnel"]
    bpy.context.view_layer.objects.active = tunnel
    return coll


def test_jitter_operator_unfolds_the_symmetry_and_keeps_a_valid_build(lighthouse):
    import bpy
    sculpture = importlib.import_module(f"{MODULE}.model.sculpture")
    assert bpy.types.OBJECT_OT_manifold_jitter.bl_description
    s = sculpture.settings(lighthouse)
    before = {o.name for o in sculpture.feature_objects(lighthouse)}
    assert s.symmetry == "CYCLIC_MIRROR"
    assert bpy.ops.object.manifold_jitter(seed=3, amount=0.02) == {"FINISHED"}
    after = {o.name for o in sculpture.feature_objects(lighthouse)}
    assert after - before == set(TWINS.values())
    assert s.symmetry == "NONE" and not s.last_error
    report = json.loads(s.last_report)
    expect = examples.module(SIXTHS).EXPECT
    assert {k: report[k] for k in expect} == expect
    assert report["solid"]["valid"]


def test_undo_takes_a_jitter_back(lighthouse):
    """Undo steps pushed as the interface pushes them around an operator (the
    headless file's window in the context): undo gives back the symmetric sculpture."""
    import bpy
    window = bpy.context.window_manager.windows[0]
    before = state(lighthouse)
    name = lighthouse.name
    bpy.ops.ed.undo_push(message="Before")
    assert bpy.ops.object.manifold_jitter(seed=3, amount=0.02) == {"FINISHED"}
    bpy.ops.ed.undo_push(message="Jitter")
    assert state(lighthouse) != before
    with bpy.context.temp_override(window=window, screen=window.screen):
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert state(bpy.data.collections[name]) == before  # undo reloads: fresh Python objects


def test_jitter_operator_that_finds_no_valid_perturbation_leaves_the_sculpture_as_it_was(
        lighthouse, no_errors_printed):
    import bpy
    before = state(lighthouse)
    with pytest.raises(RuntimeError, match="seed 7.*as it was"):
        bpy.ops.object.manifold_jitter(seed=7, amount=1.0)
    no_errors_printed.forget()  # the operator's error report, said on purpose
    assert state(lighthouse) == before
