"""Printer settings: what the print checks hold a solid to, in millimetres and
degrees.

The defaults are those of a hobby FDM printer with a 0.4 mm nozzle:

- ``min_wall`` 0.8 mm: two extrusion lines of a 0.4 mm nozzle, the common rule
  that a wall needs at least twice the nozzle width to print solid;
- ``min_gap`` 0.5 mm: walls closer than about one extrusion line (plus the
  squish) fuse; print-in-place clearances are usually 0.3 to 0.5 mm;
- ``min_bore`` 5 mm: support printed inside a narrower tunnel is hard to reach
  and pull out with pliers or a hook;
- ``overhang_angle`` 45°: the usual threshold of slicers' support settings,
  measured from the vertical (a wall is 0°, a ceiling 90°);
- ``bed_size`` 220 × 220 × 250 mm: the build volume of the common 220 mm class
  of bed slingers;
- ``bed_tolerance`` 0.1 mm: points that close to the bed count as touching it
  (half of a 0.2 mm first layer);
- ``stability_margin`` 1 mm: how far inside the footprint the centre of mass
  must stand for the piece not to tip when the nozzle nudges it, at least;
- ``open_fraction`` 1/20: an opening narrower than this share of the piece's
  longest side reads as a pinhole or a dimple, not as a way through (the
  cross-tunnels of a 150 mm piece with 2.5 mm bores look closed in every
  picture of them); it is a matter of the sculpture, not of the printer, and a
  warning;
- ``tipping_angle`` 3°: and far enough that it would not tip with the bed
  tilted by that much, ``height · tan(angle)`` for a centre of mass ``height``
  above the bed: a bed slinger's acceleration leans the weight as a tilt of
  atan(a / g) does, and the Marlin configurations Creality ships for its 220 mm
  printers set a maximum X/Y acceleration of 500 mm/s² (atan(500 / 9807) is
  2.9°), so a tall piece needs a wider margin than a flat one."""

import math
from dataclasses import asdict, dataclass

#: the longest side of a print the checks take, in millimetres: from a speck
#: to a building; beyond, the sampling and the tolerances mean nothing (and
#: the arithmetic overflows), so such a scale is refused before any work
PRINT_SIZE_MM = (0.01, 1e6)
#: millimetres per model unit the command lines take (from nanometres to kilometres)
MM_PER_UNIT = (1e-6, 1e9)


def scale_problem(mm_per_unit: float | None = None, fit_mm: float | None = None) -> str | None:
    """What is wrong with a scale for the print checks, or None."""
    lo, hi = MM_PER_UNIT
    if mm_per_unit is not None and not lo <= mm_per_unit <= hi:
        return (f"--mm-per-unit must be from {lo:g} to {hi:g} millimetres per unit, "
                f"got {mm_per_unit:g}")
    lo, hi = PRINT_SIZE_MM
    if fit_mm is not None and not lo <= fit_mm <= hi:
        return f"--fit-mm must be from {lo:g} to {hi:g} mm, got {fit_mm:g}"
    return None


@dataclass(frozen=True)
class PrinterSettings:
    min_wall: float = 0.8
    min_gap: float = 0.5
    min_bore: float = 5.0
    overhang_angle: float = 45.0
    bed_size: tuple[float, float, float] = (220.0, 220.0, 250.0)
    bed_tolerance: float = 0.1
    stability_margin: float = 1.0
    tipping_angle: float = 3.0
    open_fraction: float = 0.05

    def needed_margin(self, height: float) -> float:
        """How far inside its footprint a centre of mass ``height`` mm above
        the bed must stand."""
        return max(self.stability_margin, height * math.tan(math.radians(self.tipping_angle)))

    def __post_init__(self):
        lengths = {"min_wall": self.min_wall, "min_gap": self.min_gap,
                   "min_bore": self.min_bore, "bed_tolerance": self.bed_tolerance}
        bad = [f"{k}={v}" for k, v in lengths.items() if not v > 0]
        if not 0 < self.overhang_angle < 90:
            bad.append(f"overhang_angle={self.overhang_angle} (0 to 90 degrees)")
        if len(self.bed_size) != 3 or not all(s > 0 for s in self.bed_size):
            bad.append(f"bed_size={self.bed_size} (three positive sizes)")
        if not self.stability_margin >= 0:
            bad.append(f"stability_margin={self.stability_margin}")
        if not 0 <= self.tipping_angle < 90:
            bad.append(f"tipping_angle={self.tipping_angle} (0 to 90 degrees)")
        if not 0 < self.open_fraction < 1:
            bad.append(f"open_fraction={self.open_fraction} (between 0 and 1)")
        if bad:
            raise ValueError("bad printer settings: " + ", ".join(bad))

    def as_dict(self) -> dict:
        return asdict(self)
