"""Print checks on a thickened solid: our own proof that it is printable.

Each check is one small function (``shells``, ``walls``, ``slow_checks``). Our
proof decides whether a build is printable; manifold3d, a library nobody here
wrote, referees it before a file leaves (``refereeing``), and only confirms
that the solid is closed.

The proof comes in two parts, so that a live rebuild never waits for the
slow one: ``quick_checks`` (watertightness, shells, volume, folds, walls:
milliseconds once the build plan is warm) gives a ``Report`` marked
``pending`` and the ``SlowChecks`` still to run (points that fall together as
float32, and the self-intersection test), which touch only arrays and so may
run on another thread; ``finish`` merges their ``Verdict`` into the report.
This module is the entry: the report and the order the checks run in."""

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from . import memo
from .check_wording import Wording
from .shells import (expected_shells, face_products, nesting_problem, shell_structure,
                     watertight_problem)
from .slow_checks import SlowChecks, Verdict, patch_block
from .subdivide import Level
from .thicken import Solid
from .topology import Topology
from .walls import float32_problem, fold_report, wall_report, wall_size_problem


@dataclass
class Report:
    valid: bool
    problems: list
    manifold: str
    volume: float
    area: float
    bbox: list
    genus: int
    expected_genus: int | None
    shells: list
    folds: dict
    self_intersections: dict
    min_wall: dict
    #: surface faces worth showing to the artist (folded or intersecting)
    bad_surface_faces: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    #: the slow checks have not reported yet (``valid`` is then False)
    pending: bool = False
    #: our proof that the faces close up into consistently oriented shells on
    #: points finite as float32: what manifold3d, the referee, is asked to confirm
    watertight: bool = False
    #: both verdicts, where manifold3d's differs from ``watertight`` (``refereeing``)
    disagreement: str = ""

    def as_dict(self) -> dict:
        return {"valid": self.valid, "pending": self.pending, "problems": self.problems,
                "manifold": self.manifold,
                "volume": self.volume, "area": self.area, "bbox": self.bbox,
                "genus": self.genus, "expected_genus": self.expected_genus,
                "shells": self.shells, "folds": self.folds,
                "self_intersections": self.self_intersections, "min_wall": self.min_wall,
                "watertight": self.watertight, "disagreement": self.disagreement}


#: manifold3d's verdict until the referee has answered
CHECKING = "checking"

#: the thinnest wall allowed, as a fraction of the thickness asked for
MIN_WALL = 0.5


def finish(report: Report, verdict: Verdict) -> Report:
    """``report`` of ``quick_checks`` with the slow checks' ``verdict`` in it:
    our proof's whole verdict (manifold3d's comes apart, ``refereeing``)."""
    problems = report.problems + verdict.problems + verdict.intersection_problems
    return replace(report, valid=not problems, pending=False, problems=problems,
                   self_intersections=verdict.self_intersections,
                   bad_surface_faces=np.unique(np.concatenate(
                       [report.bad_surface_faces, verdict.bad_surface_faces])))


def quick_checks(solid: Solid, surface: Level, topology: Topology, *,
                 levels: int | None = None, intersections: bool = True,
                 min_wall: float = MIN_WALL, progress: Callable[[str, float], None] | None = None,
                 say: Wording = Wording()) -> tuple[Report, SlowChecks]:
    """The checks of ``solid``, built from the ``surface`` of the control mesh
    classified as ``topology``, that take milliseconds on a warm build plan,
    as a ``Report`` marked pending, and the ``SlowChecks`` still to run.
    Knowing ``levels`` (the subdivision steps) lets the self-intersection test
    clear whole patches of the surface at once. A wall thinner than
    ``min_wall`` times the solid's thickness fails. ``say`` words the
    problems' sizes and places."""
    positions, he, sides = surface.positions, surface.he, surface.sides
    problems = []
    mesh = solid.mesh
    # int32 halves what is held while manifold3d runs, at the checks' peak
    triangles = memo.cached(
        he, "triangles", (mesh.corner_verts, mesh.face_offsets),
        lambda: mesh.triangles(np.int32 if mesh.n_vertices < 2 ** 31 else np.int64))
    if progress:
        progress("checking watertightness", 0.0)
    # only the faces decide it: proved once per build plan
    closed = memo.cached(he, "watertight", (mesh.corner_verts, mesh.face_offsets),
                         lambda: [watertight_problem(mesh)])[0]
    if closed:
        problems.append(closed)
    with np.errstate(over="ignore"):  # beyond float32 is infinite there
        finite = bool(np.isfinite(np.asarray(mesh.vertices, dtype=np.float32)).all())
    for problem in (wall_size_problem(positions, solid.thickness, say),
                    float32_problem(mesh.vertices, solid.thickness, say)):
        if problem:
            problems.append(problem)

    shells = []
    expected = expected_shells(topology)
    label, comp_of_shell, shell_genus = memo.cached(
        he, "shells", (solid.source_face, solid.sheet, mesh.corner_verts, surface.control_face,
                       topology), lambda: shell_structure(solid, surface, topology, expected))
    face_area2, six, area2, flat = face_products(mesh, triangles)
    volumes = np.bincount(label, weights=six, minlength=len(comp_of_shell)) / 6.0
    genus = int(shell_genus.sum())
    for ci, (count, g) in enumerate(expected):
        own = np.flatnonzero(comp_of_shell == ci)
        vols = volumes[own]
        gens = [int(x) if x.is_integer() else x for x in shell_genus[own].tolist()]
        shells.append({"component": ci, "volumes": vols.tolist(), "genus": gens})
        if any(x != g for x in gens):
            problems.append(f"surface component {ci}: shell genus {gens}, expected {g}")
        problem = nesting_problem(vols, say)
        if problem:
            problems.append(f"surface component {ci} {problem}")

    if flat:
        problems.append(f"{flat} triangles have zero area as written (in float32)")

    surface_area = solid.surface_area
    if progress:
        progress("checking folds", 0.4)
    folds, folded = fold_report(solid, positions, he, surface_area, face_area2)
    if folds["count"]:
        w = folds["worst"]
        problems.append(f"{folds['count']} offset faces turn over, on "
                        f"{say.faces(surface, folded)}: the tightest bend among them, near "
                        f"{say.vertex(surface, w['vertex'])}, has a radius of about "
                        f"{say.length(w['radius'])} (from the turn of the vertex normals), "
                        f"against a half thickness of {say.length(w['half_thickness'])}")
    wall = wall_report(solid, he, surface_area, sides)
    wall["threshold"] = min_wall * solid.thickness
    if wall["value"] < wall["threshold"]:
        problems.append(f"the thinnest wall, {say.length(wall['value'])} "
                        f"near {say.vertex(surface, wall['vertex'])}, is under {min_wall:g} of "
                        f"the {say.length(solid.thickness)} asked for "
                        f"({say.length(wall['threshold'])})")

    # per coordinate: several times faster than along axis 0 of (V, 3)
    lo = [float(mesh.vertices[:, k].min()) for k in range(3)]
    hi = [float(mesh.vertices[:, k].max()) for k in range(3)]
    exp_genus = sum(c * g for c, g in expected) if len(expected) else None
    report = Report(valid=False, problems=problems, manifold=CHECKING,
                    volume=float(volumes.sum()), area=float(area2.sum() / 2), bbox=[lo, hi],
                    genus=genus, expected_genus=exp_genus, shells=shells, folds=folds,
                    self_intersections={"count": None, "pairs": []}, min_wall=wall,
                    bad_surface_faces=np.asarray(folds["faces"], dtype=np.int64), pending=True,
                    watertight=closed is None and finite)
    block = None if levels is None else patch_block(surface, levels)
    return report, SlowChecks(solid, surface, he, sides, triangles, label, block, intersections,
                              report.watertight, say)
