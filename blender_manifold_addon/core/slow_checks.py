"""The part of our proof too slow to wait for in a live rebuild: points that fall together
as float32, and the self-intersection test.

Apart from the quick checks because they touch only arrays (never changing them) and so may
run on a worker thread while the next build goes on (``SlowChecks.run``); their ``Verdict``
is merged into the report by ``checks.finish``.
"""

from dataclasses import dataclass, field

import numpy as np

from .check_wording import Wording
from .intersect import self_intersections
from .mesh import HalfEdges
from .patch_layout import patches
from .subdivide import Level
from .thicken import Solid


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
    """What the slow part of our proof found."""
    #: points that fall together as float32
    problems: list
    intersection_problems: list
    self_intersections: dict
    bad_surface_faces: np.ndarray


@dataclass
class SlowChecks:
    """The slow part of our proof on one solid. ``run`` reads only arrays
    (never changing them): it may run on a worker thread while the next build
    goes on (numpy lets other threads run between and within its steps)."""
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
    #: the quick checks proved the solid closed and oriented (``Report.watertight``),
    #: which clearing whole patches at once relies on
    proven: bool
    say: Wording = field(default_factory=Wording)

    def run(self) -> Verdict:
        mesh = self.solid.mesh
        problems, found = [], []
        coinciding = coinciding_points_problem(mesh.vertices)
        if coinciding:
            problems.append(coinciding)
        inter = {"count": None, "pairs": []}
        bad = np.zeros(0, np.int64)
        if self.intersections:
            groups = None
            if self.block is not None and self.proven:
                groups = patches(self.solid, self.he, self.sides, self.block)
            pairs = self_intersections(mesh.vertices, self.triangles, patches=groups)
            tri_face = np.searchsorted(np.cumsum(mesh.face_sizes - 2), pairs, side="right")
            src = self.solid.source_face[tri_face].reshape(-1, 2)
            inter = {"count": int(len(pairs)), "pairs": src[:20].tolist()}
            if len(pairs):
                found.append(f"{len(pairs)} pairs of triangles intersect, offsets of "
                             f"{self.say.faces(self.surface, src.ravel())}")
                bad = src.ravel()
        return Verdict(problems, found, inter, bad)
