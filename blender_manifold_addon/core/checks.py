"""Print checks on a thickened solid.

manifold3d confirms that every half-edge has an opposite, but not outward
orientation, folds or self-intersections, so those are checked here. Each
check is one small function; ``check_solid`` runs them all and collects a
``Report``.

The checks come in two parts, so that a live rebuild never waits for the
slow one: ``quick_checks`` (our own watertightness proof, shells, volume,
folds, walls: milliseconds once the build plan is warm) gives a ``Report``
marked ``pending`` and the ``SlowChecks`` still to run (manifold3d, points
that fall together as float32, and the self-intersection test), which touch
only arrays and so may run on another thread; ``finish`` merges their
``Verdict`` into the report."""

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace

import numpy as np

from . import memo
from .errors import listing
from .graph import relabel
from .intersect import corner_coordinates, self_intersections, triangle_normals
from .mesh import HalfEdges, PolyMesh
from .referee import UNCHECKED, in_process
from .subdivide import Level
from .patch_layout import patches
from .thicken import Solid
from .topology import Topology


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

    def as_dict(self) -> dict:
        return {"valid": self.valid, "pending": self.pending, "problems": self.problems,
                "manifold": self.manifold,
                "volume": self.volume, "area": self.area, "bbox": self.bbox,
                "genus": self.genus, "expected_genus": self.expected_genus,
                "shells": self.shells, "folds": self.folds,
                "self_intersections": self.self_intersections, "min_wall": self.min_wall}


#: manifold3d's verdict while the slow checks run
CHECKING = "checking"


class Wording:
    """How check messages say sizes and places. This one says them as the core
    knows them: in model units, at indices of the subdivided surface (the last
    level, not the input's); a caller that knows more (Blender: the artist's
    objects, millimetres) passes its own. ``surface`` is a ``subdivide.Level``.
    The slow checks word theirs on the thread they run on."""

    def length(self, value: float) -> str:
        return f"{value:.4g}"

    def volume(self, value: float) -> str:
        return f"{value:.6g}"

    def vertex(self, surface: Level, vertex: int) -> str:
        return f"subdivided-surface vertex {vertex}"

    def faces(self, surface: Level, faces: np.ndarray) -> str:
        return f"subdivided-surface faces {listing(np.unique(faces))}"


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


def watertight_problem(mesh: PolyMesh) -> str | None:
    """Why the faces of ``mesh`` do not close up into consistently oriented
    shells, or None: the proof is that every directed edge (a, b) occurs
    once and its opposite (b, a) occurs too, so each edge has exactly two
    faces, which run along it in opposite directions."""
    a = mesh.corner_verts.astype(np.int64)
    b = a[mesh.next_corner()]
    n = np.int64(mesh.n_vertices)
    keys = np.sort(a * n + b)
    twice = int(np.count_nonzero(keys[1:] == keys[:-1]))
    if twice:
        return (f"{twice} edges of the solid are used twice in the same direction: its "
                f"faces are not consistently oriented")
    # the keys are distinct now, and so are their opposites: the edges are
    # closed under reversal exactly when both sort alike (a search of each
    # opposite among the keys took ten times as long)
    opposite = np.sort(b * n + a)
    if not np.array_equal(opposite, keys):
        open_edges = len(keys) - len(np.intersect1d(keys, opposite, assume_unique=True))
        return f"{open_edges} edges of the solid have one face only: it is not closed"
    return None


#: faces ``face_products`` works on at a time: a block's triangle corners stay
#: in the cache (at level 3 the whole torus's are 28 MB)
FACE_BLOCK = 16384


def face_products(mesh: PolyMesh, triangles: np.ndarray, block: int | None = None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Per face of ``mesh``, summed over its fan ``triangles`` (in face
    order): twice its vector area (3, F), six times the signed volume it
    spans with the origin, and twice its area; and how many triangles have
    no area. Faces go ``block`` at a time (default ``FACE_BLOCK``)."""
    n_f = mesh.n_faces
    tri_end = np.cumsum(mesh.face_sizes - 2)
    quads = mesh.is_uniform(4)
    columns = [np.ascontiguousarray(mesh.vertices[:, k]) for k in range(3)]
    vector, six, area = np.empty((3, n_f)), np.empty(n_f), np.empty(n_f)
    flat = 0
    size = block or FACE_BLOCK
    for lo in range(0, n_f, size):
        hi = min(lo + size, n_f)
        first = tri_end[lo - 1] if lo else 0
        p = corner_coordinates(mesh.vertices, triangles[first:tri_end[hi - 1]], columns)
        cross, area2 = triangle_normals(p)
        flat += int(np.count_nonzero(area2 == 0))
        volume = p[0][0] * cross[0] + p[0][1] * cross[1] + p[0][2] * cross[2]
        if quads:  # two triangles per face: add neighbours instead of a reduceat
            vector[:, lo:hi] = cross[:, 0::2] + cross[:, 1::2]
            six[lo:hi], area[lo:hi] = volume[0::2] + volume[1::2], area2[0::2] + area2[1::2]
            continue
        starts = np.r_[first, tri_end[lo:hi - 1]] - first
        vector[:, lo:hi] = np.add.reduceat(cross, starts, axis=1)
        six[lo:hi], area[lo:hi] = np.add.reduceat(volume, starts), np.add.reduceat(area2, starts)
    return vector, six, area, flat


def folded_faces(solid: Solid, surface_area: np.ndarray, face_area2: np.ndarray) -> np.ndarray:
    """Surface faces whose offset copy turned over: its normal (from the
    solid faces' doubled vector areas ``face_area2``, (3, F)) no longer
    points the way of the surface face it was offset from."""
    sheet_faces = np.flatnonzero(solid.sheet != 0)
    expected = np.take(surface_area, solid.source_face[sheet_faces], axis=0) \
        * solid.sheet[sheet_faces, None]
    dot = np.einsum("ki,ik->i", np.take(face_area2, sheet_faces, axis=1), expected)
    return np.unique(solid.source_face[sheet_faces[dot <= 0]])


def curvature_radius(positions: np.ndarray, he: HalfEdges, normals: np.ndarray) -> np.ndarray:
    """Per vertex, the smallest radius of curvature along its edges, estimated
    from the turn of the (sign-free) vertex normal over the edge length."""
    a, b = he.edge_verts[:, 0], he.edge_verts[:, 1]
    cos = np.abs(np.einsum("ij,ij->i", normals[a], normals[b]))
    angle = np.arccos(np.clip(cos, -1.0, 1.0))
    length = np.linalg.norm(positions[a] - positions[b], axis=1)
    kappa = angle / np.maximum(length, 1e-300)
    k_v = np.zeros(len(positions))
    np.maximum.at(k_v, a, kappa)
    np.maximum.at(k_v, b, kappa)
    with np.errstate(divide="ignore"):
        return 1.0 / k_v


def fold_report(solid: Solid, positions: np.ndarray, he: HalfEdges, surface_area: np.ndarray,
                face_area2: np.ndarray) -> tuple[dict, np.ndarray]:
    """The JSON of the fold check, and every folded surface face."""
    faces = folded_faces(solid, surface_area, face_area2)
    out = {"count": int(len(faces)), "faces": faces[:100].tolist()}
    if len(faces):
        radius = curvature_radius(positions, he, solid.normals)
        # the tightest bend among the folded faces' corners says how much
        folded = np.zeros(he.n_faces, dtype=bool)
        folded[faces] = True
        verts = he.vert[folded[he.face]]
        worst = verts[np.argmin(radius[verts])]
        out["worst"] = {"vertex": int(worst), "radius": float(radius[worst]),
                        "half_thickness": float(0.5 * solid.thickness),
                        "ratio": float(0.5 * solid.thickness / radius[worst])}
    return out, faces


def wall_report(solid: Solid, he: HalfEdges, surface_area: np.ndarray, sides: np.ndarray) -> dict:
    """Thinnest wall: the distance between a vertex's two offset points,
    measured along each of its faces' normals."""
    a = surface_area
    inv = 1.0 / np.maximum(np.sqrt(a[:, 0] ** 2 + a[:, 1] ** 2 + a[:, 2] ** 2), 1e-300)
    points = solid.mesh.vertices
    quads = he.quads
    wall = np.zeros(he.n_halfedges)
    # per coordinate: contiguous gathers instead of rows of (n, 3) arrays
    for k in range(3):
        gap = np.take(points[0::2, k] - points[1::2, k], he.vert)
        unit = a[:, k] * inv
        gap *= np.repeat(unit, 4) if quads else np.take(unit, he.face)
        wall += gap
    wall *= sides
    i = int(np.argmin(wall))
    return {"value": float(wall[i]), "vertex": int(he.vert[i]), "target": float(solid.thickness)}


def expected_shells(topology: Topology) -> list[tuple[int, int]]:
    """Per surface component: (number of shells, genus of each shell). A
    component with a border or a single side thickens to one shell of genus
    1 - χ; a closed two-sided one to an outer and an inner shell of its genus."""
    return [(1, 1 - c.euler) if (c.borders or c.sides == 1) else (2, c.genus)
            for c in topology.components]


def nesting_problem(volumes: np.ndarray, say: Wording = Wording()) -> str | None:
    """Why the shells of one surface component, of these signed volumes, are
    not one wall, or None: the larger shell must enclose positive volume and
    the inner one of a closed two-sided surface, the cavity, negative. A wall
    thicker than the model turns the inner sheet inside out through the
    centre, and it encloses positive volume too (winding number 2)."""
    order = np.argsort(-np.abs(volumes))
    if volumes[order[0]] <= 0:
        return f"is inside out (volume {say.volume(volumes.sum())})"
    if len(volumes) > 1 and volumes[order[1]] >= 0:
        return (f"has an inner shell of positive volume ({say.volume(volumes[order[1]])}), not a "
                f"cavity: the wall is thicker than the model there")
    return None


#: the coarsest float32 step (STL's and Blender's precision) allowed, as a
#: fraction of the wall
FLOAT32_STEP = 1e-3


def float32_problem(points: np.ndarray, thickness: float, say: Wording = Wording()) -> str | None:
    """Why float32 cannot hold a wall of ``thickness`` among ``points``, or
    None: its step at the largest coordinate must be under ``FLOAT32_STEP``
    of the wall, or the written file is not the solid checked."""
    reach = float(np.abs(points).max())
    step = float(np.spacing(np.float32(reach)))
    if step <= FLOAT32_STEP * thickness:
        return None
    return (f"coordinates reach {say.length(reach)}, where float32 (the precision of STL) "
            f"steps by {say.length(step)}, more than {FLOAT32_STEP:g} of the wall "
            f"{say.length(thickness)}: move the model nearer the origin")


def wall_size_problem(positions: np.ndarray, thickness: float,
                      say: Wording = Wording()) -> str | None:
    """Why a wall of ``thickness`` cannot be built around the surface at
    ``positions``, or None: one at least as thick as the model is wide has
    offsets that swallow the model's own shape (its points collapse and
    overlap), whatever the other checks make of it."""
    # per coordinate: several times faster than along axis 0 of (V, 3)
    extent = max(float(np.ptp(positions[:, k])) for k in range(3)) if len(positions) else 0.0
    if thickness < extent:
        return None
    return (f"the wall, {say.length(thickness)} thick, is as thick as the whole model is "
            f"wide ({say.length(extent)}): scale the model up or make the wall thinner")


#: odd 64-bit multipliers (from splitmix64) that mix a point's three float32 words
_MIX = np.array([0x9E3779B97F4A7C15, 0xBF58476D1CE4E5B9, 0x94D049BB133111EB], dtype=np.uint64)


def coinciding_points_problem(points: np.ndarray) -> str | None:
    """Why the solid's points, as float32 writes them, are not the solid
    checked, or None: two distinct points that round to the same float32
    point are one point in an STL, which has no indices, so the faces the
    checks proved closed are not the file's."""
    p32 = np.ascontiguousarray(points, dtype=np.float32) + np.float32(0.0)  # -0.0 is 0.0
    bits = p32.view(np.uint32)
    # equal points have equal hashes of their three words: sorting the hashes
    # (a plain sort, twenty times a lexsort's speed) leaves the few points to
    # compare whole. A hash of all three, as points mirrored in a plane share
    # the other two (half of a torus's share x and y)
    words = bits.astype(np.uint64)
    hashed = words[:, 0] * _MIX[0] + words[:, 1] * _MIX[1] + words[:, 2] * _MIX[2]
    s = np.sort(hashed)
    twice = s[1:][s[1:] == s[:-1]]
    if not len(twice):
        return None
    candidates = bits[np.isin(hashed, twice)]
    # sorted by their bits, equal points are neighbours
    ordered = candidates[np.lexsort(candidates.T[::-1])]
    clash = int(np.count_nonzero((ordered[1:] == ordered[:-1]).all(axis=1)))
    if not clash:
        return None
    return (f"{clash} points of the solid fall on another point as float32 (the precision of "
            f"STL), so the file would not be the solid checked: the wall is too thick or the "
            f"model too small for it")


def shell_labels(solid: Solid, surface: Level, topology: Topology,
                 expected: list[tuple[int, int]]) -> tuple[np.ndarray, np.ndarray]:
    """Shell of every solid face, as the construction made them: one per
    surface component, two (outer and inner) for a closed two-sided one.
    Returns (label per face, surface component per shell). The genus and
    volume checks catch a construction that went wrong; manifold3d confirms
    the shells are closed."""
    control = surface.control_face[solid.source_face]
    comp = topology.face_component[control]
    two = np.array([count == 2 for count, _ in expected], dtype=bool)
    # the copy as stored of a face wound against its component lies on the inner shell
    inner = (solid.sheet < 0) ^ topology.face_flip[control]
    label, n = relabel(2 * comp + (two[comp] & inner))
    comp_of_shell = np.zeros(n, dtype=np.int64)
    comp_of_shell[label] = comp
    return label, comp_of_shell


def shell_genera(mesh: PolyMesh, label: np.ndarray, n: int) -> np.ndarray:
    """Genus of each closed shell from its Euler characteristic; in a closed
    surface every edge has two corners, so E = corners / 2."""
    corner_label = np.repeat(label, mesh.face_sizes)
    vertex_label = np.zeros(mesh.n_vertices, dtype=np.int64)
    vertex_label[mesh.corner_verts] = corner_label
    v = np.bincount(vertex_label, minlength=n)
    f = np.bincount(label, minlength=n)
    e2 = np.bincount(corner_label, minlength=n)
    return (2 - (v - e2 / 2 + f)) / 2


def shell_structure(solid: Solid, surface: Level, topology: Topology,
                    expected: list[tuple[int, int]]
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``shell_labels`` and the genus of each shell."""
    label, comp_of_shell = shell_labels(solid, surface, topology, expected)
    return label, comp_of_shell, shell_genera(solid.mesh, label, len(comp_of_shell))


#: patches for the self-intersection test are faces of the level at most
#: this many subdivision steps before the last
PATCH_STEPS = 3


def patch_block(surface: Level, levels: int) -> int:
    """Surface faces per patch: 4^j for the faces of the level j steps back,
    which must be quads (so not the control mesh's unless all of them are)."""
    quads = np.all(np.bincount(surface.control_face) == 4 ** levels)
    return 4 ** min(levels if quads else max(levels - 1, 0), PATCH_STEPS)


#: the thinnest wall allowed, as a fraction of the thickness asked for
MIN_WALL = 0.5


@dataclass
class Verdict:
    """What the slow checks found."""
    manifold: str
    #: manifold3d's problem (listed first: a solid it rejects makes the rest
    #: moot) and the self-intersection test's
    manifold_problems: list
    intersection_problems: list
    self_intersections: dict
    bad_surface_faces: np.ndarray


@dataclass
class SlowChecks:
    """manifold3d's verdict and the self-intersection test of one solid.
    ``run`` reads only arrays (never changing them): it may run on a worker
    thread while the next build goes on. numpy lets other threads run
    between and within its steps; manifold3d holds the GIL while it works,
    so a worker passes ``referee.ask`` to have a helper process run it."""
    solid: Solid
    surface: Level
    he: HalfEdges
    sides: np.ndarray
    triangles: np.ndarray
    #: the shell of each face of the solid (``shell_labels``)
    shell: np.ndarray
    #: surface faces per patch of the self-intersection test (``patch_block``),
    #: or None to test triangle against triangle
    block: int | None
    intersections: bool
    say: Wording = field(default_factory=Wording)

    def run(self, ask: Callable[[np.ndarray, np.ndarray], str] = in_process) -> Verdict:
        """The verdict, manifold3d's status of each piece given by ``ask``
        (``manifold_status``)."""
        mesh = self.solid.mesh
        problems, found = [], []
        # the points as float32 writes them, once for both checks that read them so
        points = np.ascontiguousarray(mesh.vertices, dtype=np.float32)
        # asked only when manifold3d runs; the triangles are fans in face order
        status = manifold_status(points, self.triangles, self.he,
                                 lambda: np.repeat(self.shell, mesh.face_sizes - 2), ask)
        if status == UNCHECKED:
            problems.append("watertightness unchecked: manifold3d is not installed "
                            "(pip install manifold3d)")
        elif status != "NoError":
            problems.append(f"manifold3d rejects the solid: {status}")
        coinciding = coinciding_points_problem(points)
        if coinciding:
            problems.append(coinciding)
        inter = {"count": None, "pairs": []}
        bad = np.zeros(0, np.int64)
        if self.intersections:
            groups = None
            if self.block is not None and status == "NoError":
                groups = patches(self.solid, self.he, self.sides, self.block)
            # the triangles' corners and normals are made here, after manifold3d: held
            # while it ran they added 40 MB (level 3 torus) to its peak
            pairs = self_intersections(mesh.vertices, self.triangles, patches=groups)
            tri_face = np.searchsorted(np.cumsum(mesh.face_sizes - 2), pairs, side="right")
            src = self.solid.source_face[tri_face].reshape(-1, 2)
            inter = {"count": int(len(pairs)), "pairs": src[:20].tolist()}
            if len(pairs):
                found.append(f"{len(pairs)} pairs of triangles intersect, offsets of "
                             f"{self.say.faces(self.surface, src.ravel())}")
                bad = src.ravel()
        return Verdict(status, problems, found, inter, bad)


def finish(report: Report, verdict: Verdict) -> Report:
    """``report`` of ``quick_checks`` with the slow checks' ``verdict`` in it."""
    problems = verdict.manifold_problems + report.problems + verdict.intersection_problems
    return replace(report, valid=not problems, pending=False, problems=problems,
                   manifold=verdict.manifold, self_intersections=verdict.self_intersections,
                   bad_surface_faces=np.unique(np.concatenate(
                       [report.bad_surface_faces, verdict.bad_surface_faces])))


def quick_checks(solid: Solid, surface: Level, topology: Topology, *,
                 levels: int | None = None, intersections: bool = True,
                 min_wall: float = MIN_WALL, progress: Callable[[str, float], None] | None = None,
                 say: Wording = Wording()) -> tuple[Report, SlowChecks]:
    """The checks that take milliseconds on a warm build plan, as a ``Report``
    marked pending, and the ``SlowChecks`` still to run (arguments as
    ``check_solid``'s)."""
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
                    bad_surface_faces=np.asarray(folds["faces"], dtype=np.int64), pending=True)
    block = None if levels is None else patch_block(surface, levels)
    return report, SlowChecks(solid, surface, he, sides, triangles, label, block, intersections,
                              say)


def check_solid(solid: Solid, surface: Level, topology: Topology, *,
                levels: int | None = None, intersections: bool = True,
                min_wall: float = MIN_WALL, progress: Callable[[str, float], None] | None = None,
                say: Wording = Wording()) -> Report:
    """Run every print check on ``solid``, built from the ``surface`` (a
    ``subdivide.Level``) of the control mesh whose classification is
    ``topology``, subdivided ``levels`` times. Knowing ``levels`` lets the
    self-intersection test clear whole patches of the surface at once (once
    manifold3d has confirmed that the solid is closed and oriented). A wall
    thinner than ``min_wall`` times the solid's thickness fails. ``say`` words
    the problems' sizes and places."""
    report, slow = quick_checks(solid, surface, topology, levels=levels,
                                intersections=intersections, min_wall=min_wall,
                                progress=progress, say=say)
    if progress:
        progress("checking self-intersections", 0.6)
    return finish(report, slow.run())
