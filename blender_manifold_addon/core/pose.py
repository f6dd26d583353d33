"""Print orientation: as modelled, standing, or automatic, placed on the bed.

A pose turns the model's ``down`` direction (a unit vector in model space)
to −z, then moves the piece onto the bed (its lowest point at z = 0) and
centres its bounding box on the bed. Candidate downs are the outward normals
of the convex hull's facets (a rigid piece comes to rest on one of them),
coplanar facets merged, and the six directions of the principal axes.

- ``stand``: the stable candidate closest to the model's own down (−z): the
  piece upright, on its lowest stable base, such as a foot funnel;
- ``auto``: the stable candidate whose support takes the least filament
  (``support``: columns down to the bed or the part, their sheaths and
  interface; ties: the least contact area, then the larger margin). The
  model's own down is a candidate too, and where it is stable it is kept
  unless another saves more than ``KEEP_MODEL`` of its filament. Candidates
  are ranked first by their columns' volume were they all to stand on the
  bed (one pass over the faces); those of the ``MAX_MEASURED`` least, the
  ``stand`` candidate and the model's own pose are measured, so ``auto``
  never needs more support filament than the pose as modelled, where that
  is stable, nor more than ``KEEP_MODEL`` above ``stand``'s.

Stable: the centre of mass at least ``PrinterSettings.needed_margin`` inside
the footprint (more for a taller piece). Where no candidate is stable, both
take the one closest to it and the stability finding says so."""

from dataclasses import dataclass

import numpy as np

from .hull import hull_3d
from .overhang import face_frames, overhang, support_areas
from .printer import PrinterSettings
from .stability import footprint_margin, margin_bound, mass_properties
from .support import Support
from .vectors import column_bounds

MODES = ("model", "stand", "auto")

#: candidate bases examined for stability (the largest hull planes first)
MAX_BASES = 512
#: stable candidates whose support is bounded (each costs a pass over the faces)
MAX_COMPARED = 48
#: of those, the ones with the least bounds whose columns are measured (each a ray cast)
MAX_MEASURED = 3
#: the share of its support filament another pose must save for ``auto`` to turn a
#: stable piece from the pose it was modelled in: below it the printer sees no gain.
#: PrusaSlicer 2.5's support filament for two congruent poses of the five-disk Dyck
#: ring (flipped over its two-fold axis: our estimate 17,713 against 17,711 mm³)
#: differed by 0.45 % (benchmarks/slicer_validation.md)
KEEP_MODEL = 0.005
#: facet normals closer than this (radians, about) are one plane
_PLANE_ANGLE = 1e-4
DOWN = np.array([0.0, 0.0, -1.0])


@dataclass
class Pose:
    mode: str
    rotation: np.ndarray
    translation: np.ndarray
    #: the model-space direction that points at the bed
    down: np.ndarray

    def apply(self, vertices: np.ndarray) -> np.ndarray:
        return vertices @ self.rotation.T + self.translation

    def as_dict(self) -> dict:
        return {"mode": self.mode, "rotation": self.rotation.tolist(),
                "translation_mm": self.translation.tolist(), "down": self.down.tolist()}


def rotation_down(down: np.ndarray) -> np.ndarray:
    """A rotation taking the unit vector ``down`` to −z: the smallest one when
    ``down`` points downwards at all. For one pointing upwards, half a turn
    about x comes first, since the smallest rotation's formula loses precision
    as ``down`` nears +z (it divides by 1 + cos)."""
    d = np.asarray(down, float) / np.linalg.norm(down)
    flip = np.eye(3) if d @ DOWN >= 0 else np.diag([1.0, -1.0, -1.0])
    d = flip @ d
    v = np.cross(d, DOWN)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return (np.eye(3) + k + k @ k / (1 + float(d @ DOWN))) @ flip


def placement(rotated: np.ndarray, settings: PrinterSettings) -> np.ndarray:
    """The move that puts ``rotated`` on the bed, centred."""
    lo, hi = column_bounds(rotated)
    bed = np.asarray(settings.bed_size, float)
    return np.array([bed[0] / 2 - (lo[0] + hi[0]) / 2, bed[1] / 2 - (lo[1] + hi[1]) / 2, -lo[2]])


def posed(mode: str, down: np.ndarray, vertices: np.ndarray, settings: PrinterSettings) -> Pose:
    rotation = rotation_down(down)
    return Pose(mode, rotation, placement(vertices @ rotation.T, settings), np.asarray(down, float))


def candidate_bases(vertices: np.ndarray, covariance: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Candidate downs (k, 3), the area of the hull plane each lies flat on
    (0 for the principal axes of ``covariance``), and the hull's vertices."""
    hull = hull_3d(vertices)
    normals, area = hull.normals, hull.areas
    _, plane = np.unique(np.round(normals / _PLANE_ANGLE), axis=0, return_inverse=True)
    plane = plane.ravel()
    n_planes = plane.max() + 1
    summed = np.stack([np.bincount(plane, area * normals[:, k], n_planes) for k in range(3)], 1)
    plane_area = np.bincount(plane, area, n_planes)
    downs = summed / np.linalg.norm(summed, axis=1)[:, None]
    axes = np.linalg.eigh(covariance)[1].T
    downs = np.concatenate([downs, axes, -axes])
    return downs, np.r_[plane_area, np.zeros(6)], hull.vertices


def _margins(downs: np.ndarray, points: np.ndarray, centre: np.ndarray,
             settings: PrinterSettings, exact: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Stability margin of resting along each of ``downs``, from the hull's
    ``points`` (the only ones that can touch the bed), and the margin needed
    there (it grows with the centre of mass's height). Unless ``exact``, a
    candidate that ``margin_bound`` shows unstable gets that bound instead:
    most are, and the footprint's hull is most of the cost."""
    out, needed = np.empty(len(downs)), np.empty(len(downs))
    scale = float(np.abs(points).max()) if len(points) else 1.0
    for i, d in enumerate(downs):  # one small 2-D hull per candidate, at most MAX_BASES
        r = rotation_down(d)
        q = points @ r.T
        touch = q[:, 2] <= q[:, 2].min() + settings.bed_tolerance
        c = r @ centre
        needed[i] = settings.needed_margin(float(c[2] - q[:, 2].min()))
        # (a margin under 0 is under a positive need too; the bound clear of rounding)
        out[i] = margin_bound(q[touch, :2], c[:2]) if not exact else np.inf
        if out[i] >= needed[i] - 1e-9 * scale or needed[i] <= 0:
            out[i] = footprint_margin(q[touch, :2], c[:2])[0]
    return out, needed


def columns(down: np.ndarray, vertices: np.ndarray, triangles: np.ndarray,
            settings: PrinterSettings, frames) -> Support:
    """The support columns of the piece resting along ``down``."""
    rotation = rotation_down(down)
    v = vertices @ rotation.T
    v[:, 2] -= v[:, 2].min()
    normals, areas = frames[0] @ rotation.T, frames[1]
    return overhang(v, triangles, settings, (normals, areas)).columns


def choose(mode: str, vertices: np.ndarray, triangles: np.ndarray,
           settings: PrinterSettings) -> Pose:
    """The pose ``mode`` (one of ``MODES``) gives ``vertices`` (millimetres)."""
    if mode not in MODES:
        raise ValueError(f"unknown pose {mode!r}: one of {', '.join(MODES)}")
    if mode == "model":
        return posed(mode, DOWN, vertices, settings)
    _, centre, covariance = mass_properties(vertices, triangles)
    downs, area, hull_points = candidate_bases(vertices, covariance)
    downs = downs[np.argsort(-area, kind="stable")[:MAX_BASES]]
    # the model's own down last: auto compares it too (never the stand, which lies on a base)
    downs = np.r_[downs, DOWN[None]]
    margin, needed = _margins(downs, vertices[hull_points], centre, settings)
    stable = np.flatnonzero(margin >= needed)
    if not len(stable):  # the least unstable: every margin exact
        margin, needed = _margins(downs, vertices[hull_points], centre, settings, exact=True)
        return posed(mode, downs[np.argmax(margin - needed)], vertices, settings)
    bases = stable[stable < len(downs) - 1]
    stand = bases[np.argmax(downs[bases] @ DOWN)] if len(bases) else stable[0]
    if mode == "stand":
        return posed(mode, downs[stand], vertices, settings)
    frames = face_frames(vertices, triangles)
    model = [len(downs) - 1] if stable[-1] == len(downs) - 1 else []
    compared = np.unique(np.r_[stand, model, stable[np.argsort(-margin[stable], kind="stable")]
                               [:MAX_COMPARED - 2]]).astype(np.int64)
    # ranked by their columns to the bed (a bound of each volume); the least measured
    _, bound = support_areas(vertices, triangles, downs[compared], settings, frames)
    measured = np.unique(np.r_[stand, model, compared[np.argsort(bound, kind="stable")
                                                      [:MAX_MEASURED]]]).astype(np.int64)
    # a direction that is several candidates (a hull plane that is also a principal
    # axis or the model's down, to the last bit) is measured once
    by_direction = {}
    for k in measured:
        if downs[k].tobytes() not in by_direction:
            by_direction[downs[k].tobytes()] = columns(downs[k], vertices, triangles, settings,
                                                       frames)
    support = [by_direction[downs[k].tobytes()] for k in measured]
    filament = np.array([c.filament_mm3 for c in support])
    contact = np.array([c.contact_mm2 for c in support])
    # the least support filament (to a thousandth of a mm³); ties by the contact
    # area, then the margin, then the down direction itself: a symmetric piece
    # ties exactly, and without it rounding noise (another numpy) picks the twin
    down = np.round(downs[measured], 6)
    best = measured[np.lexsort((down[:, 2], down[:, 1], down[:, 0],
                                -np.round(margin[measured], 6), np.round(contact, 3),
                                np.round(filament, 3)))[0]]
    if model and filament[measured == model[0]][0] <= filament.min() / (1 - KEEP_MODEL):
        best = model[0]
    return posed(mode, downs[best], vertices, settings)
