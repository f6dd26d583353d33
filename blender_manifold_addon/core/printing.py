"""Print checks on a closed, outward-oriented triangle mesh: the pose on the
bed, overhangs, stability, gaps between walls, bores, the fit on the bed.

``check_print`` scales the mesh to millimetres (optionally fitting its
longest side to ``fit_mm``), poses it at that scale (``pose.MODES``), refits
the posed piece, and runs every check on it; it returns the posed vertices (what a 3MF should hold) and a
``PrintReport`` whose ``as_dict`` is the JSON ``print`` block."""

import time
from dataclasses import dataclass

import numpy as np

from . import clearance
from .errors import MeshError
from .clearance import Clearance
from .detour import EdgeGraph
from .findings import ERROR, WARNING, Finding
from .overhang import Overhang, face_frames, overhang
from .pose import Pose, choose, placement
from .printer import PRINT_SIZE_MM, PrinterSettings
from .stability import Stability, mass_properties, stability
from .vectors import column_bounds


class Clock:
    """Seconds since the last call, per name called with."""

    def __init__(self):
        self.seconds, self.last = {}, time.perf_counter()

    def __call__(self, name: str) -> None:
        now = time.perf_counter()
        self.seconds[name] = self.seconds.get(name, 0.0) + now - self.last
        self.last = now


class ScaleError(MeshError):
    """A scale at which the print checks mean nothing (``printer.PRINT_SIZE_MM``)."""

    element = "none"


def sizes(points: np.ndarray) -> np.ndarray:
    """The box of ``points`` (m, 3), m > 0: its size along each axis."""
    lo, hi = column_bounds(points)
    return hi - lo


def scaled(vertices: np.ndarray, mm_per_unit: float, fit_mm: float | None
           ) -> tuple[np.ndarray, float]:
    """``vertices`` in millimetres, their longest side ``fit_mm`` if given, and
    the millimetres per unit that makes; a ``ScaleError`` if the print would
    be smaller or larger than the checks take."""
    v = np.asarray(vertices, float)
    extent = float(sizes(v).max()) if len(v) else 0.0
    if not (np.isfinite(extent) and extent > 0):
        raise ScaleError(f"the solid's extent is {extent:g}: nothing to print")
    if fit_mm is not None:
        mm_per_unit = fit_mm / extent  # the factor from the extent, not through the scale
    size = extent * mm_per_unit
    lo, hi = PRINT_SIZE_MM
    if not lo <= size <= hi:
        raise ScaleError(f"the print would be {size:.3g} mm long ({extent:.3g} units at "
                         f"{mm_per_unit:.3g} mm per unit): the print checks take "
                         f"{lo:g} to {hi:g} mm")
    return v * mm_per_unit, float(mm_per_unit)


@dataclass
class PrintReport:
    pose: Pose
    mm_per_unit: float
    size_mm: list
    settings: PrinterSettings
    overhang: Overhang
    stability: Stability
    gaps: Clearance
    bores: Clearance
    findings: list[Finding]
    #: seconds per part of the checks (pose, overhang and support, stability, gaps, bores)
    timings: dict

    def timing_dict(self) -> dict:
        """The entries of a JSON report's ``timings``: ``print`` (all of it) and
        ``print_<part>``."""
        parts = {f"print_{k}": round(v, 4) for k, v in self.timings.items()}
        return {"print": round(sum(self.timings.values()), 4), **parts}

    def as_dict(self) -> dict:
        return {"pose": self.pose.rotation.tolist(), "pose_mode": self.pose.mode,
                "translation_mm": self.pose.translation.tolist(),
                "mm_per_unit": self.mm_per_unit, "size_mm": self.size_mm,
                "bed_size_mm": list(self.settings.bed_size),
                "overhang_area_mm2": self.overhang.area_mm2,
                "support_area_mm2": self.overhang.support_area_mm2,
                "support_volume_mm3": self.overhang.columns.volume_mm3,
                "support_contact_mm2": self.overhang.columns.contact_mm2,
                "support_sheath_mm2": self.overhang.columns.sheath_mm2,
                "support_outline_mm": self.overhang.columns.outline_mm,
                "support_filament_mm3": self.overhang.columns.filament_mm3,
                "stable": self.stability.stable,
                "stability_margin_mm": self.stability.margin_mm,
                "stability_needed_mm": self.stability.needed_mm,
                "centre_of_mass_mm": self.stability.centre_of_mass_mm,
                "min_gap_mm": self.gaps.narrowest, "min_bore_mm": self.bores.narrowest,
                "findings": [f.as_dict() for f in self.findings]}


def opening_findings(bore: Clearance, longest: float, settings: PrinterSettings,
                     triangles: np.ndarray) -> list[Finding]:
    """The narrowest passage, where it is under ``open_fraction`` of the
    piece's ``longest`` side: at this size it does not read as an opening
    (found within the bore check's reach, ``min_bore``)."""
    limit = settings.open_fraction * longest
    found = bore.findings("opening", WARNING, min(limit, settings.min_bore), settings.min_gap,
                          triangles, "the narrowest opening, {width:.2f} mm across, is under "
                          f"1/{1 / settings.open_fraction:g} of the piece's {longest:.0f} mm: "
                          "it reads as a pinhole, not a way through")
    return [min(found, key=lambda f: f.value)] if found else []


def bed_findings(size: np.ndarray, settings: PrinterSettings) -> list[Finding]:
    bed = np.asarray(settings.bed_size, float)
    if (size <= bed).all():
        return []
    dims = " × ".join(f"{s:.1f}" for s in size)
    return [Finding("bed", ERROR, f"the piece is {dims} mm as posed, larger than the bed "
                    f"({' × '.join(f'{s:g}' for s in bed)} mm)", element="none",
                    value=float(size.max()))]


def wall_findings(thinnest_mm: float | None, settings: PrinterSettings) -> list[Finding]:
    if thinnest_mm is None or thinnest_mm >= settings.min_wall:
        return []
    return [Finding("wall", ERROR, f"the thinnest wall is {thinnest_mm:.2f} mm (less than "
                    f"{settings.min_wall:g} mm): it would not print solid", element="none",
                    value=thinnest_mm)]


def check_print(vertices: np.ndarray, triangles: np.ndarray,
                settings: PrinterSettings | None = None, mm_per_unit: float = 1.0,
                pose: str = "model", fit_mm: float | None = None,
                max_samples: int = clearance.MAX_SAMPLES,
                memory: int | None = None,
                thinnest_wall: float | None = None) -> tuple[np.ndarray, PrintReport]:
    """Pose and check the solid ``vertices`` (model units) / ``triangles``;
    ``memory`` bounds the bytes the gap and bore checks may use (default: the
    memory available), beyond which they raise ``budget.BudgetError``;
    ``thinnest_wall`` (model units), where the build measured it, is held to
    the printer's minimum wall at the printed scale."""
    settings = settings or PrinterSettings()
    if not mm_per_unit > 0 or (fit_mm is not None and not fit_mm > 0):
        raise ScaleError(f"scale must be positive: mm_per_unit={mm_per_unit}, fit_mm={fit_mm}")
    mm, mm_per_unit = scaled(vertices, mm_per_unit, fit_mm)
    triangles = np.asarray(triangles, np.int64)
    clock = Clock()
    chosen = choose(pose, mm, triangles, settings)  # at (about) the printed size
    clock("pose")
    rotated = mm @ chosen.rotation.T
    if fit_mm is not None:  # the posed piece's longest side, exactly
        factor = fit_mm / float(sizes(rotated).max())
        rotated, mm_per_unit = rotated * factor, mm_per_unit * factor
    chosen.translation = placement(rotated, settings)
    posed = rotated + chosen.translation
    frames = face_frames(posed, triangles)
    over = overhang(posed, triangles, settings, frames)
    clock("overhang")
    stand = stability(posed, triangles, settings, mass_properties(posed, triangles)[1])
    clock("stability")
    # paths along the surface, and the corners the samples are laid from, for both
    graph = EdgeGraph(posed, triangles)
    squarest = clearance.squarest_corner(posed, triangles)
    # the bores first: their result, of fewer samples, is held while the gaps are sought
    bore = clearance.bores(posed, triangles, frames[0], settings, max_samples, memory, graph,
                           squarest)
    clock("bores")
    gap = clearance.gaps(posed, triangles, frames[0], settings, max_samples, memory, graph,
                         squarest)
    clock("gaps")
    size = sizes(posed)
    wall = None if thinnest_wall is None else thinnest_wall * mm_per_unit
    findings = (bed_findings(size, settings) + wall_findings(wall, settings)
                + stand.findings(settings)
                + gap.findings("gap", ERROR, settings.min_gap, 0.0, triangles,
                               "walls {width:.2f} mm apart (less than {limit:g} mm) would fuse")
                + clearance.coarse_finding("gap", gap.samples, settings.min_gap / 2)
                + bore.findings("bore", WARNING, settings.min_bore, settings.min_gap, triangles,
                                "a passage {width:.2f} mm across (less than {limit:g} mm): "
                                "support inside is hard to remove")
                + clearance.coarse_finding("bore", bore.samples, settings.min_bore / 10)
                + opening_findings(bore, float(size.max()), settings, triangles)
                + over.findings(settings))
    return posed, PrintReport(chosen, float(mm_per_unit), size.tolist(), settings, over, stand,
                              gap, bore, findings, clock.seconds)
