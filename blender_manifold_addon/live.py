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
"""

import time

import bpy
from bpy.app.handlers import persistent

from . import sculpture

#: seconds after the last change before the rebuild starts
DEBOUNCE = 0.15

#: every settings property whose change may call for a rebuild
WATCHED = (*sculpture.BUILD_SETTINGS, "live", "connector")
_OWNER = object()  # of the message bus subscriptions, to drop them all at once

# keyed by Collection.session_uid, which survives renames within a session
_pending = set()
_built = {}
_changed = set()  # changed since their last build
_last_change = 0.0
_building = False


def enabled():
    """The add-on preference that switches live rebuild on and off everywhere."""
    prefs = sculpture.preferences()
    return prefs is not None and prefs.live_rebuild


def inputs(collection):
    """What a build reads of a sculpture besides its features' geometry and
    placement, as one comparable value."""
    s = sculpture.settings(collection)
    return (tuple(getattr(s, name) for name in sculpture.BUILD_SETTINGS),
            tuple(sorted(o.name for o in sculpture.feature_objects(collection))),
            sculpture.connector_digest(sculpture.connector_of(collection)))


def remember(collection):
    """Note what a build just saw, so its own writes are not taken for changes
    and changes it already took in are not built again. Every successful build
    calls it (``sculpture.on_built``), a failed live one too."""
    _built[collection.session_uid] = inputs(collection)
    _pending.discard(collection.session_uid)
    _changed.discard(collection.session_uid)


def changed_since_build(collection):
    """Whether the sculpture changed (in this session) since its last build."""
    return collection.session_uid in _changed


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
        if not feature_names:
            continue  # nothing to build yet: a fresh sculpture must not show an error
        touched = coll.name in collections or (s.connector is not None
                                               and s.connector.name in objects)
        if sculpture.connector_in_edit_mode(coll):
            if touched or feature_names & objects:
                _built.pop(coll.session_uid, None)  # leaving Edit Mode rebuilds it
                _changed.add(coll.session_uid)
            continue
        changed = bool(feature_names & objects) or (
            touched and inputs(coll) != _built.get(coll.session_uid))
        if not changed:
            continue
        _changed.add(coll.session_uid)
        if live_everywhere and s.live:
            out.append(coll)
        else:
            _built.pop(coll.session_uid, None)
    return out


def schedule(collections):
    """Rebuild these sculptures once no change has come for ``DEBOUNCE`` seconds."""
    global _last_change
    if not collections:
        return
    _pending.update(c.session_uid for c in collections)
    _last_change = time.monotonic()
    if not bpy.app.background and not bpy.app.timers.is_registered(_tick):
        bpy.app.timers.register(_tick, first_interval=DEBOUNCE)


def pending():
    """The sculptures waiting for a rebuild."""
    return [c for c in bpy.data.collections if c.session_uid in _pending]


def _tick():
    wait = _last_change + DEBOUNCE - time.monotonic()
    if wait > 1e-3:
        return wait  # a change came since this timer was set: wait for quiet
    rebuild_pending()
    return None


def rebuild_pending():
    """Rebuild every live sculpture waiting for it; returns those built. A failed
    build leaves its message in the sculpture's ``last_error``, never raises."""
    global _building
    # changes not yet evaluated become pending now; none can come during the builds
    bpy.context.evaluated_depsgraph_get()
    todo = [c for c in pending() if sculpture.is_sculpture(c) and sculpture.settings(c).live]
    _pending.clear()
    for coll in [c for c in todo if sculpture.connector_in_edit_mode(c)]:
        todo.remove(coll)  # changed before Edit Mode began: built when it ends
        _built.pop(coll.session_uid, None)
    _building = True
    try:
        for coll in todo:
            _build(coll)
    finally:
        _building = False
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()
    return todo


def _build(collection):
    prefs = sculpture.preferences()
    try:
        sculpture.build(collection, max_faces=prefs.live_face_limit if prefs else None)
    except sculpture.BuildError:
        remember(collection)  # build() has put the message in last_error, kept the result
    except Exception as err:  # a timer must not raise into Blender's event loop
        sculpture.settings(collection).last_error = f"{type(err).__name__}: {err}"
        remember(collection)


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
    if _building:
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
    """Drop the build plans of the file before. A loaded sculpture changed since
    its last build when what it is now is not what its result was built from (the
    notes of the session it was saved in are gone); an unbuilt one has nothing to
    be out of date."""
    sculpture.forget_plans()
    for coll in bpy.data.collections:
        if sculpture.is_sculpture(coll) and sculpture.settings(coll).last_report and (
                sculpture.connector_in_edit_mode(coll)
                or sculpture.fingerprint(coll) != sculpture.settings(coll).built_from):
            _changed.add(coll.session_uid)


HANDLERS = ((bpy.app.handlers.depsgraph_update_post, on_depsgraph_update),
            (bpy.app.handlers.load_post, subscribe),
            (bpy.app.handlers.load_post, on_load))


def register():
    for handlers, fn in HANDLERS:
        handlers.append(fn)
    sculpture.on_built.append(remember)
    subscribe()


def unregister():
    sculpture.on_built.remove(remember)
    bpy.msgbus.clear_by_owner(_OWNER)
    for handlers, fn in HANDLERS:
        if fn in handlers:
            handlers.remove(fn)
    if bpy.app.timers.is_registered(_tick):
        bpy.app.timers.unregister(_tick)
    _pending.clear()
    _built.clear()
    _changed.clear()
