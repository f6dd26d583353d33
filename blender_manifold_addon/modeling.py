"""Modelling sculptures from a script, with the same features, connecting
tools and symmetry an artist uses in the viewport (the example sculptures in
``examples/`` are written with it).

    s = Sculpt("Ring", levels=3, thickness_mm=2.0, mm_per_unit=25.0)
    a = s.feature("dyck_disk", location=(3, 0, 0), rotation=(0, 90, 0), stub_length=0.8)
    b = s.feature("dyck_disk", location=(-3, 0, 0))
    s.band(a, "stub_1_up", b, "stub_2_down", rows=3)     # straight
    s.tube(b, "stub_1_up", a, "stub_2_down")              # curved
    s.facet([s.on_port(a, "rim", 0), s.on_port(b, "rim", 0), (0, 0, 2)])

Angles are in degrees, as in Blender's fields. Every connecting face goes into
the sculpture's one connector object; its vertices on feature ports are
anchored there, so the sheet follows when the script's caller (or ``batch
--set``) changes a feature afterwards.
"""

import math
from collections.abc import Sequence
from dataclasses import dataclass

import bpy
import numpy as np
from numpy.typing import ArrayLike
from mathutils import Euler, Matrix

from .assembly import moves as plans
from .assembly import surgery
from .assembly.connection import Connection
from .assembly.explore import Variant
from .assembly.preview import Change
from .generators import KINDS, sweep
from .model import features, sculpture, sweep_curve
from .services import connect, grade, moves
from .names import LEVELS, MM_PER_UNIT, THICKNESS_MM


@dataclass(frozen=True)
class PortVertex:
    """Vertex ``slot`` (0-based, wrapping) of a feature's port."""
    obj: bpy.types.Object
    port: str
    slot: int


class Sculpt:
    """One sculpture collection being modelled."""

    def __init__(self, name: str, *, levels: int = LEVELS, thickness_mm: float = THICKNESS_MM,
                 mm_per_unit: float = MM_PER_UNIT, symmetry: str = "NONE", order: int = 1,
                 weld_features: bool = False):
        self.collection = sculpture.new(name)
        s = sculpture.settings(self.collection)
        s.levels, s.thickness_mm, s.mm_per_unit = levels, thickness_mm, mm_per_unit
        s.symmetry, s.symmetry_order, s.weld_features = symmetry, order, weld_features
        s.live = False

    @classmethod
    def of(cls, collection: bpy.types.Collection) -> "Sculpt":
        """Go on modelling a sculpture that exists (an example's, say)."""
        self = cls.__new__(cls)
        self.collection = collection
        return self

    def feature(self, kind: str, *, name: str | None = None,
                location: Sequence[float] = (0.0, 0.0, 0.0),
                rotation: Sequence[float] = (0.0, 0.0, 0.0), matrix: ArrayLike | None = None,
                **params: float) -> bpy.types.Object:
        """A feature of ``kind`` (its name in ``generators.KINDS``); parameters
        not given keep their defaults, values outside a range are clamped.
        ``matrix`` (4×4, or 3×3 for a pure rotation about ``location``) wins
        over ``rotation`` (XYZ Euler, degrees)."""
        if kind not in KINDS:
            raise ValueError(f"unknown feature kind {kind!r}; known: {', '.join(KINDS)}")
        k = KINDS[kind]
        unknown = set(params) - {p.name for p in k.params}
        if unknown:
            raise ValueError(f"{kind} has no parameter {', '.join(sorted(unknown))}")
        values = {n: k.param(n).clamp(v) for n, v in params.items()}
        obj = features.create(k, values, location=location, collection=self.collection)
        if name:
            obj.name = name
        if matrix is not None:
            m = Matrix(np.asarray(matrix, dtype=np.float64).tolist())
            if len(m) == 3:
                m = m.to_4x4()
                m.translation = location
            obj.matrix_world = m
        else:
            obj.rotation_euler = Euler([math.radians(a) for a in rotation], "XYZ")
        return obj

    def sweep(self, curve_points: ArrayLike, *, cyclic: bool = False,
              tilt: ArrayLike | None = None, radius: ArrayLike | None = None,
              profile: str = "ribbon", **options: object) -> bpy.types.Object:
        """A sweep along a poly curve through ``curve_points`` ((n, 3), in the
        sweep's own space), closed if ``cyclic``, with the curve's ``tilt``
        (radians) and ``radius`` at each point; ``profile`` "ribbon" or
        "tube"; the other sweep parameters (``twist``, ``width``, ... as
        kind values, radians for angles) and ``feature``'s placement options
        as keywords. Refuses, naming where, a path the sweep cannot follow."""
        profiles = {"ribbon": sweep.RIBBON, "tube": sweep.TUBE}
        if profile not in profiles:
            raise ValueError(f"unknown profile {profile!r}; known: {', '.join(profiles)}")
        obj = self.feature("sweep", profile=profiles[profile], **options)
        path = sweep.Path(curve_points, cyclic, tilt, radius)
        sweep_curve.write(sweep_curve.curve_data(obj), path.points, cyclic, path.tilt,
                          path.radius)
        found = features.errors(obj)
        if found:  # leave nothing of the refused sweep behind
            curve, data, mesh = (sweep_curve.curve_object(obj), sweep_curve.curve_data(obj),
                                 obj.data)
            for item, store in ((curve, bpy.data.objects), (obj, bpy.data.objects),
                                (data, bpy.data.curves), (mesh, bpy.data.meshes)):
                if item is not None:
                    store.remove(item)
            raise ValueError("; ".join(found))
        return obj

    def update(self) -> None:
        """Let Blender evaluate moved or changed features before reading ports."""
        bpy.context.view_layer.update()

    def port_length(self, obj: bpy.types.Object, port: str) -> int:
        """How many vertices the port has now."""
        self.update()
        return len(connect.port_loop(obj, connect.port_number(obj, port),
                                     bpy.context.evaluated_depsgraph_get()))

    def port_points(self, obj: bpy.types.Object, port: str) -> np.ndarray:
        """World positions of a port's vertices, in port order."""
        self.update()
        return connect.port_loop(obj, connect.port_number(obj, port),
                                 bpy.context.evaluated_depsgraph_get())

    def port_direction(self, obj: bpy.types.Object, port: str) -> np.ndarray:
        """The unit way out of the feature through a port (its loop's normal)."""
        self.update()
        return connect.port_end(obj, connect.port_number(obj, port),
                                bpy.context.evaluated_depsgraph_get())[1]

    def band(self, obj_a: bpy.types.Object, port_a: str, obj_b: bpy.types.Object, port_b: str,
             **options: object) -> np.ndarray:
        """A band of faces from one port to another (see ``connect.add_band``:
        ``twist``, ``reverse``, ``arc_a``/``arc_b``, ``rows``)."""
        self.update()
        return connect.add_band(self.collection, obj_a, port_a, obj_b, port_b, **options)

    def tube(self, obj_a: bpy.types.Object, port_a: str, obj_b: bpy.types.Object, port_b: str,
             **options: object) -> np.ndarray:
        """A curved tube between two ports of equal length, leaving and entering
        each along its way out of its feature (see ``connect.add_tube``:
        ``out_a``/``out_b``, ``rows``, ``row_length``)."""
        self.update()
        return connect.add_tube(self.collection, obj_a, port_a, obj_b, port_b, **options)

    @staticmethod
    def on_port(obj: bpy.types.Object, port: str, slot: int) -> PortVertex:
        return PortVertex(obj, port, slot)

    def patch(self, points: Sequence[Sequence[float] | PortVertex],
              faces: Sequence[Sequence[int]]) -> np.ndarray:
        """Connecting faces over ``points``: each a world position (a free
        vertex) or a ``PortVertex`` (anchored). ``faces`` index ``points``.
        Returns the connector indices of the points."""
        self.update()
        depsgraph = bpy.context.evaluated_depsgraph_get()
        sculpture.ensure_uids(sculpture.feature_objects(self.collection))
        loops = {}
        xyz = np.empty((len(points), 3))
        anchors = np.zeros((len(points), 3))
        for i, p in enumerate(points):
            if isinstance(p, PortVertex):
                key = (p.obj.name, p.port)
                if key not in loops:
                    number = connect.port_number(p.obj, p.port)
                    loops[key] = number, connect.port_loop(p.obj, number, depsgraph)
                number, loop = loops[key]
                slot = p.slot % len(loop)
                xyz[i] = loop[slot]
                anchors[i] = p.obj[sculpture.UID_PROPERTY], number, slot / len(loop)
            else:
                xyz[i] = p
        connector = sculpture.settings(self.collection).connector
        return connect.append_faces(connector, xyz, faces,
                                    (anchors[:, 0].astype(np.int64), anchors[:, 1].astype(np.int64),
                                     anchors[:, 2]))

    def grade(self, scale: float, turn: float = 0.0) -> "grade.Graded":
        """Graded symmetry breaking (``grade``): the symmetry copies made
        independent, copy k scaled by ``scale``**k about the origin and turned
        by k·``turn`` degrees about z; builds the sculpture to check it keeps
        (raises ``grade.GradeError`` if not). Returns ``grade.Graded``."""
        self.update()
        return grade.apply(self.collection, scale, turn)

    def facet(self, points: Sequence[Sequence[float] | PortVertex]) -> np.ndarray:
        """One n-sided connecting face."""
        return self.patch(points, [list(range(len(points)))])

    def _surgery(self, make):
        """Make the cut ``make(connector mesh, its anchored vertices)`` gives in
        the connector; returns
        what it did to the topology (``preview.Change``), foreseen before."""
        self.update()
        sheet = sculpture.connector_sheet(self.collection)
        if sheet is None:
            raise surgery.SurgeryError(f"{self.collection.name} has no connector faces")
        cut = make(sheet[0], sheet[1].feature != 0)
        change = connect.preview(self.collection, surgery.cut_sheet(sheet, cut))
        connect.cut_connector(self.collection, cut)
        return change

    def add_handle(self, faces_a: Sequence[int], faces_b: Sequence[int], side_a: int = 1,
                   side_b: int = 1, rows: int | None = None) -> Change:
        """A tube from the patch of connector faces ``faces_a`` to ``faces_b``,
        leaving each along its normal on side +1 or -1: from the same side a
        handle, from opposite sides Dyck's loop (``assembly.surgery.handle``)."""
        if min(faces_a) > min(faces_b):  # the surgery takes the patches lowest face first
            side_a, side_b = side_b, side_a
        return self._surgery(lambda mesh, anchored: surgery.handle(
            mesh, [*faces_a, *faces_b], side_a, side_b, rows, anchored))

    def split_tunnel(self, faces_a: Sequence[int], faces_b: Sequence[int],
                     rows: int | None = None) -> Change:
        """A tube straight across from the patch ``faces_a`` to ``faces_b``,
        which face each other across a tunnel: it splits into two branches."""
        return self._surgery(lambda mesh, anchored: surgery.split(
            mesh, [*faces_a, *faces_b], rows, anchored))

    def punch_hole(self, faces: Sequence[int], width: float = 0.3) -> Change:
        """Open the patch of connector ``faces`` into a new rim with a strip of quads."""
        return self._surgery(lambda mesh, anchored: surgery.hole(mesh, faces, width, anchored))

    def grow_funnel(self, faces: Sequence[int], side: int = 1, length: float = 1.0,
                    flare: float = 0.5) -> Change:
        """Grow the patch of connector ``faces`` into a funnel ending in a rim."""
        return self._surgery(lambda mesh, anchored: surgery.funnel(mesh, faces, side, length,
                                                                   flare, anchored))

    def grow_bulb(self, faces: Sequence[int], side: int = 1, length: float = 1.0,
                  radius: float = 1.5) -> Change:
        """Grow the patch of connector ``faces`` into a closed bulb."""
        return self._surgery(lambda mesh, anchored: surgery.bulb(mesh, faces, side, length,
                                                                 radius, anchored))

    # ------------------------------------------------ two-sided → single-sided moves
    # Each makes its change and returns what it did to the topology
    # (``assembly.preview.Change``), known before it was made.

    def connections(self) -> list[Connection]:
        """The recorded bands and tubes (``assembly.connection.Connection``)."""
        return moves.scene_of(self.collection).connections

    def _move(self, make):
        self.update()
        edit, change = moves.predict(self.collection, make)
        moves.apply(self.collection, edit)
        return change

    def flip_end(self, obj: bpy.types.Object, port: str, target: str | None = None) -> Change:
        """Re-route the band or tube end at ``obj``'s ``port`` to the port
        ``target`` on the other side of its sheet (the nearest by default)."""
        cid, which = moves.connection_at(self.collection, obj, port)
        return self._move(lambda scene: plans.flip_end(scene, cid, which, target))

    def swap_rim_for_moebius(self, rim: bpy.types.Object, **shape: float) -> Change:
        """A Möbius rim instead of ``rim``, the wall hung from it; ``shape``
        is ``assembly.moves.RimShape``'s (size, stretch, undulation, lift,
        bridge, rows, notch_depth)."""
        uid = rim[sculpture.UID_PROPERTY]
        return self._move(lambda scene: plans.swap_rim(scene, uid, plans.RimShape(**shape)))

    def insert_dyck_disk(self, obj: bpy.types.Object, port: str, scale: float = 1.0,
                         name: str = "Dyck Disk") -> Change:
        """A Dyck disk (named ``name``) into the middle of the tube that ends at
        ``obj``'s ``port``."""
        cid, _ = moves.connection_at(self.collection, obj, port)
        return self._move(lambda scene: plans.insert_dyck_disk(scene, cid, scale, name))

    def single_sided_moves(self, view: ArrayLike | None = None) -> list[plans.Candidate]:
        """The moves that would make the sculpture single-sided
        (``assembly.moves.Candidate``), furthest back along ``view`` first."""
        self.update()
        return plans.single_sided_moves(moves.scene_of(self.collection), view)

    def explore(self) -> tuple[list[Variant], dict[tuple, list[int]]]:
        """(variants, groups) of the connections' choices (``assembly.explore``)."""
        self.update()
        _, found, groups = moves.explore(self.collection)
        return found, groups

    def apply_variant(self, number: int) -> Change:
        self.update()
        return moves.apply_variant(self.collection, number)
