"""manifold3d in a helper process (``core.referee``): its verdict is manifold3d's
here for any solid, whole or damaged; the asking process goes on meanwhile;
a helper that died is started again, and one that cannot start leaves the
answer to this process."""

import concurrent.futures
import os
import signal
import sys
import threading
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.core import referee
from blender_manifold_addon.core.checks import finish
from blender_manifold_addon.core.refereeing import judged
from blender_manifold_addon.core.pipeline import build

from . import surfaces
from .strategies import any_surfaces

DAMAGE = ("none", "drop", "flip", "duplicate", "out of range", "negative", "not finite",
          "beyond float32", "int64", "empty")


def damaged(points, triangles, damage, at):
    """The solid's points and triangles with one kind of ``damage`` at triangle ``at``."""
    points, triangles = points.copy(), triangles.copy()
    at %= len(triangles)
    if damage == "drop":
        triangles = np.delete(triangles, at, axis=0)
    elif damage == "flip":
        triangles[at] = triangles[at, ::-1]
    elif damage == "duplicate":
        triangles = np.concatenate([triangles, triangles[at:at + 1]])
    elif damage == "out of range":
        triangles[at, 0] = len(points) + at
    elif damage == "negative":
        triangles[at, 1] = -1
    elif damage == "not finite":
        points[triangles[at, 2]] = np.nan
    elif damage == "beyond float32":
        points[triangles[at, 2], 0] = 1e39
    elif damage == "int64":
        triangles = triangles.astype(np.int64)
    elif damage == "empty":
        points, triangles = points[:0], triangles[:0]
    return points, triangles


@settings(max_examples=30, deadline=None)
@given(any_surfaces(), st.sampled_from(DAMAGE), st.integers(0, 10 ** 6))
def test_the_helper_answers_as_manifold3d_does_here(surface, damage, at):
    solid = build(surface.mesh, 1, 0.05, check=False).solid.mesh
    points, triangles = damaged(solid.vertices, solid.triangles(np.int32), damage, at)
    assert referee.ask(points, triangles) == referee.in_process(points, triangles)
    assert referee.helper().broken is None


def a_large_solid():
    """A solid manifold3d takes a while over: tenths of a second."""
    solid = build(surfaces.torus(60, 25).mesh, 3, 0.05, check=False).solid.mesh
    return solid.vertices, solid.triangles(np.int32)


def test_the_asking_process_goes_on_while_the_helper_works():
    """A thread waiting on the helper lets the others run: the main thread,
    waking every millisecond as an interface does, wakes many times before
    the verdict is in (manifold3d asked here holds the GIL throughout: the
    main thread then wakes only when it is done)."""
    points, triangles = a_large_solid()
    referee.ask(points[:0], triangles[:0])  # the helper started, as after a first check
    asked = threading.Event()

    def check():
        asked.set()
        return referee.ask(points, triangles)

    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        verdict = pool.submit(check)
        asked.wait()
        wakes = 0
        while not verdict.done():
            time.sleep(0.001)
            wakes += 1
        assert verdict.result() == "NoError"
    assert wakes >= 20, wakes


def a_small_solid():
    solid = build(surfaces.torus(8, 5).mesh, 1, 0.05, check=False).solid.mesh
    return solid.vertices, solid.triangles(np.int32)


def test_a_helper_that_died_is_started_again():
    points, triangles = a_small_solid()
    assert referee.ask(points, triangles) == "NoError"
    first = referee.helper().pid()
    os.kill(first, signal.SIGKILL)
    broken = triangles[1:]
    assert referee.ask(points, broken) == referee.in_process(points, broken) == "NotManifold"
    assert referee.ask(points, triangles) == "NoError"
    assert referee.helper().pid() not in (None, first)
    assert referee.helper().broken is None


def test_without_an_interpreter_for_the_helper_the_answer_comes_from_here(monkeypatch,
                                                                       tmp_path):
    referee.close()
    monkeypatch.setattr(sys, "executable", str(tmp_path / "no-python-here"))
    points, triangles = a_small_solid()
    broken = triangles[1:]
    assert referee.ask(points, broken) == "NotManifold"
    assert referee.ask(points, triangles) == "NoError"
    assert "no-python-here" in referee.helper().broken
    assert referee.helper().pid() is None
    monkeypatch.undo()
    referee.close()  # and the next ask starts a helper again
    assert referee.ask(points, broken) == "NotManifold"
    assert referee.helper().pid() is not None


@pytest.mark.parametrize("surface", [surfaces.torus(8, 5), surfaces.twisted_ring(1)],
                         ids=["torus", "band"])
def test_slow_checks_through_the_helper_give_the_verdict_of_checks_here(surface):
    result = build(surface.mesh, 2, 0.05, defer_checks=True)
    here = judged(finish(result.report, result.pending.run()), result.question.answer())
    # a plan of the same faces anew: manifold3d is asked again, of the helper
    again = build(surface.mesh, 2, 0.05, defer_checks=True)
    there = judged(finish(again.report, again.pending.run()),
                   again.question.answer(referee.ask))
    assert there.as_dict() == here.as_dict()
    assert there.valid and there.manifold == "NoError"


def flipped(points, triangles):
    return damaged(points, triangles, "flip", 0)


START_BANNER = "print('a banner on the helper interpreter stdout')\n"

#: prints as manifold3d is first imported, i.e. while the helper serves
IMPORT_BANNER = """
import sys

class Banner:
    def find_spec(self, name, path=None, target=None):
        if name == "manifold3d":
            print("manifold3d: a library banner on stdout", flush=True)
        return None

sys.meta_path.insert(0, Banner())
"""


@pytest.mark.parametrize("banner", [START_BANNER, IMPORT_BANNER], ids=["at start", "on import"])
def test_what_the_helper_prints_never_passes_for_a_verdict(banner, tmp_path, monkeypatch):
    """A helper interpreter with a ``sitecustomize`` that prints on stdout:
    every verdict is still manifold3d's for that solid. Printed as the
    interpreter starts, it makes the helper broken (the answers come from
    here); printed while the helper serves, it goes to stderr."""
    (tmp_path / "sitecustomize.py").write_text(banner)
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))
    helper = referee.Helper()
    try:
        points, triangles = a_small_solid()
        bad = flipped(points, triangles)
        for _ in range(2):
            assert helper.ask(*bad) == referee.in_process(*bad) != "NoError"
            assert helper.ask(points, triangles) == "NoError"
        assert (helper.broken is not None) == (banner == START_BANNER), helper.broken
        if banner == START_BANNER:
            assert "not a message" in helper.broken
    finally:
        helper.close()


def test_a_stopped_helper_is_ended_and_the_answer_comes_from_here():
    """A SIGSTOPped helper: ``ask`` returns after the timeout with this
    process's verdict, the helper is ended, and the next ``ask`` starts one
    (a new helper's first answer has ``STARTUP`` more, whatever the load)."""
    helper = referee.Helper(seconds=0.5, seconds_per_triangle=0)
    try:
        points, triangles = a_small_solid()
        assert helper.ask(points, triangles) == "NoError"
        stopped = helper.pid()
        os.kill(stopped, signal.SIGSTOP)
        bad = flipped(points, triangles)
        assert helper.ask(*bad) == referee.in_process(*bad) != "NoError"
        assert helper.pid() is None and helper.broken is None
        with pytest.raises(ProcessLookupError):
            os.kill(stopped, 0)
        assert helper.ask(*bad) == referee.in_process(*bad)
        assert helper.pid() not in (None, stopped)
    finally:
        helper.close()


def test_the_timeout_grows_with_the_solid():
    helper = referee.Helper()
    assert helper.timeout(0) == helper.seconds
    assert helper.timeout(10 ** 6) > helper.timeout(10 ** 3) > helper.seconds
