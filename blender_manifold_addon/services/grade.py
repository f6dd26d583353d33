"""Graded symmetry breaking (section 9, Fig. 19: each Dyck disk 10 % smaller
than the last along a logarithmic spiral that sweeps 300°).

``apply`` makes the symmetry copies independent (``jitter.unfold``) with
copy k — the k-th element of the group as ``assembly.symmetry`` lists them,
for C_n the turn by k·360°/n — scaled by ``scale``ᵏ about the origin and
turned by k·``turn`` about z: for a ring of C_n copies, a logarithmic
spiral. A copy's features and connector faces move together; a seam
vertex where two copies met goes to the mean of their places, so the
connector stays one piece. The counts are kept (no parameter changes);
the graded sculpture is kept only if it builds valid with the borders,
sides and Euler characteristic it had, else it is put back as it was and
``GradeError`` says why.
"""

import math
from dataclasses import dataclass


from ..assembly.symmetry import group, rotation
from ..model import sculpture
from .jitter import JitterError, Saved, rejection, topology_of, unfold
from . import build

#: the scale per step: from a tenth to ten times (a copy of a C_12 at 0.1¹¹ is a speck)
MIN_SCALE, MAX_SCALE = 0.1, 10.0
#: the turn per step, in degrees
MAX_TURN = 180.0


class GradeError(Exception):
    """The grading could not be kept; the sculpture is as it was."""


@dataclass
class Graded:
    outcome: build.Outcome
    scale: float
    turn: float
    #: names of the features made from symmetry copies
    twins: list

    def as_dict(self):
        return {"scale": self.scale, "turn": self.turn, "twins": self.twins}

    def summary(self, name):
        return (f"Graded {name}: {len(self.twins)} symmetry copies made independent, each "
                f"{self.scale:g} times the last and turned {self.turn:g}° further")


def check(scale, turn):
    """A sentence saying what is wrong with a grading, or None."""
    if not MIN_SCALE <= scale <= MAX_SCALE:
        return f"the scale per step must be from {MIN_SCALE:g} to {MAX_SCALE:g}, not {scale:g}"
    if not -MAX_TURN <= turn <= MAX_TURN:
        return f"the turn per step must be from -{MAX_TURN:g}° to {MAX_TURN:g}°, not {turn:g}°"
    if scale == 1.0 and turn == 0.0:
        return "a scale of 1 and a turn of 0 change nothing"
    return None


def step(k, scale, turn):
    """Copy k's move: scale**k about the origin, k·turn degrees about z."""
    return scale ** k * rotation((0.0, 0.0, 1.0), math.radians(k * turn))


def apply(collection, scale, turn=0.0, rebuild=None):
    """Grade the copies of the sculpture's symmetry; ``rebuild()`` (default
    ``build.build``) builds it and returns the ``Outcome``. Returns
    ``Graded``; raises ``GradeError`` with the sculpture as it was."""
    problem = check(scale, turn)
    if problem:
        raise GradeError(problem)
    s = sculpture.settings(collection)
    if len(group(s.symmetry, s.symmetry_order)) == 1:
        raise GradeError(f"{collection.name} has no symmetry: there are no copies to grade")
    if sculpture.connector_in_edit_mode(collection):
        raise GradeError(f"{s.connector.name} is in Edit Mode: leave it (Tab) to grade "
                         f"{collection.name}")
    rebuild = rebuild or (lambda: build.build(collection))
    try:
        before = topology_of(collection)
    except JitterError as err:
        raise GradeError(str(err)) from None
    saved = Saved(collection)
    made = []
    try:
        unfold(collection, made, lambda k: step(k, scale, turn))
        try:
            outcome = rebuild()
            reason = rejection(outcome.report, before)
        except build.BuildError as err:
            reason = f"the build failed: {err}"
    except JitterError as err:
        saved.restore(made)
        raise GradeError(str(err)) from None
    except BaseException:
        saved.restore(made)
        raise
    if reason is None:
        saved.drop()
        return Graded(outcome, scale, turn, [o.name for o in made])
    saved.restore(made)
    raise GradeError(f"{collection.name} graded by {scale:g} and {turn:g}° does not keep: "
                     f"{reason}. {collection.name} is as it was: try a scale nearer 1")
