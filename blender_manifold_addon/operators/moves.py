"""The two-sided → single-sided moves and the topology explorer as
operators (see ``moves``). Each says in its tooltip and its redo panel what
it does to the topology before it does it (b, s, χ, genus before → after,
from the control mesh's faces), refuses with the reason and changes nothing
where it cannot apply, and comes back to the mode it was started in.
"""

import bpy
import numpy as np

from ..services import moves
from ..assembly import explore as explorer
from ..assembly import moves as plans
from .modes import in_object_mode
from .sculpt import SculptureOperator, active_sculpture
from ..services import build

# Blender keeps only pointers to dynamic enum strings: they must outlive the call
_ITEMS = {}
NONE_ITEM = [("NONE", "(none)", "")]


def _kept(key, items):
    return _ITEMS.setdefault(key, items or NONE_ITEM)


def _sculpture(context):
    """The active sculpture, or None (Blender may ask for items without a context)."""
    return active_sculpture(context) if context is not None else None


def _items_of(context, kinds):
    coll = _sculpture(context)
    items = [(str(cid), text, text) for cid, text in moves.connection_labels(coll, kinds)] \
        if coll is not None else []
    return _kept(tuple(items), items)


def _connection_items(self, context):
    return _items_of(context, ("band", "tube"))


def _tube_items(self, context):
    return _items_of(context, ("tube",))


def _said(layout, text):
    """The topology change (or why not), wrapped into lines of the redo panel."""
    col = layout.column(align=True)
    for k in range(0, len(text), 60):
        col.label(text=text[k:k + 60])


class MoveOperator(SculptureOperator):
    """An operator that plans an edit (``plan(scene)``), says its change, applies it."""
    #: the last change said, per operator, for the redo panel (after the edit is made)
    said: bpy.props.StringProperty(options={"HIDDEN", "SKIP_SAVE"})

    def plan(self, scene):
        raise NotImplementedError

    @classmethod
    def description(cls, context, properties):
        coll = active_sculpture(context)
        if coll is None:
            return cls.bl_description
        try:
            _, change = moves.predict(coll, lambda scene: cls.plan(properties, scene))
        except (plans.MoveError, ValueError, KeyError) as err:
            return f"{cls.bl_description}.\n{err}"
        return f"{cls.bl_description}.\n{change.line()}"

    def draw(self, context):
        layout = self.layout
        for name in self.drawn:
            layout.prop(self, name)
        _said(layout, self.said)

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):
                edit, change = moves.predict(coll, self.plan)
                if change.after is None:
                    raise plans.MoveError(change.line())
                moves.apply(coll, edit)
        except (plans.MoveError, ValueError, KeyError) as err:
            self.said = str(err)
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.said = f"{edit.label}: {change.line()}"
        self.report({"INFO"}, self.said)
        return {"FINISHED"}


def _other_side_items(self, context):
    coll = _sculpture(context)
    items = [("NEAREST", "Nearest", "The nearest port on the other side")]
    if coll is not None and self.connection not in ("", "NONE"):
        items += [(p, p.replace("_", " ").title(), f"Port {p}")
                  for p in moves.other_side_ports(coll, int(self.connection), self.end.lower())]
    return _kept(tuple(items), items)


class OBJECT_OT_manifold_flip_end(MoveOperator, bpy.types.Operator):
    bl_idname = "object.manifold_flip_end"
    bl_label = "Flip Connection End"
    bl_description = ("Re-route one end of a band or tube to a port on the other side of its "
                      "feature's sheet (a Dyck disk's up and down stubs), as from Fig. 20a to "
                      "20b; a connection already there takes the freed port")
    drawn = ("connection", "end", "target")

    connection: bpy.props.EnumProperty(name="Connection", items=_connection_items,
                                       description="The recorded band or tube to re-route")
    end: bpy.props.EnumProperty(name="End", items=[("A", "From", "Its first end"),
                                                   ("B", "To", "Its second end")],
                                default="B", description="Which of its ends moves")
    target: bpy.props.EnumProperty(name="To Port", items=_other_side_items,
                                   description="The port on the other side it moves to")

    def plan(self, scene):
        if self.connection in ("", "NONE"):
            raise plans.MoveError("The sculpture has no recorded band or tube: make one with "
                                  "Bridge Ports")
        target = None if self.target in ("", "NEAREST") else self.target
        return plans.flip_end(scene, int(self.connection), self.end.lower(), target)


def _rim_items(self, context):
    coll = _sculpture(context)
    items = [(o.name, o.name, f"Replace {o.name}") for o in moves.rim_features(coll)] \
        if coll is not None else []
    return _kept(tuple(items), items)


class OBJECT_OT_manifold_swap_rim(MoveOperator, bpy.types.Operator):
    bl_idname = "object.manifold_swap_rim"
    bl_label = "Swap Rim for Möbius Rim"
    bl_description = ("Replace a rim by a Möbius rim of its size at its place and hang the "
                      "wall from half of its one edge (section 7, Figs. 16-17): the surface "
                      "becomes single-sided")
    drawn = ("rim", "size", "lift", "stretch", "undulation", "bridge", "rows", "notch_depth",
             "rows_back")

    rim: bpy.props.EnumProperty(name="Rim", items=_rim_items,
                                description="The rim feature to replace")
    size: bpy.props.FloatProperty(name="Size", default=plans.MOEBIUS_SIZE, min=0.1, max=10.0,
                                  description="Half the Möbius rim's length over the rim's "
                                              "radius")
    lift: bpy.props.FloatProperty(name="Lift", default=plans.MOEBIUS_LIFT, min=-5.0, max=5.0,
                                  description="How far above the rim's place the Möbius rim "
                                              "sits, over the rim's radius")
    stretch: bpy.props.FloatProperty(name="Stretch", default=plans.MOEBIUS_STRETCH, min=1.5,
                                     max=4.0, description="Length of the figure-8 over its "
                                                          "width")
    undulation: bpy.props.FloatProperty(name="Undulation", default=plans.MOEBIUS_UNDULATION,
                                        min=0.15, max=1.0,
                                        description="Rise and fall of the figure-8")
    bridge: bpy.props.IntProperty(name="Bridge", default=1, min=1, max=8,
                                  description="Segments of the ribbon on each side of the "
                                              "notch that stay free (the bridge)")
    rows: bpy.props.IntProperty(name="Rows", default=5, min=2, max=32,
                                description="Rows of faces from the wall up to the rim")
    notch_depth: bpy.props.FloatProperty(name="Notch Depth", default=0.1, min=0.0, max=2.0,
                                         description="How far the wall's top dips under the "
                                                     "bridge")
    rows_back: bpy.props.IntProperty(name="Rows Back", default=2, min=0, max=16,
                                     description="Rows of the wall under the rim that go "
                                                 "too, to make room for the new rows")

    def plan(self, scene):
        if self.rim in ("", "NONE"):
            raise plans.MoveError("The sculpture has no rim (Rim, Free Rim, Gabo or Twisted "
                                  "Rim) to replace")
        rim = next(f for f in scene.features if f.name == self.rim)
        radius = rim.params.get("radius")
        shape = plans.RimShape(size=None if radius is None else self.size * radius,
                               stretch=self.stretch, undulation=self.undulation,
                               lift=None if radius is None else self.lift * radius,
                               bridge=self.bridge, rows=self.rows,
                               notch_depth=self.notch_depth, rows_back=self.rows_back)
        return plans.swap_rim(scene, rim.uid, shape)


class OBJECT_OT_manifold_insert_dyck_disk(MoveOperator, bpy.types.Operator):
    bl_idname = "object.manifold_insert_dyck_disk"
    bl_label = "Insert Dyck Disk"
    bl_description = ("Put a Dyck disk into the middle of a tube, the tube split through its "
                      "two stubs: an odd number of disks in a loop is single-sided (section 8)")
    drawn = ("connection", "scale")

    connection: bpy.props.EnumProperty(name="Tube", items=_tube_items,
                                       description="The recorded tube the disk goes into")
    scale: bpy.props.FloatProperty(name="Scale", default=1.0, min=0.1, max=10.0,
                                   description="The new disk's size over that of the disk at "
                                               "the tube's first end")

    def plan(self, scene):
        if self.connection in ("", "NONE"):
            raise plans.MoveError("The sculpture has no recorded tube: make one with Bridge "
                                  "Ports and Curved Tube")
        return plans.insert_dyck_disk(scene, int(self.connection), self.scale)


#: the last sculpture's candidates, by what they were computed from: the enum's items
#: are asked for at every redraw of the dialog
_CANDIDATES = {}


def _candidates(context):
    coll = active_sculpture(context)
    view = moves.view_direction(context)
    key = (coll.name, build.fingerprint(coll), None if view is None else tuple(
        np.round(view, 3)))
    if key not in _CANDIDATES:
        _CANDIDATES.clear()
        _CANDIDATES[key] = plans.single_sided_moves(moves.scene_of(coll), view)
    return _CANDIDATES[key]


def _where(c):
    x, y, z = c.edit.where
    at = f"at ({x:.2f}, {y:.2f}, {z:.2f})"
    return at if c.depth is None else f"{at}, {c.depth:+.2f} behind the middle from the view"


def _candidate_items(self, context):
    if _sculpture(context) is None:
        return NONE_ITEM
    try:
        # the dialog's: those invoke found (in Object Mode), else found now
        mine = [v for (name, *_), v in _CANDIDATES.items() if name == _sculpture(context).name]
        found = mine[0] if mine else _candidates(context)
    except (plans.MoveError, ValueError, KeyError) as err:
        items = [("NONE", str(err)[:60], str(err))]
    else:
        items = [(str(k), c.edit.label[:60], f"{c.change.line()}; {_where(c)}")
                 for k, c in enumerate(found)]
    return _kept(tuple(items), items)


class OBJECT_OT_manifold_make_single_sided(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_make_single_sided"
    bl_label = "Make Single-Sided"
    bl_description = ("List the moves (Flip Connection End, Swap Rim for Möbius Rim, Insert "
                      "Dyck Disk) that would make this two-sided sculpture single-sided, each "
                      "with its topology, those at the back of the view first; apply one")

    move: bpy.props.EnumProperty(name="Move", items=_candidate_items,
                                 description="The move to apply")
    said: bpy.props.StringProperty(options={"HIDDEN", "SKIP_SAVE"})

    def invoke(self, context, event):
        _CANDIDATES.clear()
        try:
            with in_object_mode(context):
                _candidates(context)
        except (plans.MoveError, ValueError, KeyError) as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        return context.window_manager.invoke_props_dialog(self, width=420)

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "move")
        if self.said:
            _said(layout, self.said)
            return
        for ident, _, text in _candidate_items(self, context):
            if ident == self.move:
                _said(layout, text)

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):
                found = _candidates(context)
                if self.move in ("", "NONE") or int(self.move) >= len(found):
                    raise plans.MoveError("No move makes this sculpture single-sided" if not
                                          found else "Pick one of the moves listed")
                chosen = found[int(self.move)]
                moves.apply(coll, chosen.edit)
        except (plans.MoveError, ValueError, KeyError) as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.said = f"{chosen.edit.label}: {chosen.change.line()}"
        self.report({"INFO"}, self.said)
        return {"FINISHED"}


class OBJECT_OT_manifold_explore(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_explore"
    bl_label = "Explore Topologies"
    bl_description = ("List the variants the orientation choices of the sculpture's bands and "
                      f"tubes allow (at most {explorer.LIMIT}), grouped by borders, sides, χ "
                      "and genus; apply one")

    variant: bpy.props.IntProperty(name="Variant", default=0, min=0,
                                   description="The variant to apply (0: as it is)")
    said: bpy.props.StringProperty(options={"HIDDEN", "SKIP_SAVE"})

    def invoke(self, context, event):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):
                scene, found, groups = moves.explore(coll)
        except (plans.MoveError, ValueError, KeyError) as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        lines = [f"{len(found)} variants:"] + [
            f"b {k[0]}, s {k[1]}, χ {k[2]}, genus {k[3]}: {len(v)} — variants "
            f"{', '.join(map(str, v[:8]))}{' …' if len(v) > 8 else ''}" for k, v in groups.items()]
        self.said = "\n".join(lines)
        return context.window_manager.invoke_props_dialog(self, width=420)

    def draw(self, context):
        layout = self.layout
        col = layout.column(align=True)
        for line in self.said.splitlines():
            col.label(text=line)
        layout.prop(self, "variant")

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):
                change = moves.apply_variant(coll, self.variant)
        except (plans.MoveError, ValueError, KeyError) as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Variant {self.variant}: {change.line()}")
        return {"FINISHED"}


classes = (OBJECT_OT_manifold_flip_end, OBJECT_OT_manifold_swap_rim,
           OBJECT_OT_manifold_insert_dyck_disk, OBJECT_OT_manifold_make_single_sided,
           OBJECT_OT_manifold_explore)
