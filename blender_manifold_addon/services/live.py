"""Live rebuild: a change to a live sculpture rebuilds it.

A depsgraph handler notes which sculptures changed; in the GUI a timer rebuilds
them ``DEBOUNCE`` seconds after the last change, so dragging a slider stays
smooth. Timers do not run headless, so tests call ``rebuild_pending`` (what the
timer calls) directly.

Settings changes come through the message bus (a Python update callback on the
settings would do too, but the bpy 4.2 module crashes at exit with one), which
Blender serves only in a window: headless, ``on_settings_change`` is called
directly.

A build writes the result object, the connector's anchored vertices and the
sculpture's status properties, and those writes come back as depsgraph updates
that must not start another build. Features are never written by a build, so a
geometry or transform update of one always counts. An update of the connector
or of the sculpture collection counts only when what a build reads of them
(``inputs``) differs from what the last build saw.

While the connector is in Edit Mode its mesh data lags behind the edit data,
so live rebuild waits: the sculpture forgets what its last build saw, and the
update that leaving Edit Mode brings rebuilds it.

A live rebuild builds at the sculpture's Live Levels and never waits for the
slow part of our proof (self-intersections, float32 coincidence): it writes
the result and the quick checks at once, marked pending ("checking…"), and
hands the slow ones to one worker thread, which touches only numpy arrays,
never bpy. Every build, Build's too, also leaves manifold3d's verdict, the
referee's, to come: a second thread asks it of a helper process
(``core.referee``: manifold3d holds the GIL while it works, which on any
thread here would stop the interface for its whole run, about 2 s on the
largest gallery piece), waiting on a pipe meanwhile. A timer on the main
thread (headless: ``poll_checks``, called directly) writes each verdict as it
comes. Each sculpture has at most one check that counts, the one of its
latest build: any newer build drops it (the generation), so a stale check
that finishes late is ignored.
The batch asks manifold3d itself; export waits for a pending check
(``wait_for_checks``).
"""

import concurrent.futures
import time
from dataclasses import dataclass, field

import bpy
import numpy as np
from bpy.app.handlers import persistent

from ..model import sculpture
from ..core import referee
from ..model.settings import NAMES as BUILD_SETTINGS
from ..core.slow_checks import Verdict
from . import build

#: seconds after the last change before the rebuild starts
DEBOUNCE = 0.15

#: seconds between looks at the running checks
POLL = 0.05

#: every settings property whose change may call for a rebuild
WATCHED = (*BUILD_SETTINGS, "live", "live_levels", "connector")
_OWNER = object()  # of the message bus subscriptions, to drop them all at once

@dataclass(eq=False)
class Check:
    """What one build left to run, running or queued: our slow checks (None
    when the build ran them) and manifold3d's verdict."""
    proof: concurrent.futures.Future | None
    referee: concurrent.futures.Future
    outcome: build.Outcome

    @property
    def futures(self):
        return [f for f in (self.proof, self.referee) if f is not None]


@dataclass
class State:
    """Everything live rebuild remembers, per sculpture by ``Collection.session_uid``
    (which survives renames within a session)."""
    #: waiting for a rebuild
    pending: set = field(default_factory=set)
    #: what each one's last build saw (``inputs``)
    built: dict = field(default_factory=dict)
    #: changed since their last build
    changed: set = field(default_factory=set)
    #: the check that counts: that of its latest build. Each build replaces it (a new
    #: generation), and a verdict is written only by the check still held here, so a
    #: stale one finishing late is never written.
    checks: dict = field(default_factory=dict)
    last_change: float = 0.0
    #: a rebuild is writing: its own updates are not changes
    building: bool = False

    def reset(self):
        """Forget everything (a file loaded, the add-on unregistered); a running check
        finishes unread."""
        for check in self.checks.values():
            for future in check.futures:
                future.cancel()
        self.__init__()


state = State()
#: the threads our slow checks and manifold3d's questions run on, made on first use
_workers = {}
#: for tests: called on the worker before each check runs, to hold it back
before_check = None


def enabled():
    """The add-on preference that switches live rebuild on and off everywhere."""
    prefs = sculpture.preferences()
    return prefs is not None and prefs.live_rebuild


def inputs(collection):
    """What a build reads of a sculpture besides its features' geometry and
    placement, as one comparable value."""
    s = sculpture.settings(collection)
    return (tuple(getattr(s, name) for name in (*BUILD_SETTINGS, "live_levels")),
            tuple(sorted(o.name for o in sculpture.feature_objects(collection))),
            build.connector_digest(sculpture.connector_of(collection)))


def remember(collection):
    """Note what a build just saw, so its own writes are not taken for changes
    and changes it already took in are not built again. Every successful build
    calls it (``build.on_built``), a failed live one too."""
    state.built[collection.session_uid] = inputs(collection)
    state.pending.discard(collection.session_uid)
    state.changed.discard(collection.session_uid)


def changed_since_build(collection):
    """Whether the sculpture changed (in this session) since its last build."""
    return collection.session_uid in state.changed


def out_of_date(collection):
    """Whether the sculpture is not what its result was built from (in Edit Mode
    the connector's mesh data lags its edit: taken as changed)."""
    return sculpture.connector_in_edit_mode(collection) \
        or build.fingerprint(collection) != sculpture.settings(collection).built_from


def dirty_sculptures(objects, collections=()):
    """The live sculptures to rebuild after an update of the objects named in
    ``objects`` (their geometry or transform) and the collections named in
    ``collections``.

    A sculpture that changed while not live forgets what its last build saw, so
    that switching it live later brings it up to date."""
    objects, collections = set(objects), set(collections)
    if not objects and not collections:
        return []
    live_everywhere = enabled()
    out = []
    for coll in bpy.data.collections:
        if not sculpture.is_sculpture(coll):
            continue
        s = sculpture.settings(coll)
        feature_names = {o.name for o in sculpture.feature_objects(coll)}
        if not sculpture.has_parts(coll):
            # nothing to build: a fresh sculpture must not show an error, and a built
            # one whose parts are all gone keeps its result, out of date
            if s.built_from and out_of_date(coll):
                state.changed.add(coll.session_uid)
                state.built.pop(coll.session_uid, None)
            continue
        touched = coll.name in collections or (s.connector is not None
                                               and s.connector.name in objects)
        if sculpture.connector_in_edit_mode(coll):
            if touched or feature_names & objects:
                state.built.pop(coll.session_uid, None)  # leaving Edit Mode rebuilds it
                state.changed.add(coll.session_uid)
            continue
        changed = bool(feature_names & objects) or (
            touched and inputs(coll) != state.built.get(coll.session_uid))
        if not changed:
            continue
        state.changed.add(coll.session_uid)
        if live_everywhere and s.live:
            out.append(coll)
        else:
            state.built.pop(coll.session_uid, None)
    return out


def schedule(collections):
    """Rebuild these sculptures once no change has come for ``DEBOUNCE`` seconds."""
    if not collections:
        return
    state.pending.update(c.session_uid for c in collections)
    state.last_change = time.monotonic()
    if not bpy.app.background and not bpy.app.timers.is_registered(_tick):
        bpy.app.timers.register(_tick, first_interval=DEBOUNCE)


def pending():
    """The sculptures waiting for a rebuild."""
    return [c for c in bpy.data.collections if c.session_uid in state.pending]


def _tick():
    wait = state.last_change + DEBOUNCE - time.monotonic()
    if wait > 1e-3:
        return wait  # a change came since this timer was set: wait for quiet
    rebuild_pending()
    return None


def rebuild_pending():
    """Rebuild every live sculpture waiting for it; returns those built. A failed
    build leaves its message in the sculpture's ``last_error``, never raises."""
    # changes not yet evaluated become pending now; none can come during the builds
    bpy.context.evaluated_depsgraph_get()
    todo = [c for c in pending() if sculpture.is_sculpture(c) and sculpture.settings(c).live]
    state.pending.clear()
    for coll in [c for c in todo if sculpture.connector_in_edit_mode(c)]:
        todo.remove(coll)  # changed before Edit Mode began: built when it ends
        state.built.pop(coll.session_uid, None)
    state.building = True
    try:
        for coll in todo:
            _build(coll)
    finally:
        state.building = False
    _redraw()
    return todo


def _redraw():
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


def _build(collection):
    prefs = sculpture.preferences()
    try:
        build.build(collection, max_faces=prefs.live_face_limit if prefs else None,
                    levels=sculpture.settings(collection).live_levels, defer_checks=True)
    except build.BuildError:
        remember(collection)  # build() has put the message in last_error, kept the result
    except Exception as err:  # a timer must not raise into Blender's event loop
        sculpture.settings(collection).last_error = f"{type(err).__name__}: {err}"
        remember(collection)


def _worker(name):
    if name not in _workers:
        _workers[name] = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix=name)
    return _workers[name]


def _run_proof(slow):
    """On a worker thread: no bpy here."""
    if before_check is not None:
        before_check()
    return slow.run()


def _ask_referee(question):
    """On a worker thread, waiting on the helper process: no bpy here."""
    return question.answer(referee.ask)


def _start_checks(collection, outcome):
    """Run what the build ``outcome`` left (``build.on_deferred``)."""
    result = outcome.deferred
    proof = None if result.pending is None else \
        _worker("manifold-checks").submit(_run_proof, result.pending)
    state.checks[collection.session_uid] = Check(
        proof, _worker("manifold-referee").submit(_ask_referee, result.question), outcome)
    if not bpy.app.background and not bpy.app.timers.is_registered(poll_checks):
        bpy.app.timers.register(poll_checks, first_interval=POLL)


def drop_checks(collection):
    """Forget the sculpture's pending check (a newer build replaced its result)."""
    check = state.checks.pop(collection.session_uid, None)
    if check is not None:
        for future in check.futures:
            future.cancel()  # if it has not started; a running one is ignored


def checking(collection):
    """Whether the sculpture's result still waits for its slow checks."""
    return collection.session_uid in state.checks


def _failed(err):
    return f"the print checks failed to run: {type(err).__name__}: {err}"


def _verdict(future):
    try:
        return future.result()
    except Exception as err:  # a failed check says so, and the result is not printable
        return Verdict([_failed(err)], [], {"count": None, "pairs": []}, np.zeros(0, np.int64))


def _status(future):
    try:
        return future.result()
    except Exception as err:  # manifold3d's verdict is then missing: nothing leaves
        return _failed(err)


def _write_verdicts(uid, check):
    """Write what of the check has finished; it is done when all of it has."""
    if state.checks.get(uid) is not check:
        return  # a newer build's check counts now
    coll = next((c for c in bpy.data.collections if c.session_uid == uid), None)
    if coll is None or not sculpture.is_sculpture(coll):
        del state.checks[uid]
        return
    proof = check.proof
    if proof is not None and proof.done():
        check.proof = None
        build.finish_checks(coll, check.outcome, verdict=_verdict(proof))
    if check.proof is None and check.referee.done():
        # our proof's verdict first: manifold3d's is judged against all of it
        del state.checks[uid]
        build.finish_checks(coll, check.outcome, status=_status(check.referee))


def poll_checks():
    """Write the verdict of every finished check; the timer's callback (while
    checks run, it comes back every ``POLL`` seconds)."""
    done = [(uid, c) for uid, c in state.checks.items() if any(f.done() for f in c.futures)]
    for uid, check in done:
        _write_verdicts(uid, check)
    if done:
        _redraw()
    return POLL if state.checks else None


def wait_for_checks(collection):
    """Wait for the sculpture's pending check and write its verdict."""
    check = state.checks.get(collection.session_uid)
    if check is not None:
        concurrent.futures.wait(check.futures)
        _write_verdicts(collection.session_uid, check)


def on_settings_change():
    """A sculpture's settings changed (the message bus does not say whose)."""
    sculptures = {c.name for c in bpy.data.collections if sculpture.is_sculpture(c)}
    schedule(dirty_sculptures(set(), sculptures))


@persistent
def subscribe(*_):
    """Subscribe to the settings; loading a file drops every subscription."""
    for name in WATCHED:
        bpy.msgbus.subscribe_rna(key=(sculpture.SculptureSettings, name), owner=_OWNER,
                                 args=(), notify=on_settings_change)


@persistent
def on_depsgraph_update(scene, depsgraph):
    if state.building:
        return
    objects, collections = set(), set()
    for update in depsgraph.updates:
        if isinstance(update.id, bpy.types.Object):
            # a bare shading update comes with selection and collection changes
            if update.is_updated_geometry or update.is_updated_transform:
                objects.add(update.id.name)
        elif isinstance(update.id, bpy.types.Collection):
            collections.add(update.id.name)
    schedule(dirty_sculptures(objects, collections))


@persistent
def on_load(*_):
    """Forget the file before (its notes and checks, its build plans). A loaded
    sculpture changed since its last build when what it is now is not what its result
    was built from (the notes of the session it was saved in are gone); an unbuilt one
    has nothing to be out of date."""
    build.forget_plans()
    state.reset()
    for coll in bpy.data.collections:
        if sculpture.is_sculpture(coll) and sculpture.settings(coll).last_report \
                and out_of_date(coll):
            state.changed.add(coll.session_uid)


HANDLERS = ((bpy.app.handlers.depsgraph_update_post, on_depsgraph_update),
            (bpy.app.handlers.load_post, subscribe),
            (bpy.app.handlers.load_post, on_load))


def register():
    for handlers, fn in HANDLERS:
        handlers.append(fn)
    build.on_built.append(remember)
    build.on_built.append(drop_checks)
    build.on_deferred.append(_start_checks)
    subscribe()


def unregister():
    build.on_built.remove(remember)
    build.on_built.remove(drop_checks)
    build.on_deferred.remove(_start_checks)
    bpy.msgbus.clear_by_owner(_OWNER)
    for handlers, fn in HANDLERS:
        if fn in handlers:
            handlers.remove(fn)
    for timer in (_tick, poll_checks):
        if bpy.app.timers.is_registered(timer):
            bpy.app.timers.unregister(timer)
    state.reset()
    for worker in _workers.values():
        # a running check reads arrays or waits on the helper: let it end
        # before the module goes, then end the helper
        worker.shutdown(wait=True, cancel_futures=True)
    _workers.clear()
    referee.close()
    build.forget_plans()
