"""Hild's broken symmetry: a symmetric sculpture made organic.

``apply`` first makes the symmetry copies independent (``unfold``): every
feature the group does not map onto itself gets a twin object per group
element, the connector gets every copy of its faces, welded where the
copies met and anchored to the twins, and the sculpture's symmetry becomes
None. Then it perturbs the placements and parameters with a seeded smooth
field (``assembly.noise``) sampled at each feature's place, so neighbours
move together:

- a feature moves by at most ``amount`` × its size (half its largest
  extent), turns by at most ``amount`` radians about its origin and grows or
  shrinks by at most ``amount``/2;
- each real-valued parameter moves by at most ``amount`` × its value (a
  quarter of its range for values near zero) and stays in its range; counts
  are kept, so no port changes its vertices;
- free connector vertices move by at most ``amount`` × the median feature size.

A perturbation is kept only if the sculpture builds, its solid passes every
print check and its borders, sides and Euler characteristic are the ones it
had; else it is undone and the next one drawn (seed, attempt). After
``ATTEMPTS`` the sculpture is put back as it was, result and all, and
``JitterError`` names the seed and what failed. The same seed and amount give
the same sculpture.
"""

import math
import warnings
import zlib
from dataclasses import dataclass

import bpy
import numpy as np
from mathutils import Matrix

from ..model import features, rim_curve, sculpture
from ..assembly.combine import SEAM_TOLERANCE, AnchorError, border_vertices, distinct_copies
from ..assembly.noise import SmoothField
from ..assembly.symmetry import group, rotation
from ..bl.mesh import evaluated_feature, write_polymesh
from ..core.errors import MeshError
from ..core.mesh import PolyMesh
from ..core.topology import classify
from ..core.validate import validate
from ..core.weld import merge_targets
from . import build

#: perturbations drawn before giving up
ATTEMPTS = 8
DEFAULT_AMOUNT = 0.05
MAX_AMOUNT = 1.0
#: what a perturbation must keep
TOPOLOGY = ("borders", "sides", "euler")
#: field channels: 3 of moves, 3 of turns, 1 of growth
MOVE, TURN, GROW = slice(0, 3), slice(3, 6), 6
SQRT3 = math.sqrt(3.0)


class JitterError(Exception):
    """No perturbation passed; the sculpture is as it was."""


@dataclass
class Jittered:
    outcome: build.Outcome
    seed: int
    amount: float
    #: 1-based number of the perturbation kept
    attempt: int
    #: why each earlier one was rejected
    rejected: list
    #: names of the features made from symmetry copies
    twins: list

    def as_dict(self):
        return {"seed": self.seed, "amount": self.amount, "attempt": self.attempt,
                "rejected": self.rejected, "twins": self.twins}

    def summary(self, name):
        twins = f"made {len(self.twins)} symmetry copies independent, " if self.twins else ""
        rejected = f" ({len(self.rejected)} rejected: {self.rejected[-1]})" if self.rejected \
            else ""
        return (f"Jittered {name} with seed {self.seed}, amount {self.amount:g}: {twins}"
                f"kept perturbation {self.attempt} of {ATTEMPTS}{rejected}")


def check_amount(amount):
    """A sentence saying what is wrong with ``amount``, or None."""
    if not 0.0 < amount <= MAX_AMOUNT:
        return f"the jitter amount must be above 0 and at most {MAX_AMOUNT:g}, not {amount:g}"
    return None


def topology_of(collection):
    """Borders, sides and Euler characteristic of the assembled control mesh."""
    try:
        mesh = build.gather(collection, bpy.context.evaluated_depsgraph_get()).mesh
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the build says it again
            he, _ = validate(mesh)
    except MeshError as err:  # AnchorError too
        raise JitterError(f"{collection.name} does not assemble ({err}): build it and fix "
                          "that first") from None
    summary = classify(he).summary()
    return {k: summary[k] for k in TOPOLOGY}


def _port_points(parts, elements, distinct, twin_uid):
    """World positions and anchors (uid, port, fraction) of every port vertex
    of every feature and its twins."""
    xyz, uid, port, fraction = [], [], [], []
    for k, part in enumerate(parts):
        on = np.flatnonzero(part.port > 0)
        length = np.bincount(part.port[on])[part.port[on]]
        for c in np.flatnonzero(distinct[k]):
            g = elements[c]
            xyz.append(part.mesh.vertices[on] @ np.asarray(g).T)
            uid.append(np.full(len(on), part.uid if c == 0 else twin_uid[c, part.uid]))
            port.append(part.port[on])
            fraction.append(part.port_index[on] / length)
    return np.concatenate(xyz), np.concatenate(uid), np.concatenate(port), \
        np.concatenate(fraction)


def _unfold_connector(collection, assembly, elements, distinct, twin_uid, shape):
    """The connector with every copy of its faces: anchored to the twins,
    welded where copies met, and anchored where a copy's free vertex lies on
    a port (the seams the group used to weld); copy c's vertices moved by
    ``shape(c)``, a seam's by the mean of its copies'."""
    connector = sculpture.connector_of(collection)
    anchors = sculpture.read_anchors(connector.data)
    parts = assembly.parts[:-1]
    mesh = assembly.parts[-1].mesh
    n, copies = mesh.n_vertices, len(elements)
    xyz = np.concatenate([assembly.connector_positions @ np.asarray(g).T for g in elements])
    uid = np.tile(anchors.feature, copies)
    port, fraction = np.tile(anchors.port, copies), np.tile(anchors.fraction, copies)
    repeats = {(c, p.uid) for p, d in zip(parts, distinct) for c in np.flatnonzero(~d)}
    for c in range(1, copies):
        mine = slice(c * n, (c + 1) * n)
        # a copy's vertex on a feature's repeated copy (one kept once, say) is
        # found again by place below
        uid[mine] = [0 if (c, u) in repeats else twin_uid.get((c, u), u) if u else 0
                     for u in uid[mine]]
    ports = _port_points(parts, elements, distinct, twin_uid)
    size = max(float(np.ptp(np.concatenate([xyz, ports[0]]), axis=0).max()), 1e-12)
    tol = SEAM_TOLERANCE * size
    free = uid == 0
    both = np.concatenate([ports[0], xyz])
    target = merge_targets(both, np.r_[np.ones(len(ports[0]), bool), free], tol)[len(ports[0]):]
    landed = free & (target < len(ports[0]))
    for array, value in zip((uid, port, fraction), ports[1:]):
        array[landed] = value[target[landed]]
    free &= ~landed
    seams = merge_targets(xyz, free & np.tile(border_vertices(mesh), copies), tol)
    keep = seams == np.arange(len(xyz))
    index = np.cumsum(keep) - 1
    corners = np.concatenate([mesh.corner_verts + c * n for c in range(copies)])
    sizes = np.tile(mesh.face_sizes, copies)
    placed = np.concatenate([xyz[c * n:(c + 1) * n] @ shape(c).T for c in range(copies)])
    total = np.zeros_like(placed)
    np.add.at(total, seams, placed)
    placed = total / np.bincount(seams, minlength=len(xyz))[:, None].clip(1)
    to_local = np.array(connector.matrix_world.inverted(), dtype=np.float64)
    local = placed[keep] @ to_local[:3, :3].T + to_local[:3, 3]
    data = write_polymesh(PolyMesh(local, index[seams[corners]],
                                   np.concatenate([[0], np.cumsum(sizes)])),
                          connector.data.name)
    sculpture.write_anchors(data, np.arange(int(keep.sum())), uid[keep], port[keep],
                            fraction[keep])
    connector.data = data
    sculpture.settings(collection).connector_mesh = data


def unfold(collection, made, shape=None):
    """Make the symmetry copies independent objects (appended to ``made``)
    and set the sculpture's symmetry to None; nothing to do without one.
    ``shape(c)`` (3 × 3, about the origin) moves copy c (of the group's
    elements, in their order) after its element: ``grade``'s steps."""
    shape = shape or (lambda c: np.eye(3))
    s = sculpture.settings(collection)
    elements = group(s.symmetry, s.symmetry_order)
    if len(elements) == 1:
        return
    try:
        assembly = build.gather(collection, bpy.context.evaluated_depsgraph_get())
    except AnchorError as err:
        raise JitterError(f"{collection.name} does not assemble ({err})") from None
    objects = sculpture.feature_objects(collection)  # gather's order
    parts = assembly.parts[:len(objects)]
    distinct = [distinct_copies(p.mesh.vertices, elements) for p in parts]
    twins = {}
    for c, g in enumerate(elements[1:], 1):
        turn = np.eye(4)
        turn[:3, :3] = shape(c) @ g
        for obj, copies in zip(objects, distinct):
            if not copies[c]:
                continue
            twin = features.create(features.kind_of(obj), features.get_params(obj),
                                   collection=collection)
            made.append(twin)
            twin.name = f"{obj.name} {c + 1}"
            twin.matrix_world = Matrix((turn @ np.array(obj.matrix_world)).tolist())
            twins[c, obj[sculpture.UID_PROPERTY]] = twin
    sculpture.ensure_uids(sculpture.feature_objects(collection))
    twin_uid = {key: twin[sculpture.UID_PROPERTY] for key, twin in twins.items()}
    if assembly.connector_positions is not None:
        _unfold_connector(collection, assembly, elements, distinct, twin_uid, shape)
    s.symmetry = "NONE"
    # the group welded every border that met another copy's: so do the twins
    s.weld_features = True
    bpy.context.view_layer.update()


@dataclass
class Pose:
    """What a perturbation changes: the features' placements and parameters,
    their curves' points, the connector's vertices."""
    features: list
    connector: np.ndarray
    #: per feature its location, rotation and scale as set: putting back a
    #: world matrix decomposes it, which may change a turned one's floats
    placements: list

    @classmethod
    def of(cls, collection):
        feats = []
        objects = sorted(sculpture.feature_objects(collection), key=lambda o: o.name)
        for obj in objects:
            data = rim_curve.curve_data(obj)
            points = None
            if data is not None and len(data.splines):
                points = np.empty(4 * len(data.splines[0].points))
                data.splines[0].points.foreach_get("co", points)
            feats.append((obj, obj.matrix_world.copy(), features.get_params(obj), points))
        conn = sculpture.connector_of(collection)
        co = None
        if conn is not None:
            co = np.empty(3 * len(conn.data.vertices))
            conn.data.vertices.foreach_get("co", co)
        return cls(feats, co, [_placement(obj) for obj in objects])

    def restore(self, collection):
        for (obj, _, params, points), placement in zip(self.features, self.placements):
            _place(obj, placement)
            features.set_params(obj, params)
            if points is not None:
                spline = rim_curve.curve_data(obj).splines[0]
                if len(spline.points) * 4 == len(points):
                    spline.points.foreach_set("co", points)
                    rim_curve.curve_data(obj).update_tag()
        conn = sculpture.connector_of(collection)
        if conn is not None and self.connector is not None \
                and len(self.connector) == 3 * len(conn.data.vertices):
            conn.data.vertices.foreach_set("co", self.connector)
            conn.data.update()
        bpy.context.view_layer.update()


PLACEMENT = ("location", "rotation_mode", "rotation_euler", "rotation_quaternion",
             "rotation_axis_angle", "scale")


def _placement(obj):
    return [getattr(obj, name) if name == "rotation_mode" else tuple(getattr(obj, name))
            for name in PLACEMENT]


def _place(obj, placement):
    for name, value in zip(PLACEMENT, placement):
        setattr(obj, name, value)


def _span(param, value):
    """How far ``amount`` 1 may move a parameter: its value's size, or a
    quarter of its range near zero, never more than its range."""
    width = param.max - param.min
    return min(width, max(abs(value), 0.25 * width))


def perturb(collection, pose, seed, attempt, amount):
    """Move, turn, grow and reshape the features of ``pose`` (as it holds
    them) and move the connector's free vertices, by draw ``attempt`` of
    ``seed``."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    meshes = [evaluated_feature(obj, depsgraph).mesh.vertices for obj, *_ in pose.features]
    sizes = np.array([0.5 * np.ptp(v, axis=0).max() if len(v) else 0.0 for v in meshes])
    centres = np.array([np.array(m.translation) for _, m, _, _ in pose.features])
    scale = max(float(np.ptp(np.concatenate(meshes), axis=0).max()), 1e-9)
    placement = SmoothField((seed, attempt, 0), 7, scale)(centres)
    fields = {}
    for (obj, matrix, params, _), size, centre, v in zip(pose.features, sizes, centres,
                                                          placement):
        m = np.array(matrix, dtype=np.float64)
        turn = v[TURN] * amount / SQRT3
        angle = float(np.linalg.norm(turn))
        if angle > 0.0:
            m[:3, :3] = rotation(turn, angle) @ m[:3, :3]
        m[:3, :3] *= 1.0 + 0.5 * amount * v[GROW]
        m[:3, 3] += amount * size * v[MOVE] / SQRT3
        obj.matrix_world = Matrix(m.tolist())
        changed = {}
        for param in features.kind_of(obj).params:
            if param.integer:
                continue
            if param.name not in fields:
                fields[param.name] = SmoothField(
                    (seed, attempt, zlib.crc32(param.name.encode())), 1, scale)
            value = params[param.name]
            offset = amount * _span(param, value) * fields[param.name](centre)[0, 0]
            changed[param.name] = param.clamp(value + offset)
        features.set_params(obj, changed)
    conn = sculpture.connector_of(collection)
    if conn is not None and pose.connector is not None and len(pose.connector):
        free = sculpture.read_anchors(conn.data).feature == 0
        world = np.array(conn.matrix_world, dtype=np.float64)
        co = pose.connector.reshape(-1, 3)
        xyz = co @ world[:3, :3].T + world[:3, 3]
        move = SmoothField((seed, attempt, 1), 3, scale)(xyz[free])
        step = amount * float(np.median(sizes)) / SQRT3
        local = co.copy()
        local[free] += (step * move) @ np.linalg.inv(world[:3, :3]).T
        conn.data.vertices.foreach_set("co", local.astype(np.float32).ravel())
        conn.data.update()
    bpy.context.view_layer.update()


def rejection(report, before):
    """Why a built perturbation is not kept, or None."""
    after = {k: getattr(report, k) for k in TOPOLOGY}
    if after != before:
        return "the topology changed (" + ", ".join(
            f"{k} {before[k]} → {after[k]}" for k in TOPOLOGY if before[k] != after[k]) + ")"
    if not report.printable:
        return "print checks failed: " + "; ".join(report.solid.problems if report.solid else ())
    return None


class Saved:
    """The sculpture as it was, to put back when no perturbation passes."""

    def __init__(self, collection):
        self.collection = collection
        s = sculpture.settings(collection)
        self.settings = {name: getattr(s, name) for name in (
            "symmetry", "symmetry_order", "weld_features", "last_build_ms", "last_report",
            "last_error", "last_problem", "built_from")}
        self.pose = Pose.of(collection)
        conn = sculpture.connector_of(collection)
        self.connector = (conn, conn.data) if conn is not None else None
        self.result = s.result
        self.result_data = s.result.data.copy() if s.result is not None else None

    def restore(self, made):
        for obj in made:
            curve, data = rim_curve.curve_object(obj), rim_curve.curve_data(obj)
            mesh = obj.data
            if curve is not None:
                bpy.data.objects.remove(curve)
            bpy.data.objects.remove(obj)
            for ids, item in ((bpy.data.curves, data), (bpy.data.meshes, mesh)):
                if item is not None and item.users == 0:
                    ids.remove(item)
        s = sculpture.settings(self.collection)
        if self.connector is not None:
            conn, data = self.connector
            if conn.data != data:
                swapped, conn.data = conn.data, data
                s.connector_mesh = data
                if swapped.users == 0:
                    bpy.data.meshes.remove(swapped)
        for name, value in self.settings.items():
            setattr(s, name, value)
        self.pose.restore(self.collection)
        self._restore_result(s)

    def _restore_result(self, s):
        now = s.result
        if self.result is None:
            if now is not None:
                data = now.data
                bpy.data.objects.remove(now)
                if data.users == 0:
                    bpy.data.meshes.remove(data)
            return
        built, self.result.data = self.result.data, self.result_data
        self.result_data.name = built.name
        if built.users == 0:
            bpy.data.meshes.remove(built)

    def drop(self):
        """Keep the new state: free what was saved for putting it back."""
        if self.result_data is not None and self.result_data.users == 0:
            bpy.data.meshes.remove(self.result_data)
        if self.connector is not None:
            conn, data = self.connector
            if conn.data != data and data.users == 0:
                bpy.data.meshes.remove(data)


def apply(collection, seed, amount=DEFAULT_AMOUNT, rebuild=None):
    """Unfold the sculpture's symmetry, then perturb it by ``seed`` until a
    perturbation builds valid with the topology it had; ``rebuild()`` (default
    ``build.build``) builds it and returns the ``Outcome``. Returns
    ``Jittered``; raises ``JitterError`` with the sculpture as it was."""
    problem = check_amount(amount)
    if problem:
        raise JitterError(problem)
    if seed < 0:
        raise JitterError(f"a jitter seed is a whole number from 0 up, not {seed}")
    if sculpture.connector_in_edit_mode(collection):
        raise JitterError(f"{sculpture.settings(collection).connector.name} is in Edit Mode: "
                          f"leave it (Tab) to jitter {collection.name}")
    rebuild = rebuild or (lambda: build.build(collection))
    before = topology_of(collection)
    saved = Saved(collection)
    made, rejected = [], []
    try:
        unfold(collection, made)
        pose = Pose.of(collection)
        for attempt in range(ATTEMPTS):
            if attempt:
                pose.restore(collection)
            perturb(collection, pose, seed, attempt, amount)
            try:
                outcome = rebuild()
                reason = rejection(outcome.report, before)
            except build.BuildError as err:
                reason = f"the build failed: {err}"
            if reason is None:
                saved.drop()
                return Jittered(outcome, seed, amount, attempt + 1, rejected,
                                [o.name for o in made])
            rejected.append(reason)
    except BaseException:
        saved.restore(made)
        raise
    saved.restore(made)
    raise JitterError(f"{collection.name}: none of {ATTEMPTS} perturbations with seed {seed} "
                      f"and amount {amount:g} passed; the last: {rejected[-1]}. "
                      f"{collection.name} is as it was: try a smaller amount or another seed")

