"""manifold3d referees our proof: the question it is asked about a solid,
and whether its answer agrees.

Our proof (``checks``) decides whether a build is printable. manifold3d, a
library nobody here wrote, is asked only whether the solid is closed: what
our proof calls ``watertight``. It is asked before any file leaves (the
command lines here, Blender's Build in a helper process while the artist
goes on, ``referee.ask``), and where the two verdicts differ nothing is
written: one of them has a defect, and ``keep_case`` saves the solid for the
regression corpus (``tests/regressions``)."""

import hashlib
import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import memo
from .checks import CHECKING, Report
from .slow_checks import SlowChecks
from .referee import UNCHECKED, in_process

#: manifold3d's status of a solid it takes
CONFIRMED = "NoError"


def manifold_status(vertices: np.ndarray, triangles: np.ndarray, plan: object | None = None,
                    shell: Callable[[], np.ndarray] | None = None,
                    ask: Callable[[np.ndarray, np.ndarray], str] = in_process) -> str:
    """manifold3d's verdict on the triangles as a closed solid. On finite
    positions (as float32, as manifold3d reads them) it depends on the
    triangles alone, so with ``plan`` (the object the build plan hangs its
    arrays on, ``memo.cached``; these very ``triangles`` one of them)
    manifold3d runs once per faces, and a rebuild that only moved vertices
    gets the same verdict. Non-finite positions are rare and rejected
    whatever the faces: manifold3d is asked again. ``shell`` (a function
    giving a label per triangle) lets manifold3d take the shells one at a
    time (``shell_pieces``). ``ask`` gives manifold3d's status of a piece
    (``referee.in_process``, or ``referee.ask`` off this process)."""
    with np.errstate(over="ignore"):  # beyond float32 is infinite there: not finite
        finite = np.isfinite(np.asarray(vertices, dtype=np.float32)).all()
    if not finite:
        return ask(vertices, triangles)

    def verdict():
        for piece in shell_pieces(len(vertices), triangles,
                                  None if shell is None else shell()):
            status = ask(vertices[piece[0]], piece[1])
            if status != "NoError":
                return [status]
        return ["NoError"]
    return verdict()[0] if plan is None else memo.cached(plan, "manifold3d", (triangles,),
                                                         verdict)[0]


def shell_pieces(n_vertices: int, triangles: np.ndarray, shell: np.ndarray | None = None
                 ) -> Iterable[tuple[np.ndarray | slice, np.ndarray]]:
    """(vertices, triangles renumbered into them) of each shell in turn, or
    (all vertices as a slice, the triangles) when a vertex lies on triangles
    of two shells (or ``shell`` is None). Shells that share no vertex share
    no edge either, and manifold3d pairs edges by their end vertices: it
    accepts the whole exactly when it accepts each of them, and its memory
    (about 280 bytes a triangle, above what the build holds) is then that of
    the largest one."""
    whole = [(slice(None), triangles)]
    tri = np.asarray(triangles)
    if shell is None or len(tri) == 0 or tri.min() < 0 or tri.max() >= n_vertices:
        return whole
    shell = np.asarray(shell)
    if shell.min() == shell.max():
        return whole
    vertex_shell = np.full(n_vertices, -1, dtype=shell.dtype)
    vertex_shell[tri] = shell[:, None]
    if not (vertex_shell[tri] == shell[:, None]).all():
        return whole
    # a pass over the labels per shell: far less than manifold3d's own work on
    # it, and nothing held meanwhile beyond the piece (sorting by shell first
    # held 5 MB more at level 3, over Blender's peak)
    return (_renumbered(tri[shell == s], vertex_shell == s) for s in np.unique(shell))


def _renumbered(tri, used):
    vertices = np.flatnonzero(used)
    number = np.zeros(len(used), dtype=tri.dtype)
    number[vertices] = np.arange(len(vertices), dtype=tri.dtype)
    return vertices, number[tri]


@dataclass(frozen=True)
class Question:
    """What manifold3d is asked about one solid: its points (as float32 writes
    them), its triangles and the shell of each (to ask one shell at a time),
    and the build plan that remembers the answer for the same faces."""
    points: np.ndarray
    triangles: np.ndarray
    shell: Callable[[], np.ndarray] | None = None
    plan: object | None = None

    @classmethod
    def of(cls, slow: SlowChecks) -> "Question":
        mesh = slow.solid.mesh
        return cls(np.ascontiguousarray(mesh.vertices, dtype=np.float32), slow.triangles,
                   lambda: np.repeat(slow.shell, mesh.face_sizes - 2), slow.he)

    def answer(self, ask: Callable[[np.ndarray, np.ndarray], str] = in_process) -> str:
        """manifold3d's status (``ask``: ``referee.in_process`` here, or
        ``referee.ask`` in the helper process)."""
        return manifold_status(self.points, self.triangles, self.plan, self.shell, ask)


def answered(status: str) -> bool:
    """Whether ``status`` is manifold3d's verdict (not: still to come, or not installed)."""
    return status not in (CHECKING, UNCHECKED)


def judged(report: Report, status: str) -> Report:
    """``report`` with manifold3d's ``status`` in it and, where it differs
    from our proof's, both verdicts in ``disagreement``."""
    disagreement = ""
    if answered(status) and (status == CONFIRMED) != report.watertight:
        ours = ("closed and consistently oriented" if report.watertight
                else "not closed or not consistently oriented")
        theirs = "takes it" if status == CONFIRMED else f"rejects it ({status})"
        disagreement = (f"our proof finds the solid {ours}, manifold3d {theirs}: one of them "
                        f"is wrong, so nothing is written")
    return replace(report, manifold=status, disagreement=disagreement)


def referee_problem(manifold: str, disagreement: str = "") -> str | None:
    """Why a solid with manifold3d's status ``manifold`` (and ``disagreement``,
    as ``judged`` gives them) may not leave, or None: manifold3d has not
    confirmed our proof."""
    if disagreement:
        return disagreement
    if manifold == UNCHECKED:
        return ("manifold3d, which referees every file that leaves, is not installed "
                "(pip install manifold3d)")
    if manifold == CHECKING:
        return "manifold3d has not answered yet"
    return None


def keep_case(folder: Path | str, vertices: np.ndarray, triangles: np.ndarray,
              report: Report) -> str:
    """Save a solid the two verdicts differ on in ``folder``, for a bug report
    and the regression corpus: an .npz of its points (as float32 writes
    them), its triangles and both verdicts, named by its content so a case is
    kept once. Returns the words that say where (or why it could not be)."""
    points = np.ascontiguousarray(vertices, dtype=np.float32)
    tri = np.ascontiguousarray(triangles, dtype=np.int64).reshape(-1, 3)
    name = hashlib.sha256(points.tobytes() + tri.tobytes()).hexdigest()[:16]
    verdicts = {"watertight": report.watertight, "manifold3d": report.manifold,
                "disagreement": report.disagreement}
    path = Path(folder) / f"disagreement-{name}.npz"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.npz")
        np.savez_compressed(tmp, vertices=points, triangles=tri,
                            verdicts=np.array(json.dumps(verdicts)))
        tmp.replace(path)
    except OSError as err:
        return f"the solid could not be kept for a bug report: {err}"
    return f"the solid is kept in {path} for a bug report"
