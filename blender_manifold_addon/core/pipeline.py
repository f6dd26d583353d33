"""The whole core in one call: validate → classify → subdivide → thicken → check.

``progress``, where given, is called as ``progress(stage, fraction)`` with
fraction in [0, 1]; the CLI prints it, Blender shows it in the status bar."""

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..names import LEVELS
from . import budget, memo
from .check_wording import Wording
from .checks import MIN_WALL, Report, finish, quick_checks
from .referee import in_process
from .refereeing import Question, judged
from .errors import MAX_COORDINATE, UnreferencedVertexWarning
from .mesh import HalfEdges, PolyMesh
from .slow_checks import SlowChecks
from .subdivide import Level, subdivide
from .thicken import Solid, thicken
from .topology import Topology, classify
from .triangulate import fans_turned
from .validate import validate, validate_positions


@dataclass
class Build:
    topology: Topology
    #: the last subdivision level (positions, connectivity, corner sides)
    surface: Level
    solid: Solid | None = None
    report: Report | None = None
    timings: dict = field(default_factory=dict)
    #: the checks still to run when the build deferred them (``checks.finish``
    #: merges their verdict into ``report``)
    pending: SlowChecks | None = None
    #: the control mesh's half-edges (what ``seam.winding`` works on)
    control: HalfEdges | None = None
    #: what manifold3d is still to be asked, when the caller asks it
    #: (``refereeing.judged`` puts its answer in ``report``)
    question: Question | None = None

    def as_dict(self) -> dict:
        """The JSON the CLI prints: control-mesh topology at the top level, then
        the subdivided surface, then the solid and its checks."""
        out = dict(self.topology.summary())
        out["subdivided"] = {"vertices": int(self.surface.he.n_vertices),
                             "faces": int(self.surface.he.n_faces)}
        if self.solid is not None:
            solid = {"vertices": int(self.solid.mesh.n_vertices),
                     "faces": int(self.solid.mesh.n_faces),
                     "triangles": int((self.solid.mesh.face_sizes - 2).sum()),
                     "thickness": self.solid.thickness}
            if self.report is not None:
                solid.update(self.report.as_dict())
            out["solid"] = solid
        out["timings"] = {k: round(v, 4) for k, v in self.timings.items()}
        return out


@dataclass
class Connectivity:
    """What a control mesh's faces alone decide (see ``memo``)."""
    he: HalfEdges
    sides: np.ndarray
    topology: Topology
    #: vertices no face uses (warned about, and dropped), and the corners
    #: renumbered without them
    unused: np.ndarray
    corner_verts: np.ndarray


def connectivity(mesh: PolyMesh, plan: memo.Recent) -> tuple[PolyMesh, Connectivity]:
    """Validate ``mesh`` and return it without unused vertices, with its
    ``Connectivity``. Faces that ``plan`` holds from a recent build are not
    analysed again: only the checks that depend on the positions run."""
    key = (mesh.n_vertices, mesh.corner_verts, mesh.face_offsets)
    known = plan.get(key)
    if known is None:
        # its own face arrays: the cache freezes them
        mesh = PolyMesh(mesh.vertices, mesh.corner_verts.copy(), mesh.face_offsets.copy())
        he, sides = validate(mesh)
        unused = np.flatnonzero(np.bincount(mesh.corner_verts, minlength=mesh.n_vertices) == 0)
        if unused.size:
            # validate warned; drop them so no stray points reach the output
            mesh = mesh.without_unused()
            he, sides = validate(mesh)
        known = memo.frozen(Connectivity(he, sides, classify(he), unused, mesh.corner_verts))
        plan.put(key, known)
        return mesh, known
    validate_positions(mesh)
    if known.unused.size:
        warnings.warn(UnreferencedVertexWarning(known.unused), stacklevel=3)
        keep = np.ones(mesh.n_vertices, dtype=bool)
        keep[known.unused] = False
        mesh = PolyMesh(mesh.vertices[keep], known.corner_verts, mesh.face_offsets)
    return mesh, known


def crease_sharpness(he: HalfEdges, edges: ArrayLike, sharpness: ArrayLike) -> np.ndarray:
    """Per-edge sharpness array from vertex pairs ``edges`` (k, 2)."""
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    n = np.int64(he.n_vertices)
    keys = np.minimum(he.edge_verts[:, 0], he.edge_verts[:, 1]) * n \
        + np.maximum(he.edge_verts[:, 0], he.edge_verts[:, 1])
    want = edges.min(axis=1) * n + edges.max(axis=1)
    order = np.argsort(keys)
    pos = np.searchsorted(keys[order], want)
    pos = np.minimum(pos, len(keys) - 1)
    missing = keys[order][pos] != want
    if missing.any():
        raise ValueError(f"crease edges are not edges of the mesh: "
                         f"{edges[missing][:8].tolist()}")
    out = np.zeros(he.n_edges)
    out[order[pos]] = np.broadcast_to(np.asarray(sharpness, dtype=np.float64), len(want))
    return out


def thickness_problem(thickness: float) -> str | None:
    """Why ``thickness`` cannot be a wall, or None."""
    if not 0 < thickness <= MAX_COORDINATE:
        return f"thickness must be positive and at most {MAX_COORDINATE:g}, got {thickness}"
    return None


def build(mesh: PolyMesh, levels: int = LEVELS, thickness: float | None = None, *,
          even: bool = True, keep_corners: bool = False,
          creases: tuple[ArrayLike, ArrayLike] | None = None, check: bool = True,
          intersections: bool = True,
          min_wall: float = MIN_WALL, memory: int | None = None, plan: memo.Recent | None = None,
          defer_checks: bool = False,
          referee: Callable[[np.ndarray, np.ndarray], str] | None = in_process,
          progress: Callable[[str, float], None] | None = None,
          say: Wording = Wording()) -> Build:
    """Run the pipeline on a ``PolyMesh``. ``thickness=None`` stops after
    subdivision. ``creases`` is ``(vertex pairs (k, 2), sharpness)``; a wall
    under ``min_wall`` times ``thickness`` fails the checks. A build that
    would need more than ``memory`` bytes (default: the memory available) is
    refused before it starts (``budget``). ``plan`` keeps what the faces
    decide for the caller's next build of the same faces (``memo``); without
    one nothing is kept. With ``defer_checks`` only the quick checks run:
    the report is pending and ``pending`` holds the slow ones, for the caller
    to run (on any thread) and ``finish``. Our checks decide whether the
    solid is printable; manifold3d referees it, asked with ``referee``
    (``referee.in_process`` or ``referee.ask``), or, when that is None or the
    checks are deferred, by the caller (``question``). ``say`` words the check
    problems' sizes and places (``check_wording.Wording``). Raises a
    ``MeshError`` subclass on bad input."""
    timings = {}
    clock = time.perf_counter()

    def lap(name):
        nonlocal clock
        now = time.perf_counter()
        timings[name] = now - clock
        clock = now

    if progress:
        progress("validating", 0.0)
    plan = memo.Recent(1) if plan is None else plan
    mesh, known = connectivity(mesh, plan)
    he, sides, topology = known.he, known.sides, known.topology
    budget.check(mesh, levels, thickness is not None, memory)
    lap("validate")
    sharp = None if creases is None else crease_sharpness(he, *creases)

    def sub_progress(stage, fraction):
        if progress:
            progress(stage, 0.05 + 0.45 * fraction)

    surface = subdivide(mesh, he, sides, levels, creases=sharp, keep_corners=keep_corners,
                        progress=sub_progress)
    lap("subdivide")
    result = Build(topology, surface, timings=timings, control=he)
    if thickness is None:
        plan.trim()
        return result
    problem = thickness_problem(thickness)
    if problem:
        raise ValueError(problem)
    if levels == 0 and not mesh.is_uniform(3):
        # its faces go into the solid as they are: cut them where no fan clashes
        surface = result.surface = fans_turned(surface)
    if progress:
        progress("thickening", 0.5)
    result.solid = thicken(surface.positions, surface.he, surface.sides, thickness, even=even)
    lap("thicken")
    if check and intersections:
        budget.check_pairs(mesh, levels, result.solid.mesh, memory)
    if check:
        def check_progress(stage, fraction):
            if progress:
                progress(stage, 0.6 + 0.4 * fraction)
        result.report, slow = quick_checks(result.solid, surface, topology, levels=levels,
                                           intersections=intersections, min_wall=min_wall,
                                           progress=check_progress, say=say)
        lap("check")
        question = Question.of(slow)
        if defer_checks:
            result.pending, result.question = slow, question
        else:
            check_progress("checking self-intersections", 0.5)
            result.report = finish(result.report, slow.run())
            lap("check_slow")
            if referee is None:
                result.question = question
            else:
                check_progress("asking manifold3d", 0.9)
                result.report = judged(result.report, question.answer(referee))
                lap("referee")
    plan.trim()
    if progress:
        progress("done", 1.0)
    return result
