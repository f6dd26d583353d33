"""How well a solid has a symmetry: each element's misfit, the largest
group that holds.

A vertex moved by an element of the solid's group lands on the solid's
surface, though not always on a vertex: copies meshed differently (a
tube's rows started elsewhere round its loop) are the same shape with
other vertices. So the misfit of a vertex is its image's distance to the
nearest triangle, relative to the solid's size, and an element *holds*
when the 95th percentile of those is under ``HOLDS``: a few vertices of a
differently subdivided corner do not break it, a misplaced part does.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from blender_manifold_addon.assembly.symmetry import elements, generators
from blender_manifold_addon.core.clearance import closest_on_triangles

#: an element holds when 95 % of the vertices land this close to the
#: surface (of the solid's size). At level 1, copies meshed differently (the
#: Dyck rings' tubes) land within 1.3e-3; in the gallery's examples an
#: element that moves a part lands at least 1.3e-2 away for 5 % of them
HOLDS = 3e-3
#: the groups looked for, as the sculptures are oriented (``symmetry``)
ORDERS = range(1, 9)
NAMES = (["C1", "Ci", "Cs", "T", "Td", "Th", "O", "Oh", "I", "Ih"]
         + [f"{kind}{n}{extra}" for n in ORDERS for kind, extra in
            (("C", ""), ("C", "v"), ("C", "h"), ("D", ""), ("D", "h"), ("D", "d"))
            if (kind, n, extra) != ("C", 1, "")] + [f"S{2 * n}" for n in range(2, 9)])


@dataclass
class Misfit:
    element: np.ndarray
    median: float
    p95: float
    max: float

    @property
    def holds(self):
        return self.p95 < HOLDS

    def describe(self):
        return f"{describe(self.element)}: median {self.median:.1e}, 95% {self.p95:.1e}, " \
               f"max {self.max:.1e} of the size"


class Solid:
    """A triangle mesh to measure elements on."""

    def __init__(self, vertices, triangles, neighbours=4, sample=3000):
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.triangles = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
        self.size = max(float(np.ptp(self.vertices, axis=0).max()), 1e-12)
        self.tree = cKDTree(self.vertices)
        self.k = min(neighbours, len(self.vertices))
        # the triangles round each vertex, as CSR
        owner = self.triangles.ravel()
        order = np.argsort(owner, kind="stable")
        self.around = order // 3
        self.start = np.searchsorted(owner[order], np.arange(len(self.vertices) + 1))
        #: the vertices measured: at most ``sample``, spread over the solid
        self.measured = self.vertices[::-(-len(self.vertices) // sample)]
        self._cache = {}

    def distances(self, points):
        """Each point's distance to the surface (through the triangles round
        its nearest vertices)."""
        _, near = self.tree.query(points, k=self.k)
        near = near.reshape(len(points), -1)
        counts = self.start[near + 1] - self.start[near]
        query = np.repeat(np.arange(len(points)), counts.sum(axis=1))
        first = np.repeat(self.start[near].ravel(), counts.ravel())
        step = np.arange(len(first)) - np.repeat(np.cumsum(counts.ravel()) - counts.ravel(),
                                                 counts.ravel())
        tri = self.around[first + step]
        x = points[query]
        d = np.linalg.norm(x - closest_on_triangles(x, self.vertices[self.triangles[tri]]),
                           axis=1)
        out = np.full(len(points), np.inf)
        np.minimum.at(out, query, d)
        return out

    def misfit(self, g):
        key = np.round(np.asarray(g), 9).tobytes()
        if key not in self._cache:
            d = self.distances(self.measured @ np.asarray(g).T) / self.size
            self._cache[key] = Misfit(np.asarray(g), float(np.median(d)),
                                      float(np.percentile(d, 95)), float(d.max()))
        return self._cache[key]

    def failing(self, name):
        """The misfits of the group's elements that do not hold."""
        return [m for m in (self.misfit(g) for g in elements(name)[1:]) if not m.holds]

    def largest_group(self):
        """The name of the largest group in ``NAMES`` whose generators hold
        (then so do their products, within a few times the tolerance)."""
        best = "C1"
        for name in sorted(NAMES, key=lambda n: -len(elements(n))):
            if len(elements(name)) <= len(elements(best)):
                break
            if all(self.misfit(g).holds for g in generators(name)):
                best = name
        return best


def describe(g):
    """An element in words: a turn about an axis, a mirror, a rotoreflection."""
    g = np.asarray(g)
    if np.allclose(g, -np.eye(3)):
        return "the inversion"
    proper = np.linalg.det(g) > 0
    r = g if proper else -g  # a rotoreflection is minus a rotation
    w, v = np.linalg.eig(r)
    axis = np.real(v[:, np.argmin(np.abs(w - 1))])
    axis = axis / np.linalg.norm(axis)
    angle = np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))
    if not proper:
        angle = 180.0 - angle
    axis = axis * np.sign(axis[np.argmax(np.abs(axis))])
    words = f"({', '.join(f'{round(c, 2) + 0.0:.2f}' for c in axis)})"
    if not proper and angle < 0.5:
        return f"the mirror across {words}"
    return f"{'turn' if proper else 'rotoreflection'} by {angle:.0f}° about {words}"
