"""Findings: what a print check reports, one per problem place, as JSON."""

from dataclasses import dataclass, field

import numpy as np

from .graph import components, relabel

ERROR = "error"
WARNING = "warning"


@dataclass
class Finding:
    check: str
    severity: str
    message: str
    #: indices of the elements at fault, of the kind ``element`` names
    indices: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    element: str = "face"
    #: the worst place, in the posed millimetre frame
    location: list | None = None
    #: the measured figure in millimetres (or mm², as the message says)
    value: float | None = None

    def as_dict(self) -> dict:
        return {"check": self.check, "severity": self.severity, "message": self.message,
                "element": self.element, "indices": np.asarray(self.indices).tolist(),
                "location": self.location, "value": self.value}


def edge_neighbours(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of triangles that share an edge (either winding)."""
    m = len(triangles)
    a = triangles.ravel()
    b = triangles[:, [1, 2, 0]].ravel()
    key = np.minimum(a, b).astype(np.int64) * (int(triangles.max(initial=0)) + 1) + np.maximum(a, b)
    face = np.repeat(np.arange(m), 3)
    order = np.argsort(key, kind="stable")
    key, face = key[order], face[order]
    same = np.flatnonzero(key[1:] == key[:-1])
    return face[same], face[same + 1]


def regions(triangles: np.ndarray, faces: np.ndarray,
            linked: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, int]:
    """Label ``faces`` (indices into ``triangles``) by the region of them they
    lie in, connected through shared edges and the face pairs ``linked``
    (two arrays): (label per face, number of regions)."""
    mask = np.zeros(len(triangles), bool)
    mask[faces] = True
    fa, fb = edge_neighbours(triangles)
    if linked is not None:
        fa, fb = np.r_[fa, linked[0]], np.r_[fb, linked[1]]
    keep = mask[fa] & mask[fb]
    local = np.full(len(triangles), -1, np.int64)
    local[faces] = np.arange(len(faces))
    return relabel(components(len(faces), local[fa[keep]], local[fb[keep]]))


def worst_per_region(triangles: np.ndarray, faces: np.ndarray, values: np.ndarray,
                     linked: tuple[np.ndarray, np.ndarray] | None = None
                     ) -> list[tuple[np.ndarray, int]]:
    """Per region of ``faces`` (see ``regions``): its faces and the index
    (into ``faces``) of the smallest of ``values``; regions in order of their
    smallest value."""
    label, n = regions(triangles, faces, linked)
    order = np.lexsort((values, label))
    first = order[np.r_[0, np.flatnonzero(np.diff(label[order])) + 1]]
    by_label = np.argsort(label, kind="stable")
    bounds = np.searchsorted(label[by_label], np.arange(n + 1))
    groups = [faces[by_label[bounds[k]:bounds[k + 1]]] for k in range(n)]
    rank = np.argsort(values[first], kind="stable")
    return [(groups[k], int(first[k])) for k in rank]
