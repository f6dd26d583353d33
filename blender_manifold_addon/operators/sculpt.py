"""Sculpture operators: new sculpture, build, connecting tools, problem
selection. Each is a thin wrapper over ``sculpture`` and ``connect``."""

import json

import bmesh
import bpy

from .. import connect, features, rim_curve, sculpture, units
from ..assembly.combine import AnchorError
from .modes import in_object_mode, to_object_mode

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


def move_into(obj, collection):
    """Move a feature (and a rim's curve with it) into ``collection`` only."""
    for item in (obj, rim_curve.curve_object(obj)):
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
    """``sculpture.build`` with progress in the status bar; raises BuildError."""
    wm = context.window_manager
    wm.progress_begin(0, 100)
    try:
        outcome = sculpture.build(coll, context.evaluated_depsgraph_get(),
                                  progress=lambda stage, f: wm.progress_update(int(100 * f)))
    finally:
        wm.progress_end()
    return outcome


class OBJECT_OT_manifold_build(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_build"
    bl_label = "Build Printable Solid"
    bl_description = ("Subdivide and thicken the sculpture into a watertight solid in its "
                      "result object (the artist's objects are not changed)")

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):  # the connector's edits reach its mesh
                outcome = build_with_progress(context, coll)
        except sculpture.BuildError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        solid = outcome.report.get("solid", {})
        if solid.get("valid"):
            k = sculpture.settings(coll).mm_per_unit
            self.report({"INFO"}, f"Built {coll.name} in {1e3 * outcome.seconds:.0f} ms: "
                                  f"{solid['faces']:,} faces, "
                                  f"{units.print_size(solid['bbox'], k)}, "
                                  f"{units.print_volume(solid['volume'], k)}")
        else:
            self.report({"WARNING"}, f"Built {coll.name}, but print checks failed: "
                                     + "; ".join(solid.get("problems", []))
                                     + where_problem(coll))
        return {"FINISHED"}


def where_problem(coll):
    """Where Select Problem points on the artist's objects, as a sentence's end."""
    problem = sculpture.settings(coll).last_problem
    return f" (Select Problem shows it on {json.loads(problem)['object']})" if problem else ""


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


class OBJECT_OT_manifold_bridge(SculptureOperator, bpy.types.Operator):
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
        arcs = dict(arc_a=(self.start_a, self.count_a), arc_b=(self.start_b, self.count_b)) \
            if self.use_arcs else {}
        _, remade = sculpture.ensure_connector(coll)
        try:
            connect.check_bridge(coll, first, self.port_a, second, self.port_b,
                                 **({} if self.curved else arcs))
            for obj in outside:
                move_into(obj, coll)
            if self.curved:
                new = connect.add_tube(coll, first, self.port_a, second, self.port_b,
                                       rows=self.rows if self.rows > 1 else None)
            else:
                new = connect.add_band(coll, first, self.port_a, second, self.port_b,
                                       twist=self.twist, reverse=self.reverse, rows=self.rows,
                                       **arcs)
        except ValueError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Added {len(new)} connector vertices"
                              + (f" ({remade})" if remade else ""))
        return {"FINISHED"}


def _connector_edit(cls, context):
    """Whether the connector is in Edit Mode (else says why not)."""
    obj = context.edit_object
    if obj is None or not obj.get(sculpture.CONNECTOR_PROPERTY):
        return refuse(cls, "Edit the sculpture's connector: select it and press Tab")
    return True


class OBJECT_OT_manifold_anchor(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_anchor_selected"
    bl_label = "Anchor to Features"
    bl_description = ("Attach the selected connector vertices to the nearest feature port "
                      "vertices, so they follow the features")

    max_distance: bpy.props.FloatProperty(
        name="Max Distance", default=0.1, min=0.0, subtype="DISTANCE",
        description="Anchor a vertex only to a port vertex at most this far away")

    @classmethod
    def poll(cls, context):
        return super().poll(context) and _connector_edit(cls, context)

    def execute(self, context):
        obj = context.edit_object
        bpy.ops.object.mode_set(mode="OBJECT")  # the selection reaches the mesh data
        picked = [v.index for v in obj.data.vertices if v.select]
        count = _anchor_and_edit(context, picked, self.max_distance)
        self.report({"INFO"}, f"Anchored {count} of {len(picked)} vertices"
                              + _too_far(context, count, len(picked), self.max_distance,
                                         "raise Max Distance"))
        return {"FINISHED"}


def _too_far(context, count, picked, distance, fix):
    """Why some picked vertices were not anchored, as a sentence's end."""
    if count == picked:
        return ""
    return (f": the others are farther than {units.length(context.scene, distance)} from "
            f"every feature port vertex ({fix})")


def _anchor_and_edit(context, picked, distance):
    """Anchor the picked connector vertices (in object mode), then back to Edit Mode."""
    count = connect.anchor_nearest(active_sculpture(context), picked, distance)
    bpy.ops.object.mode_set(mode="EDIT")
    return count


class OBJECT_OT_manifold_facet(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_make_facet"
    bl_label = "Make Facet"
    bl_description = ("Make one face through the selected connector vertices in the order "
                      "they were picked, anchoring those that sit on feature port vertices "
                      "(snap them there first)")

    snap_distance: bpy.props.FloatProperty(
        name="Anchor Within", default=1e-4, min=0.0, subtype="DISTANCE",
        description="Anchor a corner to a port vertex at most this far away (snapped onto it)")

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
        count = _anchor_and_edit(context, picked, self.snap_distance)
        self.report({"INFO"}, f"Facet with {len(picked)} corners, {count} anchored"
                              + _too_far(context, count, len(picked), self.snap_distance,
                                         "snap them onto the ports, or raise Anchor Within"))
        return {"FINISHED"}


class OBJECT_OT_manifold_select_problem(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_select_problem"
    bl_label = "Select Problem"
    bl_description = "Select the vertices or faces the last build complained about"

    @classmethod
    def poll(cls, context):
        coll = active_sculpture(context)
        if coll is None:
            return refuse(cls, NO_SCULPTURE)
        return bool(sculpture.settings(coll).last_problem) or refuse(
            cls, "The last build found nothing to select")

    def execute(self, context):
        problem = json.loads(sculpture.settings(active_sculpture(context)).last_problem)
        obj = bpy.data.objects.get(problem["object"] or "")
        if obj is None or obj.name not in context.view_layer.objects:
            self.report({"WARNING"}, f"{problem['object'] or 'The object at fault'} is no "
                                     f"longer in the scene: build again to find the problem")
            return {"CANCELLED"}
        to_object_mode(context)
        sculpture.select_elements(obj, problem["element"], problem["indices"])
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
                depsgraph = context.evaluated_depsgraph_get()
                apart, merged = (sculpture.gather(coll, depsgraph, weld=weld).mesh.n_vertices
                                 for weld in (False, True))
        except AnchorError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{apart - merged} border vertices of {coll.name} coincide"
                              + ("" if sculpture.settings(coll).weld_features else
                                 ": tick Merge Coinciding Borders to weld them"))
        return {"FINISHED"}


classes = (OBJECT_OT_manifold_sculpture_new, OBJECT_OT_manifold_count_coinciding, OBJECT_OT_manifold_build,
           OBJECT_OT_manifold_bridge, OBJECT_OT_manifold_anchor, OBJECT_OT_manifold_facet,
           OBJECT_OT_manifold_select_problem)
