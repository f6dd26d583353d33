"""A random artist's session through the real operators (issue 11): hypothesis
walks add features, new sculpture, bridges (good and bad), Edit Mode on the
connector and on features with vertex moves, anchor, facet, surgery, build, parameter
changes, symmetry, deletions, export, save and reload, and checks after every
step that

- nothing printed a traceback or a handler error (``no_errors_printed``),
- an export without Export Anyway wrote only a current solid that passed its
  checks (rebuilt here with the core, from what the sculpture is now),
- every panel draws, and Print Checks never says printable when the last
  build failed or the sculpture changed since,
- no object is in Edit Mode while the context is in Object Mode.

Objects are picked by name each step: a reload makes every reference stale.
The same 100 sessions every run (derandomized; 25 missed two bugs that other seeds
found at once); ``MANIFOLD_SESSION_EXAMPLES`` sets another count.
"""

import os
import tempfile

import bmesh
import bpy
import numpy as np
import pytest
from hypothesis import HealthCheck, settings, strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, precondition, \
    rule, run_state_machine_as_test

from test_sculpture import load
from test_ui_live_export import draw, texts
from addon_state import building

SYMMETRIES = ["NONE", "CYCLIC", "MIRROR", "DIHEDRAL"]
PARAMS = {"top_radius": (-1.0, 3.0), "bottom_radius": (0.0, 2.0), "height": (0.5, 3.0),
          "segments": (2, 200), "rings": (0, 3)}

#: the connector's surgery in Edit Mode, on the faces a step selects (one step
#: kind for all, its moves picking which: sessions stay as quick)
SURGERY = ["manifold_add_handle", "manifold_split_tunnel", "manifold_punch_hole",
           "manifold_grow_funnel", "manifold_grow_bulb"]


def run(operator, **options):
    """The operator's result; a refusal (poll or an error report) is CANCELLED.
    Then the depsgraph is evaluated and its handlers run, as Blender's event loop
    does after every operator and before the panels redraw."""
    try:
        return operator(**options)
    except RuntimeError:
        return {"CANCELLED"}
    finally:
        bpy.context.view_layer.update()


class Session(RuleBasedStateMachine):
    """One artist's session; ``printed`` and ``folder`` are set by the test."""

    printed = folder = None

    def __init__(self):
        super().__init__()
        self.printed.forget()  # what an earlier (failed) session printed is its own
        bpy.ops.wm.read_homefile(use_empty=True)
        self.sculpture, self.ui, self.features = load("model.sculpture"), load("ui.panels"), load("model.features")
        self.live = load("services.live")
        prefs = bpy.context.preferences.addons[load("names").PACKAGE].preferences
        prefs.subdivision_levels = 1
        self.exports, self.here = 0, tempfile.mkdtemp(dir=self.folder)  # a folder per session

    # ------------------------------------------------------------ what there is

    def objects(self, test):
        return sorted((o for o in bpy.context.view_layer.objects if test(o)), key=lambda o: o.name)

    def feature_list(self):
        return self.objects(lambda o: self.features.kind_of(o) is not None)

    def sculptures(self):
        return sorted((c for c in bpy.data.collections if self.sculpture.is_sculpture(c)),
                      key=lambda c: c.name)

    def pick(self, items, index):
        return items[index % len(items)] if items else None

    def select(self, active, *others):
        bpy.context.view_layer.update()
        for obj in bpy.context.view_layer.objects:
            obj.select_set(obj == active or obj in others)
        bpy.context.view_layer.objects.active = active

    def object_mode(self):
        if bpy.context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")

    # ------------------------------------------------------------ rules

    @initialize()
    def a_built_tube(self):
        """Most sessions start as the walkthrough does: two funnels, a sculpture,
        a band between them, a build."""
        for z in (0.0, 2.5):
            bpy.context.scene.cursor.location = (0.0, 0.0, z)
            assert run(bpy.ops.object.manifold_add_funnel, segments=12, rings=2) == {"FINISHED"}
        low, high = self.feature_list()
        self.features.set_params(high, {"bottom_radius": 1.5, "top_radius": 0.6})
        self.select(high, low)
        assert run(bpy.ops.object.manifold_sculpture_new) == {"FINISHED"}
        self.sculpture.settings(self.sculptures()[0]).mm_per_unit = 20.0
        assert run(bpy.ops.object.manifold_bridge, port_a="top", port_b="bottom") == {"FINISHED"}
        assert run(bpy.ops.object.manifold_build) == {"FINISHED"}

    @rule(z=st.floats(-3.0, 3.0), segments=st.sampled_from([6, 8]))
    def add_feature(self, z, segments):
        bpy.context.scene.cursor.location = (0.0, 0.0, z)
        assert run(bpy.ops.object.manifold_add_funnel, segments=segments, rings=1) == \
            {"FINISHED"}

    @rule(picks=st.lists(st.integers(0, 50), max_size=3))
    def new_sculpture(self, picks):
        chosen = [self.pick(self.feature_list(), i) for i in picks]
        chosen = [o for o in chosen if o is not None]
        self.object_mode()
        if chosen:
            self.select(chosen[0], *chosen[1:])
        assert run(bpy.ops.object.manifold_sculpture_new) == {"FINISHED"}

    @rule(a=st.integers(0, 50), b=st.integers(0, 50), port_a=st.sampled_from(["top", "bottom"]),
          port_b=st.sampled_from(["top", "bottom"]), move_in=st.booleans(),
          arcs=st.none() | st.tuples(st.integers(0, 9), st.integers(2, 10)))
    def bridge(self, a, b, port_a, port_b, move_in, arcs):
        feats = self.feature_list()
        if not feats:
            return
        self.object_mode()
        first, second = self.pick(feats, a), self.pick(feats, b)
        self.select(second, first)
        options = dict(port_a=port_a, port_b=port_b, move_in=move_in)
        if arcs:
            options.update(use_arcs=True, start_a=arcs[0], count_a=arcs[1], start_b=arcs[0],
                           count_b=arcs[1])
        run(bpy.ops.object.manifold_bridge, **options)

    @rule(which=st.integers(0, 50), moves=st.lists(st.tuples(st.integers(0, 200),
                                                                st.floats(-0.2, 0.2)), max_size=3),
          then=st.sampled_from(["stay", "leave", "anchor", "facet", "cut"]))
    def edit_connector(self, which, moves, then):
        coll = self.pick(self.sculptures(), which)
        conn = coll and self.sculpture.settings(coll).connector
        if conn is None or conn.name not in bpy.context.view_layer.objects:
            return
        self.object_mode()
        self.select(conn)
        bpy.ops.object.mode_set(mode="EDIT")
        bm = bmesh.from_edit_mesh(conn.data)
        bm.verts.ensure_lookup_table()
        for index, dz in moves:
            if len(bm.verts):
                bm.verts[index % len(bm.verts)].co.z += dz
        if then == "facet":
            for vert in list(bm.verts)[-3:]:
                vert.select = True
                bm.select_history.add(vert)
        if then == "cut" and len(bm.faces):
            bm.faces.ensure_lookup_table()
            for index, _ in moves[:2]:
                bm.faces[index % len(bm.faces)].select_set(True)
        bmesh.update_edit_mesh(conn.data)
        bpy.context.view_layer.update()
        if then == "anchor":
            bpy.ops.mesh.select_all(action="SELECT")
            assert run(bpy.ops.object.manifold_anchor_selected, max_distance=0.05) == \
                {"FINISHED"}
        elif then == "facet":
            run(bpy.ops.object.manifold_make_facet)
        elif then == "cut":
            run(getattr(bpy.ops.object, SURGERY[sum(i for i, _ in moves) % len(SURGERY)]))
        elif then == "leave":
            bpy.ops.object.mode_set(mode="OBJECT")

    @rule(which=st.integers(0, 50))
    def edit_feature(self, which):
        obj = self.pick(self.feature_list(), which)
        if obj is None:
            return
        self.object_mode()
        self.select(obj)
        bpy.ops.object.mode_set(mode="EDIT")
        bm = bmesh.from_edit_mesh(obj.data)
        bm.verts.new((0.0, 0.0, 0.0))  # a feature's own mesh: its geometry is generated
        for vert in bm.verts:
            vert.co.x += 0.1
        bmesh.update_edit_mesh(obj.data)
        bpy.context.view_layer.update()
        bpy.ops.object.mode_set(mode="OBJECT")

    @rule(which=st.integers(0, 50))
    def build(self, which):
        coll = self.pick(self.sculptures(), which)
        if coll is None:
            return
        member = next(iter(self.objects(lambda o: self.sculpture.of_object(o) == coll)), None)
        if member is not None and bpy.context.mode == "OBJECT":
            self.select(member)
        run(bpy.ops.object.manifold_build)

    @rule()
    def live_rebuild(self):
        bpy.context.view_layer.update()
        self.live.on_settings_change()  # what the message bus calls in a window
        self.live.rebuild_pending()  # what the timer calls

    @rule(which=st.integers(0, 50), param=st.sampled_from(sorted(PARAMS)), data=st.data())
    def change_parameter(self, which, param, data):
        obj = self.pick(self.feature_list(), which)
        if obj is None:
            return
        low, high = PARAMS[param]
        value = data.draw(st.integers(low, high) if isinstance(low, int) else st.floats(low, high))
        self.features.set_params(obj, {param: value})  # as the slider does, past its range too
        bpy.context.view_layer.update()

    @rule(which=st.integers(0, 50), group=st.sampled_from(SYMMETRIES), order=st.integers(1, 4))
    def symmetry(self, which, group, order):
        coll = self.pick(self.sculptures(), which)
        if coll is not None:
            s = self.sculpture.settings(coll)
            s.symmetry, s.symmetry_order = group, order
            self.live.on_settings_change()  # what the message bus calls in a window

    @rule(which=st.integers(0, 200))
    def delete(self, which):
        obj = self.pick(self.objects(lambda o: o.type == "MESH"), which)
        if obj is None:
            return
        self.object_mode()
        self.select(obj)
        assert run(bpy.ops.object.delete) == {"FINISHED"}

    @rule(which=st.integers(0, 50), anyway=st.booleans())
    def export(self, which, anyway):
        coll = self.pick(self.sculptures(), which)
        if coll is None:
            return
        member = next(iter(self.objects(lambda o: self.sculpture.of_object(o) == coll)), None)
        if member is None:
            return
        self.object_mode()
        self.select(member)
        self.exports += 1
        path = os.path.join(self.here, f"export-{self.exports}.stl")
        if run(bpy.ops.export_mesh.manifold_stl, filepath=path, anyway=anyway) != {"FINISHED"}:
            assert not os.path.exists(path)
        elif not anyway:
            self.check_the_truth(coll, path)

    @precondition(lambda self: bpy.data.objects)
    @rule()
    def save_and_reload(self):
        self.object_mode()
        path = os.path.join(self.here, "session.blend")
        assert bpy.ops.wm.save_as_mainfile(filepath=path) == {"FINISHED"}
        assert bpy.ops.wm.open_mainfile(filepath=path) == {"FINISHED"}

    # ------------------------------------------------------------ invariants

    def check_the_truth(self, coll, path):
        """The file holds what a build of the sculpture as it is now gives, and
        that passed its checks."""
        s = self.sculpture.settings(coll)
        assembly = building().gather(coll, bpy.context.evaluated_depsgraph_get())
        fresh = load("core.pipeline").build(assembly.mesh, s.levels, s.thickness_mm / s.mm_per_unit,
                                            even=s.even, keep_corners=s.keep_corners)
        assert fresh.report.valid
        written = load("core.io").read_stl(path).vertices
        expected = (fresh.solid.mesh.vertices * s.mm_per_unit).astype(np.float32)
        assert np.array_equal(np.unique(written.astype(np.float32), axis=0),
                              np.unique(expected, axis=0))

    @invariant()
    def nothing_printed_an_error(self):
        assert self.printed.found() == [], self.printed.text

    @invariant()
    def modes_agree(self):
        if bpy.context.mode == "OBJECT":
            assert [o.name for o in bpy.data.objects if o.mode == "EDIT"] == []

    @invariant()
    def every_panel_draws(self):
        for panel in self.ui.classes:
            if not hasattr(panel, "poll") or panel.poll(bpy.context):
                draw(panel)

    @invariant()
    def checks_never_claim_an_unchecked_printable(self):
        for coll in self.sculptures():
            s = self.sculpture.settings(coll)
            report = self.sculpture.report_of(coll)
            if report is None:
                continue
            current = not s.last_error and not self.live.changed_since_build(coll)
            rows = self.ui.check_rows(report, s.mm_per_unit, current=self.ui.build_state(coll) is None)
            if not current or (report.solid is not None and report.solid.pending):
                assert ("Printable", "Yes", "CHECKMARK") not in rows
        member = bpy.context.view_layer.objects.active
        if self.ui.VIEW3D_PT_manifold_checks.poll(bpy.context):
            shown = texts(draw(self.ui.VIEW3D_PT_manifold_checks))
            coll = self.sculpture.of_object(member) or bpy.context.collection
            s = self.sculpture.settings(coll)
            if s.last_error or self.live.changed_since_build(coll):
                assert "Yes" not in shown
            if "Yes" in shown:  # what it calls printable is what was built and checked
                assert bpy.context.mode != "OBJECT" or \
                    building().fingerprint(coll) == s.built_from


def test_a_random_session_never_breaks(empty_scene, no_errors_printed, tmp_path):
    Session.printed, Session.folder = no_errors_printed, str(tmp_path)
    examples = int(os.environ.get("MANIFOLD_SESSION_EXAMPLES", "100"))
    run_state_machine_as_test(Session, settings=settings(
        max_examples=examples, stateful_step_count=40, deadline=None, derandomize=True,
        suppress_health_check=list(HealthCheck), database=None))
