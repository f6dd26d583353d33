"""Jitter and Grade: Hild's broken symmetry on the active sculpture, random
(``jitter``) or by steps (``grade``)."""

import math

import bpy

from ..assembly.symmetry import group
from ..model import sculpture
from ..services import grade, jitter
from .modes import in_object_mode
from .sculpt import SculptureOperator, active_sculpture, build_with_progress, refuse


class BreakSymmetry(SculptureOperator):
    """Asks for its settings, then breaks the symmetry (``change``), or
    reports why it could not (``failure``) with the sculpture as it was."""

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):
                done = self.change(coll, lambda: build_with_progress(context, coll))
        except self.failure as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, done.summary(coll.name))
        return {"FINISHED"}


class OBJECT_OT_manifold_jitter(BreakSymmetry, bpy.types.Operator):
    bl_idname = "object.manifold_jitter"
    bl_label = "Jitter"
    bl_description = ("Break the sculpture's symmetry: its symmetry copies become independent "
                      "features, and placements and parameters get a smooth random "
                      "perturbation that keeps the topology and passes the print checks")
    failure = jitter.JitterError

    seed: bpy.props.IntProperty(name="Seed", default=0, min=0,
                                description="Which perturbation: the same seed gives the "
                                            "same sculpture")
    amount: bpy.props.FloatProperty(name="Amount", default=jitter.DEFAULT_AMOUNT, min=0.001,
                                    max=jitter.MAX_AMOUNT, soft_max=0.2,
                                    description="How far features move, as a fraction of "
                                                "their size (turns in radians)")

    def change(self, coll, build):
        return jitter.apply(coll, self.seed, self.amount, build)


class OBJECT_OT_manifold_grade(BreakSymmetry, bpy.types.Operator):
    bl_idname = "object.manifold_grade"
    bl_label = "Grade"
    bl_description = ("Break the sculpture's symmetry by steps (the paper's Fig. 19): its "
                      "symmetry copies become independent features, the k-th scaled by "
                      "Scale to the k about the origin and turned k times Turn about Z; "
                      "kept only if it builds valid with the topology it had")
    failure = grade.GradeError

    scale: bpy.props.FloatProperty(name="Scale", default=0.9, min=grade.MIN_SCALE,
                                   max=grade.MAX_SCALE, soft_min=0.5, soft_max=1.5,
                                   description="Each copy this many times the size of the last")
    turn: bpy.props.FloatProperty(name="Turn", default=0.0, subtype="ANGLE",
                                  min=-math.radians(grade.MAX_TURN),
                                  max=math.radians(grade.MAX_TURN),
                                  description="Each copy turned this much further round Z "
                                              "than the last")

    @classmethod
    def poll(cls, context):
        if not super().poll(context):
            return False
        s = sculpture.settings(active_sculpture(context))
        return len(group(s.symmetry, s.symmetry_order)) > 1 or refuse(
            cls, "The sculpture has no symmetry: no copies to grade")

    def change(self, coll, build):
        return grade.apply(coll, self.scale, math.degrees(self.turn), build)


classes = (OBJECT_OT_manifold_jitter, OBJECT_OT_manifold_grade)
