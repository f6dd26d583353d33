"""Sculpture operators: new sculpture, build, connecting tools, problem
selection. Each is a thin wrapper over ``sculpture`` and ``connect``."""


import bmesh
import bpy
import numpy as np

from ..services import connect
from ..model import features, rim_curve, sculpture, sweep_curve
from ..bl import units
from ..assembly.combine import Anchors, with_faces
from ..assembly.preview import compare
from .modes import in_object_mode, to_object_mode
from ..services import build

NO_SCULPTURE = "Select an object of a sculpture, or make one with New Sculpture"


def active_sculpture(context):
    """The sculpture of the active object, else the active collection if it is one."""
    coll = sculpture.of_object(context.active_object)
    if coll is None and sculpture.is_sculpture(context.collection):
        coll = context.collection
    return coll


def refuse(cls, reason):
    """False, with the reason Blender shows on the disabled button."""
    cls.poll_message_set(reason)
    return False


class SculptureOperator:
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return active_sculpture(context) is not None or refuse(cls, NO_SCULPTURE)


def preview_property():
    """Where an operator keeps its topology preview for its redo panel."""
    return bpy.props.StringProperty(options={"HIDDEN", "SKIP_SAVE"})


def draw_with_preview(op, names):
    """The redo panel: the operator's properties ``names``, then what it does
    to the topology, before → after."""
    layout = op.layout
    layout.use_property_split = True
    for name in names:
        layout.prop(op, name)
    if op.topology:
        box = layout.box()
        for i, line in enumerate(op.topology.split("\n")):
            box.label(text=line, icon="MOD_SUBSURF" if i == 0 else "BLANK1")


class Previewing:
    """An operator whose redo panel says what it does to the topology."""

    def foresee(self, preview, *args):
        """Run ``preview(*args)`` (a ``preview.Change``) before the change is
        made and keep it for the redo panel; returns it as a report's end. A
        sculpture that cannot be classified as it is gets no preview (the
        build will say why), and the operator goes on."""
        try:
            change = preview(*args)
        except ValueError as err:
            self.topology = f"No topology preview: {err}"
            return ""
        self.topology = change.line().replace(": ", "\n", 1)
        if change.after is None:
            self.report({"WARNING"}, f"The result {change.words()[0]}")
        return f": {change.line()}"


def with_preview(description, change):
    """A tooltip: the operator's description, then what it would do now."""
    return f"{description}.\nNow: {change.line()}"


def move_into(obj, collection):
    """Move a feature (and a rim's or sweep's curve with it) into ``collection`` only."""
    for item in (obj, rim_curve.curve_object(obj), sweep_curve.curve_object(obj)):
        if item is None:
            continue
        for old in list(item.users_collection):
            old.objects.unlink(item)
        collection.objects.link(item)


class OBJECT_OT_manifold_sculpture_new(bpy.types.Operator):
    bl_idname = "object.manifold_sculpture_new"
    bl_label = "New Sculpture"
    bl_description = ("Make a sculpture: a collection for features, a connecting mesh and "
                      "the printable result; selected features move into it")
    bl_options = {"REGISTER", "UNDO"}

    name: bpy.props.StringProperty(name="Name", default="Sculpture",
                                   description="Name of the new sculpture collection")

    def execute(self, context):
        to_object_mode(context)
        coll = sculpture.new(self.name, context.scene.collection)
        kept = []
        for obj in context.selected_objects:
            if features.kind_of(obj) is None:
                continue
            other = sculpture.of_object(obj)
            if other is None:
                move_into(obj, coll)
            else:
                kept.append(f"{obj.name} (in {other.name})")
        layer = context.view_layer.layer_collection.children.get(coll.name)
        if layer is not None:
            context.view_layer.active_layer_collection = layer
        if kept:
            self.report({"WARNING"}, f"Left {', '.join(kept)} where they are, as their "
                                     f"sculptures use them: move one with M to take it")
        return {"FINISHED"}


def build_with_progress(context, coll):
    """``build.build`` with progress in the status bar; raises BuildError."""
    wm = context.window_manager
    wm.progress_begin(0, 100)
    try:
        outcome = build.build(coll, context.evaluated_depsgraph_get(),
                                  progress=lambda stage, f: wm.progress_update(int(100 * f)))
    finally:
        wm.progress_end()
    return outcome


class OBJECT_OT_manifold_build(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_build"
    bl_label = "Build Printable Solid"
    bl_description = ("Subdivide and thicken the sculpture into a watertight solid in its "
                      "result object (the connector's free vertices follow the features, as a "
                      "rubber sheet; a deleted connector is made again from its kept mesh)")

    def execute(self, context):
        coll = active_sculpture(context)
        if sculpture.missing_connector(coll):
            _, done = sculpture.ensure_connector(coll)
            self.report({"INFO"}, f"{done[0].upper()}{done[1:]}")
        try:
            with in_object_mode(context):  # the connector's edits reach its mesh
                outcome = build_with_progress(context, coll)
        except build.BuildError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        solid = outcome.report.solid
        if outcome.report.printable:
            k = sculpture.settings(coll).mm_per_unit
            self.report({"INFO"}, f"Built {coll.name} in {1e3 * outcome.seconds:.0f} ms: "
                                  f"{solid.faces:,} faces, "
                                  f"{units.print_size(solid.bbox, k)}, "
                                  f"{units.print_volume(solid.volume, k)}")
        else:
            self.report({"WARNING"}, f"Built {coll.name}, but print checks failed: "
                                     + "; ".join(solid.problems if solid else ())
                                     + where_problem(coll))
        return {"FINISHED"}


def where_problem(coll):
    """Where Select Problem points on the artist's objects, as a sentence's end."""
    problem = sculpture.problem_of(coll)
    return f" (Select Problem shows it on {problem.object})" if selectable(problem) else ""


def selectable(problem):
    """Whether Select Problem has something to select: a problem at an object still in
    the scene."""
    return (problem is not None and problem.object is not None
            and problem.object in bpy.context.view_layer.objects)


# Blender keeps only pointers to dynamic enum strings: they must outlive the call
_PORT_ITEMS = {None: [("NONE", "(no ports)", "")]}


def _port_items(obj):
    kind = features.kind_of(obj)
    key = kind.name if kind is not None else None
    if key not in _PORT_ITEMS:
        _PORT_ITEMS[key] = [(p.name, p.name.replace("_", " ").title(),
                             f"Port {i + 1} of {kind.label}") for i, p in enumerate(kind.ports)]
    return _PORT_ITEMS[key]


def _bridge_pair(context):
    """(first, second) feature: the other selected feature and the active one,
    or the active one twice to bridge a feature to itself."""
    active = context.active_object
    others = [o for o in context.selected_objects
              if o is not active and features.kind_of(o) is not None]
    return (others[0] if others else active), active


def _bridge_sculpture(context):
    """The sculpture a bridge goes into: the active feature's, else the other's."""
    first, second = _bridge_pair(context)
    return sculpture.of_object(second) or sculpture.of_object(first) or active_sculpture(context)


def _bridge_arcs(props):
    return dict(arc_a=(props.start_a, props.count_a), arc_b=(props.start_b, props.count_b)) \
        if props.use_arcs else {}


def _bridge_addition(props, first, second, coll):
    """The faces a bridge with the options ``props`` (the operator's, or a
    button's for its tooltip) adds (``connect.Addition``), not added yet."""
    if props.curved:
        return connect.tube_addition(coll, first, props.port_a, second, props.port_b,
                                     rows=props.rows if props.rows > 1 else None)
    return connect.band_addition(coll, first, props.port_a, second, props.port_b,
                                 twist=props.twist, reverse=props.reverse, rows=props.rows,
                                 **_bridge_arcs(props))


class OBJECT_OT_manifold_bridge(SculptureOperator, Previewing, bpy.types.Operator):
    bl_idname = "object.manifold_bridge"
    bl_label = "Bridge Ports"
    bl_description = ("Join a port of the selected feature to a port of the active one with "
                      "a band of faces anchored at both ends; reverse it for a Möbius twist")

    port_a: bpy.props.EnumProperty(name="From Port",
                                   description="Port of the selected feature the band starts at",
                                   items=lambda self, c: _port_items(_bridge_pair(c)[0]))
    port_b: bpy.props.EnumProperty(name="To Port",
                                   description="Port of the active feature the band ends at",
                                   items=lambda self, c: _port_items(_bridge_pair(c)[1]))
    twist: bpy.props.IntProperty(name="Twist Offset", default=0,
                                 description="Shift where the second loop starts")
    reverse: bpy.props.BoolProperty(name="Reverse", default=False,
                                    description="Walk the second loop the other way round")
    rows: bpy.props.IntProperty(name="Rows", default=1, min=1, max=64,
                                description="Quad rows across the band (more than one needs "
                                            "loops of equal length; a half twist needs 2+)")
    curved: bpy.props.BoolProperty(
        name="Curved Tube", default=False,
        description="Curve out of each port along its way out of the feature, for ports "
                    "that do not face each other (loops of equal length; rows 1 = automatic)")
    use_arcs: bpy.props.BoolProperty(name="Partial Arcs", default=False,
                                     description="Bridge only part of each loop")
    start_a: bpy.props.IntProperty(name="From Start", default=0, min=0,
                                   description="Port vertex the arc on the first loop starts at")
    count_a: bpy.props.IntProperty(name="From Count", default=4, min=2,
                                   description="Port vertices in the arc on the first loop")
    start_b: bpy.props.IntProperty(name="To Start", default=0, min=0,
                                   description="Port vertex the arc on the second loop starts at")
    count_b: bpy.props.IntProperty(name="To Count", default=4, min=2,
                                   description="Port vertices in the arc on the second loop")
    move_in: bpy.props.BoolProperty(
        name="Move Features In", default=False,
        description="Move a feature that is in no sculpture into this one, to bridge it")
    topology: preview_property()

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            return refuse(cls, "Bridge Ports works in Object Mode: press Tab to leave Edit Mode")
        if features.kind_of(context.active_object) is None:
            return refuse(cls, "Make a feature active (and select a second one to bridge "
                               "two features)")
        return _bridge_sculpture(context) is not None or refuse(cls, NO_SCULPTURE)

    def execute(self, context):
        first, second = _bridge_pair(context)
        coll = _bridge_sculpture(context)
        outside = [o for o in dict.fromkeys((first, second)) if sculpture.of_object(o) is not coll]
        for obj in outside:
            other = sculpture.of_object(obj)
            if other is not None:
                self.report({"ERROR"}, f"{obj.name} belongs to {other.name}, not {coll.name}: "
                                       f"bridge features of one sculpture")
                return {"CANCELLED"}
            if not self.move_in:
                self.report({"ERROR"}, f"{obj.name} is in no sculpture: tick Move Features In "
                                       f"to move it into {coll.name}")
                return {"CANCELLED"}
        _, remade = sculpture.ensure_connector(coll)
        try:
            connect.check_bridge(coll, first, self.port_a, second, self.port_b,
                                 **({} if self.curved else _bridge_arcs(self)))
            for obj in outside:
                move_into(obj, coll)
            addition = _bridge_addition(self, first, second, coll)
        except ValueError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        said = self.foresee(connect.preview_addition, coll, addition)
        new = connect.add(coll, addition)
        self.report({"INFO"}, f"Added {len(new)} connector vertices"
                              + (f" ({remade})" if remade else "") + said)
        return {"FINISHED"}

    @classmethod
    def description(cls, context, properties):
        """The tooltip: what bridging the ports as ``properties`` say does now."""
        first, second = _bridge_pair(context)
        coll = _bridge_sculpture(context)
        if coll is None or first is None or any(sculpture.of_object(o) is not coll
                                                for o in (first, second)):
            return cls.bl_description
        try:
            return with_preview(cls.bl_description, connect.preview_addition(
                coll, _bridge_addition(properties, first, second, coll)))
        except ValueError:
            return cls.bl_description

    def draw(self, context):
        names = ["port_a", "port_b", "curved", "rows"]
        if not self.curved:
            names += ["twist", "reverse", "use_arcs"]
            if self.use_arcs:
                names += ["start_a", "count_a", "start_b", "count_b"]
        draw_with_preview(self, names + ["move_in"])


def _connector_edit(cls, context):
    """Whether the connector is in Edit Mode (else says why not)."""
    obj = context.edit_object
    if obj is None or not sculpture.is_connector(obj):
        return refuse(cls, "Edit the sculpture's connector: select it and press Tab")
    return True


class OBJECT_OT_manifold_anchor(SculptureOperator, Previewing, bpy.types.Operator):
    bl_idname = "object.manifold_anchor_selected"
    bl_label = "Anchor to Features"
    bl_description = ("Attach the selected connector vertices to the nearest feature port "
                      "vertices, so they follow the features")

    max_distance: bpy.props.FloatProperty(
        name="Max Distance", default=0.1, min=0.0, subtype="DISTANCE",
        description="Anchor a vertex only to a port vertex at most this far away")
    topology: preview_property()

    @classmethod
    def poll(cls, context):
        return super().poll(context) and _connector_edit(cls, context)

    def execute(self, context):
        obj = context.edit_object
        bpy.ops.object.mode_set(mode="OBJECT")  # the selection reaches the mesh data
        picked = [v.index for v in obj.data.vertices if v.select]
        count, said = anchor_and_edit(self, context, picked, self.max_distance)
        self.report({"INFO"}, f"Anchored {count} of {len(picked)} vertices"
                              + _too_far(context, count, len(picked), self.max_distance,
                                         "raise Max Distance") + said)
        return {"FINISHED"}

    @classmethod
    def description(cls, context, properties):
        return edit_tooltip(cls, context, properties.max_distance, facet=False)

    def draw(self, context):
        draw_with_preview(self, ["max_distance"])


def anchor_and_edit(op, context, picked, distance, new_faces=0):
    """Anchor the picked connector vertices (in Object Mode), saying first
    what that and the connector's last ``new_faces`` faces (just made) do
    to the topology, then back to Edit Mode. Returns (how many, the
    report's end)."""
    coll = active_sculpture(context)
    sheet = sculpture.connector_sheet(coll)
    if sheet is None:  # no vertices to anchor
        bpy.ops.object.mode_set(mode="EDIT")
        return 0, ""
    chosen, anchors = connect.nearest_anchors(coll, sheet, picked, distance)
    said = op.foresee(connect.preview, coll, connect.anchored(sheet, chosen, anchors),
                      connect.without_last_faces(sheet, new_faces))
    connect.write_anchors(coll, chosen, anchors)
    bpy.ops.object.mode_set(mode="EDIT")
    return len(chosen), said


def edit_tooltip(cls, context, distance, facet):
    """A tooltip for Anchor to Features (``facet`` False) or Make Facet: what
    anchoring the selected connector vertices within ``distance`` (after a
    facet through them in the order picked) does now, read from the edit mesh."""
    obj, coll = context.edit_object, active_sculpture(context)
    if coll is None or obj is None or not sculpture.is_connector(obj):
        return cls.bl_description
    bm = bmesh.from_edit_mesh(obj.data)
    sheet = connect.bmesh_sheet(bm, obj.matrix_world)
    if facet:
        picked = [v.index for v in bm.select_history if isinstance(v, bmesh.types.BMVert)]
        if len(picked) < 3:
            return cls.bl_description
        changed = with_faces(sheet, np.zeros((0, 3)), [picked], Anchors.free(0))
    else:
        picked, changed = [v.index for v in bm.verts if v.select], sheet
    try:
        chosen, anchors = connect.nearest_anchors(coll, sheet, picked, distance)
        return with_preview(cls.bl_description, connect.preview(
            coll, connect.anchored(changed, chosen, anchors), sheet))
    except ValueError:
        return cls.bl_description


def _too_far(context, count, picked, distance, fix):
    """Why some picked vertices were not anchored, as a sentence's end."""
    if count == picked:
        return ""
    return (f": the others are farther than {units.length(context.scene, distance)} from "
            f"every feature port vertex ({fix})")


class OBJECT_OT_manifold_facet(SculptureOperator, Previewing, bpy.types.Operator):
    bl_idname = "object.manifold_make_facet"
    bl_label = "Make Facet"
    bl_description = ("Make one face through the selected connector vertices in the order "
                      "they were picked, anchoring those that sit on feature port vertices "
                      "(snap them there first)")

    snap_distance: bpy.props.FloatProperty(
        name="Anchor Within", default=1e-4, min=0.0, subtype="DISTANCE",
        description="Anchor a corner to a port vertex at most this far away (snapped onto it)")
    topology: preview_property()

    @classmethod
    def poll(cls, context):
        return super().poll(context) and _connector_edit(cls, context)

    def execute(self, context):
        obj = context.edit_object
        bm = bmesh.from_edit_mesh(obj.data)
        order = [e for e in bm.select_history if isinstance(e, bmesh.types.BMVert)]
        if len(order) < 3:
            self.report({"ERROR"}, f"Pick at least 3 vertices of {obj.name}, in order around "
                                   f"the facet")
            return {"CANCELLED"}
        try:
            bm.faces.new(order)
        except ValueError as err:
            self.report({"ERROR"}, f"Cannot make that facet in {obj.name}: {err}")
            return {"CANCELLED"}
        bm.verts.index_update()  # vertices made in this edit have no index yet
        picked = [v.index for v in order]
        bmesh.update_edit_mesh(obj.data)
        bpy.ops.object.mode_set(mode="OBJECT")  # the new face reaches the mesh data
        count, said = anchor_and_edit(self, context, picked, self.snap_distance, new_faces=1)
        self.report({"INFO"}, f"Facet with {len(picked)} corners, {count} anchored"
                              + _too_far(context, count, len(picked), self.snap_distance,
                                         "snap them onto the ports, or raise Anchor Within")
                              + said)
        return {"FINISHED"}

    @classmethod
    def description(cls, context, properties):
        return edit_tooltip(cls, context, properties.snap_distance, facet=True)

    def draw(self, context):
        draw_with_preview(self, ["snap_distance"])


class OBJECT_OT_manifold_select_problem(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_select_problem"
    bl_label = "Select Problem"
    bl_description = "Select the vertices or faces the last build complained about"

    @classmethod
    def poll(cls, context):
        coll = active_sculpture(context)
        if coll is None:
            return refuse(cls, NO_SCULPTURE)
        problem = sculpture.problem_of(coll)
        if problem is None or problem.object is None:
            return refuse(cls, "The last build found nothing to select")
        return selectable(problem) or refuse(
            cls, f"{problem.object} is no longer in the scene: build again to find the problem")

    def execute(self, context):
        problem = sculpture.problem_of(active_sculpture(context))
        obj = context.view_layer.objects[problem.object]
        to_object_mode(context)
        sculpture.select_elements(obj, problem.element, problem.indices)
        for other in context.selected_objects:
            other.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        if features.kind_of(obj) is None:
            bpy.ops.object.mode_set(mode="EDIT")
        return {"FINISHED"}


class OBJECT_OT_manifold_count_coinciding(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_count_coinciding"
    bl_label = "Count Coinciding Borders"
    bl_description = ("Report how many feature border vertices lie on top of each other, "
                      "which Merge Coinciding Borders welds into one surface")
    bl_options = {"REGISTER"}

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):  # the connector's edits reach its mesh
                apart, merged, change = coinciding(coll, context.evaluated_depsgraph_get())
        except ValueError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{apart - merged} border vertices of {coll.name} coincide"
                              + ("" if sculpture.settings(coll).weld_features else
                                 ": tick Merge Coinciding Borders to weld them")
                              + f" (merged: {change.line()})")
        return {"FINISHED"}

    @classmethod
    def description(cls, context, properties):
        """The tooltip: what merging the coinciding borders does now."""
        coll = active_sculpture(context)
        if coll is None or sculpture.connector_in_edit_mode(coll):
            return cls.bl_description
        try:
            change = coinciding(coll, context.evaluated_depsgraph_get())[2]
        except ValueError:
            return cls.bl_description
        return f"{cls.bl_description}.\nMerging them: {change.line()}"


def coinciding(coll, depsgraph):
    """(Vertices apart, vertices merged, ``preview.Change`` from apart to
    merged) of the sculpture's control mesh with Merge Coinciding Borders
    off and on. Raises ``MeshError`` (a ValueError) where it cannot be
    gathered or classified."""
    apart, merged = (build.gather(coll, depsgraph, weld=weld).mesh for weld in (False, True))
    return apart.n_vertices, merged.n_vertices, compare(apart, merged)


classes = (OBJECT_OT_manifold_sculpture_new, OBJECT_OT_manifold_count_coinciding, OBJECT_OT_manifold_build,
           OBJECT_OT_manifold_bridge, OBJECT_OT_manifold_anchor, OBJECT_OT_manifold_facet,
           OBJECT_OT_manifold_select_problem)
