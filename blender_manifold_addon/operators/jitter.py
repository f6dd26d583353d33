"""Jitter: Hild's broken symmetry on the active sculpture (see ``jitter``)."""

import bpy

from ..services import jitter
from .modes import in_object_mode
from .sculpt import SculptureOperator, active_sculpture, build_with_progress


class OBJECT_OT_manifold_jitter(SculptureOperator, bpy.types.Operator):
    bl_idname = "object.manifold_jitter"
    bl_label = "Jitter"
    bl_description = ("Break the sculpture's symmetry: its symmetry copies become independent "
                      "features, and placements and parameters get a smooth random "
                      "perturbation that keeps the topology and passes the print checks")

    seed: bpy.props.IntProperty(name="Seed", default=0, min=0,
                                description="Which perturbation: the same seed gives the "
                                            "same sculpture")
    amount: bpy.props.FloatProperty(name="Amount", default=jitter.DEFAULT_AMOUNT, min=0.001,
                                    max=jitter.MAX_AMOUNT, soft_max=0.2,
                                    description="How far features move, as a fraction of "
                                                "their size (turns in radians)")

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def execute(self, context):
        coll = active_sculpture(context)
        try:
            with in_object_mode(context):
                done = jitter.apply(coll, self.seed, self.amount,
                                    lambda: build_with_progress(context, coll))
        except jitter.JitterError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, done.summary(coll.name))
        return {"FINISHED"}


classes = (OBJECT_OT_manifold_jitter,)
