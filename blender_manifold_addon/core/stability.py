"""Whether a posed solid stands: its centre of mass over its footprint on the bed.

The centre of mass is that of the solid (uniform density), from the signed
volumes of the tetrahedra each outward triangle spans with a reference point;
the footprint is the convex hull of the points touching the bed."""

from dataclasses import dataclass

import numpy as np

from .findings import ERROR, Finding
from .hull import hull_2d
from .printer import PrinterSettings


def mass_properties(vertices: np.ndarray, triangles: np.ndarray
                    ) -> tuple[float, np.ndarray, np.ndarray]:
    """Volume, centre of mass (3,) and covariance (3, 3) of the solid bounded
    by outward-oriented ``triangles``."""
    origin = vertices.mean(axis=0)
    v = vertices - origin
    a, b, c = (v[triangles[:, k]] for k in range(3))
    six = np.einsum("ij,ij->i", a, np.cross(b, c))  # six times each tetrahedron's volume
    volume = six.sum() / 6.0
    if not volume > 0:
        raise ValueError(f"the solid's volume is {volume:g}: not a closed, outward-oriented mesh")
    s = a + b + c
    centre = (six @ s) / (24.0 * volume)
    # ∫ x xᵀ over the tetrahedron (0, a, b, c) is V/20 (aaᵀ + bbᵀ + ccᵀ + ssᵀ)
    second = sum(np.einsum("i,ij,ik->jk", six, p, p) for p in (a, b, c, s)) / 120.0
    covariance = second / volume - np.outer(centre, centre)
    return volume, centre + origin, covariance


def footprint_margin(points: np.ndarray, centre: np.ndarray) -> tuple[float, np.ndarray]:
    """Signed distance from ``centre`` (2,) to the border of the convex hull
    of ``points`` (k, 2), positive inside, and the hull's corners in
    counter-clockwise order. A footprint without area (a point, a segment)
    has margin minus the distance to it."""
    mid = points.mean(axis=0)
    _, sv, axes = np.linalg.svd(points - mid, full_matrices=False)
    scale = max(float(np.abs(points - mid).max()), 1e-12)
    if len(points) < 3 or sv[1] <= 1e-9 * scale * np.sqrt(len(points)):
        t = (points - mid) @ axes[0]
        lo, hi = t.min(), t.max()
        nearest = mid + np.clip((centre - mid) @ axes[0], lo, hi) * axes[0]
        ends = mid + np.outer([lo, hi] if hi > lo else [lo], axes[0])
        return -float(np.linalg.norm(centre - nearest)), ends
    corners = points[hull_2d(points)]
    edge = np.roll(corners, -1, axis=0) - corners
    inward = np.stack([-edge[:, 1], edge[:, 0]], axis=1) / np.linalg.norm(edge, axis=1)[:, None]
    return float(np.min(np.einsum("ij,ij->i", centre - corners, inward))), corners


#: the directions across the bed of ``margin_bound``'s half-planes (both ways each)
_ACROSS = np.array([[np.cos(a), np.sin(a)] for a in np.arange(8) * np.pi / 8]).T


def margin_bound(points: np.ndarray, centre: np.ndarray) -> float:
    """An upper bound of ``footprint_margin(points, centre)`` where that is at
    least 0 (the centre over the footprint): the least distance from
    ``centre`` to the edge of a strip holding ``points`` (k, 2), across 8
    directions, without the hull (for a convex footprint, the margin is the
    least such distance over every direction)."""
    along = (points - centre) @ _ACROSS
    return float(min(along.max(axis=0).min(), (-along).max(axis=0).min()))


@dataclass
class Stability:
    stable: bool
    margin_mm: float
    centre_of_mass_mm: list
    footprint_mm: list
    #: vertices touching the bed
    contact: np.ndarray
    #: how far inside the footprint it must stand (``PrinterSettings.needed_margin``)
    needed_mm: float

    def findings(self, settings: PrinterSettings) -> list[Finding]:
        if self.stable:
            return []
        where = ("outside its footprint by" if self.margin_mm < 0 else "only inside its footprint by")
        return [Finding("stability", ERROR,
                        f"the centre of mass stands {where} {abs(self.margin_mm):.2f} mm "
                        f"(needs {self.needed_mm:.2f} mm inside, "
                        f"{self.centre_of_mass_mm[2]:.1f} mm up): the piece may tip over",
                        self.contact, "vertex", self.centre_of_mass_mm, self.margin_mm)]


def stability(posed: np.ndarray, triangles: np.ndarray, settings: PrinterSettings,
              centre: np.ndarray | None = None) -> Stability:
    """How ``posed`` (millimetres, resting on z = 0) stands; ``centre`` is its
    centre of mass if known."""
    if centre is None:
        centre = mass_properties(posed, triangles)[1]
    contact = np.flatnonzero(posed[:, 2] <= posed[:, 2].min() + settings.bed_tolerance)
    margin, corners = footprint_margin(posed[contact, :2], centre[:2])
    needed = settings.needed_margin(float(centre[2] - posed[:, 2].min()))
    return Stability(margin >= needed, margin, centre.tolist(), corners.tolist(), contact, needed)
