"""Each sculpture owns its build plan (what its faces decide, ``core.memo``): a rebuild
after a move reuses it and equals a build from nothing, sculptures never evict each
other, and a file load frees every plan."""

import gc
import weakref

import bpy
import numpy as np

from test_sculpture import load, mods, result_points, tube  # noqa: F401 (mods is a fixture)
from addon_state import building


def kept(sculpture, coll):
    """What the sculpture's plan holds: its control faces' connectivity objects."""
    return [value for _, value in building().plan_of(coll).entries]


def test_a_moved_feature_reuses_the_plan_and_equals_a_build_from_nothing(mods):
    sculpture, _, _, _ = mods
    coll, low, _ = tube(mods)
    building().build(coll)
    [first] = kept(sculpture, coll)
    low.location.x += 0.05
    warm = building().build(coll).report.data
    assert kept(sculpture, coll) == [first] and kept(sculpture, coll)[0] is first
    positions = result_points(sculpture, coll).copy()
    building().plan_of(coll).clear()
    cold = building().build(coll).report.data
    assert np.array_equal(result_points(sculpture, coll), positions)
    warm.pop("timings"), cold.pop("timings")
    assert warm == cold


def test_sculptures_keep_their_own_plans(mods):
    sculpture = mods[0]
    colls = []
    for k in range(3):
        coll, low, high = tube(mods)
        for obj in (low, high):
            obj.location.x += 10.0 * k
        colls.append(coll)
    for coll in colls:
        building().build(coll)
    first = [kept(sculpture, c)[0] for c in colls]
    for coll in colls:
        building().build(coll)
    assert all(kept(sculpture, c)[0] is f for c, f in zip(colls, first))
    assert len({id(building().plan_of(c)) for c in colls}) == 3


def test_a_file_load_frees_every_plan(mods):
    sculpture = mods[0]
    coll, _, _ = tube(mods)
    building().build(coll)
    held = weakref.ref(kept(sculpture, coll)[0])
    assert bpy.ops.wm.read_homefile(use_empty=True) == {"FINISHED"}
    gc.collect()
    assert held() is None
    assert building()._plans == {}


def test_a_rebuild_with_the_same_faces_moves_the_result_in_place(mods):
    sculpture, _, features, _ = mods
    coll, low, _ = tube(mods)
    building().build(coll)
    result = sculpture.settings(coll).result
    first = result.data.as_pointer()
    low.location.x += 0.05
    building().build(coll)
    assert result.data.as_pointer() == first
    moved_in_place = result_points(sculpture, coll).copy()
    # the same build written as a new mesh holds the same points
    result.data = bpy.data.meshes.new("not the result")
    building().build(coll)
    assert result.data.as_pointer() != first
    assert np.array_equal(result_points(sculpture, coll), moved_in_place)
    # other faces: a new mesh
    second, faces = result.data.as_pointer(), len(result.data.polygons)
    features.set_params(low, {"segments": 16})
    building().build(coll)
    assert result.data.as_pointer() != second and len(result.data.polygons) > faces
