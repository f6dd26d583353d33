"""Checks that never block the artist (issue 13): a live rebuild writes its result
and quick checks at once, marked pending, and the slow part of our proof (the
self-intersection test) runs on a worker thread whose verdict a timer writes;
manifold3d's verdict, every build's, comes from a helper process (issue 27).
The worker is real; ``live.before_check`` only holds it back, as a slow check
would. A live rebuild at Live Levels is a draft that export refuses."""

import json
import os
import threading
import time

import bpy
import numpy as np
import pytest

from conftest import disable_addon
from test_sculpture import load, tube
from test_ui_live_export import draw, texts
from addon_state import building, refereed


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("services.connect"), load("model.features"), load("generators").KINDS


class Gates:
    """``live.before_check`` that holds the k-th check (from 0) until ``open(k)``."""

    def __init__(self):
        self.lock = threading.Lock()
        self.pairs = {}
        self.calls = 0
        self.all_open = False

    def pair(self, k):
        with self.lock:
            if k not in self.pairs:
                self.pairs[k] = (threading.Event(), threading.Event())
                if self.all_open:
                    self.pairs[k][1].set()
            return self.pairs[k]

    def __call__(self):
        with self.lock:
            k, self.calls = self.calls, self.calls + 1
        entered, go = self.pair(k)
        entered.set()
        go.wait()

    def open(self, k):
        self.pair(k)[1].set()

    def entered(self, k):
        self.pair(k)[0].wait()

    def open_all(self):
        with self.lock:
            self.all_open = True
            pairs = list(self.pairs.values())
        for _, go in pairs:
            go.set()


@pytest.fixture
def live(mods):
    module = load("services.live")
    module.rebuild_pending()
    return module


@pytest.fixture
def gates(live):
    held = Gates()
    live.before_check = held
    yield held
    held.open_all()  # before the add-on is disabled: unregister waits for the worker
    live.before_check = None


def live_tube(mods):
    coll, low, high = tube(mods)
    building().build(coll)
    bpy.context.view_layer.objects.active = low
    return coll, low


def change(live, features, low, **params):
    """A feature change as the artist makes it, and the live rebuild after it."""
    features.set_params(low, params)
    bpy.context.view_layer.update()
    assert live.rebuild_pending() != []


def settle(live, coll):
    """Poll as the timer does until the sculpture's check is written."""
    while live.checking(coll):
        live.poll_checks()
        time.sleep(0.005)


def solid_report(sculpture, coll):
    return json.loads(sculpture.settings(coll).last_report)["solid"]


def fresh(sculpture, coll, levels=None):
    """A synchronous build of the sculpture as it is now, from nothing."""
    s = sculpture.settings(coll)
    assembly = building().gather(coll, bpy.context.evaluated_depsgraph_get())
    return load("core.pipeline").build(
        assembly.mesh, s.levels if levels is None else levels, s.thickness_mm / s.mm_per_unit,
        even=s.even, keep_corners=s.keep_corners)


def checks_panel(ui):
    return texts(draw(ui.VIEW3D_PT_manifold_checks))


def test_a_live_change_shows_checking_then_the_verdict(live, gates, mods):
    sculpture, _, features, _ = mods
    ui = load("ui.panels")
    coll, low = live_tube(mods)
    change(live, features, low, top_radius=1.1)
    shown = checks_panel(ui)
    assert shown[:2] == ["Printable", "Checking…"] and "Yes" not in shown
    pending = solid_report(sculpture, coll)
    assert pending["pending"] and not pending["valid"] and pending["manifold"] == "checking"
    assert "Print checks running: export waits for them" in texts(
        draw(ui.VIEW3D_PT_manifold_export))

    gates.open(0)
    settle(live, coll)
    assert checks_panel(ui)[:2] == ["Printable", "Yes"]
    expected = fresh(sculpture, coll).report.as_dict()
    written = solid_report(sculpture, coll)
    assert {k: written[k] for k in expected} == json.loads(json.dumps(expected))


def test_a_stale_check_finishing_late_never_overwrites_a_newer_result(live, gates, mods):
    sculpture, _, features, _ = mods
    ui = load("ui.panels")
    coll, low = live_tube(mods)
    change(live, features, low, top_radius=1.1)
    gates.entered(0)  # the first check runs (held) ...
    change(live, features, low, top_radius=1.3)  # ... when a second change comes
    gates.open(0)
    gates.entered(1)  # the first check has finished: the worker took the second
    live.poll_checks()
    assert solid_report(sculpture, coll)["pending"]  # the first's verdict was not written
    assert checks_panel(ui)[1] == "Checking…"

    gates.open(1)
    settle(live, coll)
    expected = fresh(sculpture, coll).report.as_dict()
    written = solid_report(sculpture, coll)
    assert {k: written[k] for k in expected} == json.loads(json.dumps(expected))
    assert checks_panel(ui)[:2] == ["Printable", "Yes"]


def test_a_build_drops_the_pending_check_of_the_live_one_before(live, gates, mods):
    sculpture, _, features, _ = mods
    coll, low = live_tube(mods)
    change(live, features, low, top_radius=1.1)
    assert live.checking(coll)
    held = live.state.checks[coll.session_uid]
    assert bpy.ops.object.manifold_build() == {"FINISHED"}  # runs our whole proof itself
    # the live check is dropped; only manifold3d's verdict on the Build is to come
    check = live.state.checks[coll.session_uid]
    assert check is not held and check.proof is None
    written = solid_report(sculpture, coll)
    assert written["valid"] and not written["pending"]
    gates.open(0)
    assert refereed(coll).solid.manifold == "NoError"


def test_export_during_a_pending_check_waits_and_writes_the_checked_solid(live, gates, mods,
                                                                          tmp_path):
    sculpture, _, features, _ = mods
    coll, low = live_tube(mods)
    change(live, features, low, top_radius=1.1)
    assert solid_report(sculpture, coll)["pending"]
    path = tmp_path / "pending.stl"
    opener = threading.Timer(0.2, gates.open, (0,))  # the check ends while export waits
    opener.start()
    try:
        assert bpy.ops.export_mesh.manifold_stl(filepath=str(path)) == {"FINISHED"}
    finally:
        opener.join()
    written = solid_report(sculpture, coll)
    assert written["valid"] and not written["pending"]
    s = sculpture.settings(coll)
    expected = (fresh(sculpture, coll).solid.mesh.vertices * s.mm_per_unit).astype(np.float32)
    points = load("core.io").read_stl(str(path)).vertices.astype(np.float32)
    assert np.array_equal(np.unique(points, axis=0), np.unique(expected, axis=0))


def test_a_file_load_with_a_pending_check_leaves_nothing_behind(live, gates, mods):
    _, _, features, _ = mods
    coll, low = live_tube(mods)
    change(live, features, low, top_radius=1.1)
    gates.entered(0)
    assert bpy.ops.wm.read_homefile(use_empty=True) == {"FINISHED"}
    assert live.poll_checks() is None  # nothing left to write into the new file
    gates.open(0)
    # a sculpture of the new file builds and checks live as ever
    coll, low = live_tube(mods)
    change(live, features, low, top_radius=1.2)
    gates.open(1)
    settle(live, coll)
    assert solid_report(mods[0], coll)["valid"]


def test_unregister_with_a_pending_check_waits_for_the_worker(live, gates, mods):
    _, _, features, _ = mods
    coll, low = live_tube(mods)
    change(live, features, low, top_radius=1.1)
    change(live, features, low, top_radius=1.2)  # one running (held), one queued
    gates.entered(0)
    opener = threading.Timer(0.2, gates.open_all)
    opener.start()
    try:
        disable_addon()  # the harness fails the test on any traceback, from any thread
    finally:
        opener.join()
    assert live._workers == {} and live.state.checks == {}


def test_live_checks_have_manifold3d_run_in_the_helper_which_unregister_ends(live, mods):
    """manifold3d holds the GIL while it works: on a thread here it would stop
    the interface, so Build and a live check have the helper process
    (``core.referee``) run it; the add-on's unregister ends the helper."""
    sculpture = mods[0]
    referee = load("core.referee")
    referee.close()
    coll, _ = live_tube(mods)  # Build: our proof here, manifold3d in the helper
    assert refereed(coll).solid.manifold == "NoError"
    first = referee.helper().pid()
    assert first not in (None, os.getpid())
    s = sculpture.settings(coll)
    s.live_levels = 1  # faces new to the sculpture's plan: manifold3d is asked of them
    live.on_settings_change()
    assert live.rebuild_pending() == [coll]
    live.wait_for_checks(coll)
    report = solid_report(sculpture, coll)
    assert report["valid"] and report["manifold"] == "NoError"
    assert referee.helper().pid() == first  # the same helper, kept for later solids
    assert referee.helper().broken is None
    disable_addon()
    assert referee.helper().pid() is None


# ---------------------------------------------------------------- draft level

def test_live_levels_make_a_draft_that_export_refuses_and_build_makes_whole(live, mods,
                                                                            tmp_path):
    sculpture, _, features, _ = mods
    ui = load("ui.panels")
    coll, low = live_tube(mods)
    s = sculpture.settings(coll)
    s.live_levels = 1  # under the sculpture's 2
    live.on_settings_change()  # what the message bus calls in a window
    assert live.rebuild_pending() == [coll]
    live.wait_for_checks(coll)
    report = json.loads(s.last_report)
    assert report["draft"] and report["levels"] == 1
    assert report["solid"]["faces"] == fresh(sculpture, coll, levels=1).solid.mesh.n_faces
    assert report["solid"]["valid"]  # checked, at its own level
    shown = checks_panel(ui)
    assert "A live draft at level 1 of 2: build for the full levels" in shown
    assert "Yes" not in shown
    path = tmp_path / "draft.stl"
    with pytest.raises(RuntimeError, match="is a live draft at level 1 of 2"):
        bpy.ops.export_mesh.manifold_stl(filepath=str(path))
    assert not path.exists()

    assert bpy.ops.object.manifold_build() == {"FINISHED"}
    report = json.loads(s.last_report)
    assert not report["draft"] and report["levels"] == 2
    assert report["solid"]["faces"] == fresh(sculpture, coll).solid.mesh.n_faces
    assert bpy.ops.export_mesh.manifold_stl(filepath=str(path)) == {"FINISHED"}


def test_live_levels_above_the_levels_build_the_levels(live, mods):
    sculpture, _, features, _ = mods
    coll, low = live_tube(mods)
    sculpture.settings(coll).live_levels = 5
    change(live, features, low, top_radius=1.1)
    live.wait_for_checks(coll)
    report = json.loads(sculpture.settings(coll).last_report)
    assert not report["draft"] and report["levels"] == 2 and report["solid"]["valid"]
