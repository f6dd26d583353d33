"""The print checks too slow to wait for in a live rebuild: manifold3d's verdict (a shell
at a time), points that fall together as float32, and the self-intersection test.

Apart from the quick checks because they touch only arrays (never changing them) and so may
run on a worker thread while the next build goes on (``SlowChecks.run``); their ``Verdict``
is merged into the report by ``checks.finish``.
"""

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from . import memo
from .check_wording import Wording
from .intersect import self_intersections
from .mesh import HalfEdges
from .patch_layout import patches
from .referee import UNCHECKED, in_process
from .subdivide import Level
from .thicken import Solid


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


#: patches for the self-intersection test are faces of the level at most
#: this many subdivision steps before the last
PATCH_STEPS = 3


def patch_block(surface: Level, levels: int) -> int:
    """Surface faces per patch: 4^j for the faces of the level j steps back,
    which must be quads (so not the control mesh's unless all of them are)."""
    quads = np.all(np.bincount(surface.control_face) == 4 ** levels)
    return 4 ** min(levels if quads else max(levels - 1, 0), PATCH_STEPS)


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
    #: the shell of each face of the solid (``shells.shell_labels``)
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
