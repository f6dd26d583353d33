"""Building a sculpture: the one synchronous build.

Gather the evaluated features, the anchored connector and the symmetry copies
(``assembly.combine``), run the core pipeline, and write the solid into the sculpture's
result object. Of the artist's objects it changes only the connector's vertices, which the
rubber sheet moves after the features; on any error the previous result stays and the error
says which object and which vertices are at fault.
"""

import hashlib
import time
from dataclasses import dataclass, replace

import bpy
import numpy as np

from ..assembly.combine import AnchorError, Part, combine
from ..assembly.symmetry import group
from ..bl.mesh import evaluated_feature, same_faces, to_polymesh, write_polymesh, write_positions
from ..core import budget, labels, memo
from ..core.checks import CHECKING, MIN_WALL, finish
from ..core.refereeing import judged, keep_case, referee_problem
from ..core.errors import MeshError
from ..core.mesh import PolyMesh
from ..core.pipeline import Build, build as core_build
from ..core.reports import BuildReport, Problem
from ..model import features
from ..model.sculpture import (connector_in_edit_mode, connector_of, connector_sheet, ensure_uids,
                               feature_objects, missing_connector, read_anchors, report_of,
                               result_of)
from ..model.sculpture import settings as sculpture_settings
from ..model.settings import BuildSettings
from ..names import DISAGREEMENTS_FOLDER, UID_PROPERTY
from . import display
from .check_wording import ObjectWording

#: each sculpture's build plan (what its faces decide, kept for its next
#: build), by Collection.session_uid; dropped on file load (``live.on_load``)
#: and unregister
_plans = {}
#: bytes a plan may keep: two level-4 live sculptures' worth
PLAN_BYTES = 512 * 2 ** 20


def plan_of(collection):
    return _plans.setdefault(collection.session_uid, memo.Recent(2, PLAN_BYTES))


def forget_plans():
    _plans.clear()


#: called with the collection after every successful build, however started
#: (live rebuild notes what the build saw)
on_built = []
#: called with the collection and the ``Outcome`` of a build that left checks to
#: run (live rebuild runs them off the main thread and writes their verdicts)
on_deferred = []


class BuildError(Exception):
    """A build that stopped; ``object`` and ``indices`` (of ``element``s) say
    where, so the offending region can be selected."""

    def __init__(self, message, object_name=None, element="vertex", indices=()):
        super().__init__(message)
        self.object_name, self.element, self.indices = object_name, element, list(indices)

def parts_of(collection, depsgraph, sheet=False):
    """(features, connector, anchors): the sculpture's parts in world space,
    each feature a ``Part`` paired with its object; the connector and its
    anchors are None when it has no vertices. ``sheet`` as ``gather``'s."""
    feats = feature_objects(collection)
    ensure_uids(feats)
    parts = []
    for obj in feats:
        fm = evaluated_feature(obj, depsgraph)
        parts.append((obj, Part(obj.name, fm.mesh, obj[UID_PROPERTY], fm.port, fm.port_index)))
    conn, anchors = None, None
    sheet = connector_sheet(collection) if sheet is False else sheet
    if sheet is not None and sheet[0].n_vertices:
        name = getattr(connector_of(collection), "name", f"{collection.name} Connector")
        conn, anchors = Part(name, sheet[0]), sheet[1]
    return parts, conn, anchors


def gather(collection, depsgraph, weld=None, sheet=False, gaps=False, settings=None):
    """The sculpture's parts as one control mesh (``assembly.Assembly``), with its
    ``settings`` (``BuildSettings``; default the sculpture's own); ``weld`` overrides
    Merge Coinciding Borders, ``sheet`` (world-space PolyMesh, Anchors) stands in for the
    connector's (None: no connector), to preview a change of it; ``gaps``: see ``combine``."""
    s = settings or BuildSettings.of(collection)
    parts, conn, anchors = parts_of(collection, depsgraph, sheet)
    return combine([p for _, p in parts], conn, anchors, group(s.symmetry, s.symmetry_order),
                   weld_features=s.weld_features if weld is None else weld, gaps=gaps)


def _digest(h, poly):
    for array in (poly.vertices, poly.corner_verts, poly.face_offsets):
        h.update(np.ascontiguousarray(array).tobytes())


def connector_digest(obj):
    """A digest of what a build reads of the connector: placement, mesh, anchors
    (nothing of one without vertices). Not for a connector in Edit Mode, whose
    mesh data lags behind its edit data."""
    if obj is None or obj.type != "MESH" or not len(obj.data.vertices):
        return None
    h = hashlib.blake2b(np.array(obj.matrix_world, dtype=np.float64).tobytes())
    _digest(h, to_polymesh(obj.data))
    anchors = read_anchors(obj.data)
    for array in (anchors.feature, anchors.port, anchors.fraction):
        h.update(np.ascontiguousarray(array).tobytes())
    return h.digest()


def fingerprint(collection, depsgraph=None, settings=None):
    """A digest of everything a build of the sculpture reads: its ``settings`` (default its
    own), its features' evaluated geometry in world space, its connector."""
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    h = hashlib.blake2b((settings or BuildSettings.of(collection)).digest())
    for obj in sorted(feature_objects(collection), key=lambda o: o.name):
        h.update(obj.name.encode())
        _digest(h, evaluated_feature(obj, depsgraph).mesh)
    h.update(connector_digest(connector_of(collection)) or b"")
    return h.hexdigest()


@dataclass
class Outcome:
    report: BuildReport
    seconds: float
    #: of a build that left checks to run: the core's build, with our slow
    #: checks (``pending``, when deferred) and manifold3d's question
    #: (``question``), for ``finish_checks``
    deferred: Build | None = None
    #: where its checks' messages point (``check_wording``), for ``finish_checks``
    wording: ObjectWording | None = None


def build(collection, depsgraph=None, progress=None, max_faces=None, min_wall=MIN_WALL,
          memory=None, levels=None, defer_checks=False, referee=None, settings=None):
    """Build the sculpture into its result object with ``settings`` (a ``BuildSettings``;
    default the sculpture's own); raises ``BuildError``, also
    for a solid of more than ``max_faces`` faces (before building it).
    ``min_wall`` and ``memory`` are the core's (``core.pipeline.build``).
    ``levels`` under the sculpture's makes a draft (live rebuild's Live
    Levels), which export refuses. Our checks decide whether the result is
    printable; manifold3d referees it, asked with ``referee`` (the batch:
    ``referee.in_process``, awaited), or by default afterwards, off the main
    thread. With ``defer_checks`` the result and its quick checks are written
    at once, marked pending. What is left to run is handed to ``on_deferred``
    (live rebuild runs it and writes its verdicts with ``finish_checks``)."""
    start = time.perf_counter()
    s = sculpture_settings(collection)
    given = settings or BuildSettings.of(collection)
    levels = given.levels if levels is None else min(levels, given.levels)
    if connector_in_edit_mode(collection):
        _fail(s, BuildError(f"{s.connector.name} is in Edit Mode: leave it (Tab) to build "
                            f"{collection.name}", s.connector.name))
    missing = missing_connector(collection)
    if missing:
        _fail(s, BuildError(f"{missing} was deleted: {collection.name} would be built without "
                            f"its connecting faces. Press Build to make it again from its kept "
                            f"mesh (or undo the delete); to build the features alone, delete "
                            f"its faces in Edit Mode instead"))
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    for obj in feature_objects(collection):
        found = features.errors(obj)
        if found:
            _fail(s, BuildError("; ".join(found), obj.name))
    try:
        assembly = gather(collection, depsgraph, settings=given)
    except AnchorError as err:
        _fail(s, BuildError(str(err), err.object, "vertex", err.indices.tolist()))
    if not assembly.mesh.n_faces:
        _fail(s, BuildError(f"{collection.name} has nothing to build: add features first"))
    faces = int(2 * budget.surface_faces(assembly.mesh, levels))  # both sides of the wall
    if max_faces is not None and faces > max_faces:
        _fail(s, BuildError(f"{collection.name} would have about {faces:,} faces, more than "
                            f"live rebuild makes ({max_faces:,}, an add-on preference): "
                            f"press Build, or lower its levels"))
    say = ObjectWording(assembly, given.mm_per_unit)  # problems on the artist's objects
    try:
        result = core_build(assembly.mesh, levels, given.thickness,
                            even=given.even, keep_corners=given.keep_corners, min_wall=min_wall,
                            memory=memory, plan=plan_of(collection), defer_checks=defer_checks,
                            referee=referee, progress=progress, say=say)
    except MeshError as err:
        _fail(s, _locate(err, assembly))
    _keep_disagreement(result)
    report = result.as_dict()
    # a feature that builds but is not what the artist sees (a rim held back
    # from its curve): said, not fatal
    report["warnings"] = [w for obj in feature_objects(collection)
                          for w in features.problems(obj)]
    report["levels"], report["draft"] = levels, levels < given.levels
    if assembly.connector_positions is not None:
        _move_connector(s.connector, assembly.connector_positions)
    report["border_lengths"] = labels.border_lengths(result.surface.he,
                                                     result.surface.positions).tolist()
    _write_result(collection, result, assembly)
    problem = say.problem()
    seconds = time.perf_counter() - start
    s.last_build_ms = 1e3 * seconds
    report = BuildReport.from_dict(report)
    s.last_report = report.to_json()
    s.last_error = ""
    s.last_problem = problem.to_json() if problem else ""
    s.built_from = fingerprint(collection, depsgraph, given)
    for fn in on_built:
        fn(collection)
    if result.pending is None and result.question is None:
        return Outcome(report, seconds)
    outcome = Outcome(report, seconds, result, say)
    for fn in on_deferred:
        fn(collection, outcome)
    return outcome


def finish_checks(collection, outcome, verdict=None, status=None):
    """Write what came of the checks the build ``outcome`` left to run into its
    report, the sculpture's result's: our slow checks' ``verdict``
    (``core.slow_checks.Verdict``), manifold3d's ``status``, or both."""
    s = sculpture_settings(collection)
    result = outcome.deferred
    if verdict is not None:
        result.report = finish(result.report, verdict)
    if status is not None:
        result.report = judged(result.report, status)
        _keep_disagreement(result)
    data = dict(outcome.report.data, solid={**outcome.report.data["solid"],
                                            **result.report.as_dict()})
    outcome.report = BuildReport.from_dict(data)
    s.last_report = outcome.report.to_json()
    if not s.last_error:  # a later failed build's problem stays the one to select
        problem = outcome.wording.problem()
        s.last_problem = problem.to_json() if problem else ""


def _keep_disagreement(result):
    """Where our proof and manifold3d disagree on the core's ``result``, keep the
    solid for a bug report and say where in the report."""
    report = result.report
    if report is None or not report.disagreement:
        return
    folder = bpy.utils.user_resource("DATAFILES", path=DISAGREEMENTS_FOLDER)
    mesh = result.solid.mesh
    kept = keep_case(folder, mesh.vertices, mesh.triangles(), report)
    result.report = replace(report, disagreement=f"{report.disagreement} ({kept})")


class ExportError(Exception):
    pass


def printable_mesh(collection):
    """The sculpture's result in millimetres: mesh coordinates × mm per unit. The
    result object's own transform is left out, since the wall thickness was set
    in those coordinates."""
    s = sculpture_settings(collection)
    obj = result_of(collection)
    if obj is None or obj.type != "MESH" or not len(obj.data.polygons):
        raise ExportError(f"{collection.name} has no printable result yet: build it first")
    mesh = to_polymesh(obj.data)
    return PolyMesh(mesh.vertices * s.mm_per_unit, mesh.corner_verts, mesh.face_offsets)


def export_refusals(collection, depsgraph=None):
    """Why the sculpture's result is not the truth to print, in sentences naming
    the sculpture and what to do; empty when it is current and passed its checks."""
    s = sculpture_settings(collection)
    if result_of(collection) is None or not s.last_report:
        return []  # printable_mesh says: build it first
    if s.last_error:
        return [f"The last build of {collection.name} failed ({s.last_error}); the result "
                f"is from an earlier build: fix the problem and build again"]
    out = []
    missing = missing_connector(collection)
    if missing:
        out.append(f"{missing} was deleted since {collection.name} was built: build it again")
    if s.built_from != fingerprint(collection, depsgraph):
        out.append(f"{collection.name} changed since its result was built: build it again")
    report = report_of(collection)
    if report.draft:
        out.append(f"The result of {collection.name} is a live draft at level "
                   f"{report.levels} of {s.levels}: press Build for the full levels")
    solid = report.solid
    if solid is not None and solid.pending:
        out.append(f"The print checks of {collection.name} are still running: wait for them")
    elif not report.printable:
        out.append(f"The result of {collection.name} failed its print checks: "
                   + "; ".join(solid.problems if solid else ()))
    return out


def referee_refusal(collection):
    """Why manifold3d keeps the sculpture's checked result from leaving, even
    with Export Anyway (it has not confirmed our proof, or disagrees), or None."""
    report = report_of(collection)
    solid = report.solid if report is not None else None
    if solid is None or not solid.checked or solid.pending or solid.manifold is None:
        return None  # export_refusals says why (not built, checks running)
    problem = referee_problem(solid.manifold, solid.disagreement)
    if problem is None:
        return None
    if solid.manifold == CHECKING:  # its check was lost (a file saved while it ran)
        problem += ": build it again"
    return f"{collection.name}: {problem}"


def _fail(s, error):
    s.last_error = str(error)
    s.last_problem = Problem(error.object_name, error.element, tuple(error.indices)).to_json()
    raise error


def _locate(err, assembly):
    """A core error about the combined mesh, restated on the artist's objects."""
    indices = np.atleast_1d(err.indices)
    if err.element == "face":
        flat = indices.ravel()
        where = assembly.describe_faces(flat[:6])
        part = assembly.face_origin[flat, 0]
        local = assembly.face_origin[flat, 1]
    else:
        if err.element == "edge":
            indices = indices.reshape(-1, 2)
        flat = indices.ravel()
        where = assembly.describe_vertices(flat[:6])
        part = assembly.vertex_origin[flat, 0]
        local = assembly.vertex_origin[flat, 1]
    first = int(part[0]) if len(part) else None
    name = assembly.parts[first].name if first is not None else None
    mine = local[part == first] if first is not None else local[:0]
    # an error about the whole mesh (its size, the memory it needs) names no element;
    # one that does is said at the objects' elements, not the combined mesh's indices
    said = f"{err.what or err} — at {', '.join(where)}" if where else str(err)
    return BuildError(f"{type(err).__name__.replace('Error', '')}: {said}",
                      name, "face" if err.element == "face" else "vertex", mine.tolist())


def _move_connector(connector, positions_world):
    """The rubber sheet: anchored connector vertices go where their feature
    vertices are now, free ones where the sheet stretched them to."""
    # only vertices that moved: the round trip to local space must not nudge
    # the others (nor touch a connector nothing moved, such as Make Printable's)
    moved = (positions_world != to_polymesh(connector.data, connector.matrix_world).vertices)
    if not moved.any():
        return
    to_local = np.array(connector.matrix_world.inverted(), dtype=np.float64)
    local = positions_world @ to_local[:3, :3].T + to_local[:3, 3]
    co = np.empty(local.size, np.float32)
    connector.data.vertices.foreach_get("co", co)
    co = np.where(moved.any(axis=1)[:, None], local, co.reshape(-1, 3))
    connector.data.vertices.foreach_set("co", co.astype(np.float32).ravel())
    connector.data.update()


def _write_result(collection, result, assembly):
    """The solid into the result object, with its labels (``display.label``)
    and colours in the sculpture's display mode."""
    s = sculpture_settings(collection)
    mesh = result.solid.mesh
    if s.result is not None and result_of(collection) is None:
        collection.objects.link(s.result)  # deleted by the artist: back in view
    obj = s.result
    if obj is not None and obj.name in bpy.data.objects and obj.data.users == 1 \
            and same_faces(obj.data, mesh):
        # a live rebuild after a move: the faces are the ones already there
        write_positions(obj.data, mesh)
    else:
        _new_result_mesh(collection, write_polymesh(mesh, f"{collection.name} Result"))
    if display.label(s.result.data, result, display.kind_codes(assembly),
                     display.preferred_faces(connector_of(collection), assembly)):
        # a plain result leaves the artist's shading alone
        display.paint(s.result, s.display, shading=s.display != "PLAIN")


def _new_result_mesh(collection, data):
    s = sculpture_settings(collection)
    obj = s.result
    if obj is None or obj.name not in bpy.data.objects:
        obj = bpy.data.objects.new(f"{collection.name} Result", data)
        collection.objects.link(obj)
        s.result = obj
    else:
        old = obj.data
        obj.data = data
        if old.users == 0:
            bpy.data.meshes.remove(old)


