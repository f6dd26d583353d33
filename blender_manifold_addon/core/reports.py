"""Reports that cross from a build into the scene and back, as typed values.

A sculpture keeps them in the .blend as JSON strings (a Blender property holds text, not
objects); these classes are the one place that writes and reads that text, so the rest of
the add-on handles values, not dictionaries.
"""

import json
from dataclasses import dataclass

import numpy as np

from .findings import ERROR, Finding

#: the elements a problem can name
ELEMENTS = ("vertex", "face")


@dataclass(frozen=True)
class Problem:
    """Where a build's problem is, for Select Problem: vertices or faces of one object
    (``object`` None when the problem is of the whole: its size, the memory it needs)."""
    object: str | None
    element: str = "vertex"
    indices: tuple[int, ...] = ()

    def to_json(self) -> str:
        return json.dumps({"object": self.object, "element": self.element,
                           "indices": [int(i) for i in self.indices]})

    @classmethod
    def from_json(cls, text: str) -> "Problem | None":
        """The problem a sculpture keeps, or None for ``""`` (nothing found)."""
        if not text:
            return None
        data = json.loads(text)
        return cls(data["object"], data["element"], tuple(data["indices"]))

    def where(self, most: int = 12) -> str:
        """The place in words: the object and its first ``most`` indices."""
        shown = ", ".join(map(str, self.indices[:most]))
        more = " …" if len(self.indices) > most else ""
        return f"{self.object} {self.element}s {shown}{more}" if self.indices else str(self.object)


@dataclass(frozen=True)
class SolidReport:
    """The solid a build made and what its checks found (sizes in model units). ``valid`` is
    None where no check ran; ``folds`` and ``self_intersections`` count what was found, None
    where that check did not run."""
    faces: int
    vertices: int
    thickness: float
    valid: bool | None = None
    pending: bool = False
    problems: tuple[str, ...] = ()
    volume: float | None = None
    area: float | None = None
    bbox: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    genus: int | None = None
    expected_genus: int | None = None
    shells: int = 0
    folds: int | None = None
    self_intersections: int | None = None
    min_wall: float | None = None
    min_wall_target: float | None = None
    #: manifold3d's status (``core.refereeing``; None in reports from before it referee'd)
    manifold: str | None = None
    #: our proof's and manifold3d's verdicts where they differ
    disagreement: str = ""

    @classmethod
    def from_dict(cls, d: dict) -> "SolidReport":
        wall = d.get("min_wall") or {}
        return cls(faces=d["faces"], vertices=d["vertices"], thickness=d.get("thickness"),
                   valid=d.get("valid"), pending=d.get("pending", False),
                   problems=tuple(d.get("problems", ())), volume=d.get("volume"),
                   area=d.get("area"),
                   bbox=tuple(map(tuple, d["bbox"])) if d.get("bbox") is not None else None,
                   genus=d.get("genus"), expected_genus=d.get("expected_genus"),
                   shells=sum(len(shell["volumes"]) for shell in d.get("shells", [])),
                   folds=(d.get("folds") or {}).get("count"),
                   self_intersections=(d.get("self_intersections") or {}).get("count"),
                   min_wall=wall.get("value"), min_wall_target=wall.get("target"),
                   manifold=d.get("manifold"), disagreement=d.get("disagreement", ""))

    @property
    def checked(self) -> bool:
        return self.valid is not None


@dataclass(frozen=True)
class BuildReport:
    """What a build found: the control mesh's topology, the solid and its checks, and how it
    was built. ``data`` is the report as the batch prints it and the .blend keeps it;
    ``to_json`` writes it back unchanged."""
    borders: int
    sides: int
    euler: int
    genus: int
    components: int
    faces: int
    solid: SolidReport | None
    levels: int | None
    draft: bool
    border_lengths: tuple[float, ...]
    warnings: tuple[str, ...]
    data: dict

    @classmethod
    def from_dict(cls, d: dict) -> "BuildReport":
        return cls(borders=d["borders"], sides=d["sides"], euler=d["euler"], genus=d["genus"],
                   components=d["components"], faces=d["faces"],
                   solid=SolidReport.from_dict(d["solid"]) if "solid" in d else None,
                   levels=d.get("levels"), draft=bool(d.get("draft")),
                   border_lengths=tuple(d.get("border_lengths", ())),
                   warnings=tuple(d.get("warnings", ())), data=d)

    @classmethod
    def from_json(cls, text: str) -> "BuildReport | None":
        """The report a sculpture keeps, or None for ``""`` (not built yet)."""
        return cls.from_dict(json.loads(text)) if text else None

    def to_json(self) -> str:
        return json.dumps(self.data)

    def in_millimetres(self, mm_per_unit: float) -> dict:
        """The report as the batch prints it: ``data`` with the scale and, in ``solid.mm``,
        the solid's sizes in millimetres (as the STL has them) beside those in model units."""
        out = dict(self.data, mm_per_unit=mm_per_unit)
        s, k = self.solid, mm_per_unit
        if s is not None and s.volume is not None:
            out["solid"] = dict(out["solid"], mm={
                "volume": s.volume * k ** 3, "area": s.area * k ** 2,
                "bbox": [[c * k for c in corner] for corner in s.bbox],
                "thickness": s.thickness * k, "min_wall": s.min_wall * k})
        return out

    @property
    def printable(self) -> bool:
        """Whether the solid passed every check (none pending)."""
        return self.solid is not None and bool(self.solid.valid) and not self.solid.pending


@dataclass(frozen=True)
class PrintReport:
    """A sculpture's print checks as kept in the .blend: the pose on the bed, the size and
    support in millimetres, stability, the narrowest gap and bore, and the findings, whose
    indices are faces of the result object. ``data`` is the JSON as kept."""
    pose: tuple[tuple[float, float, float], ...]
    pose_mode: str
    translation_mm: tuple[float, float, float]
    mm_per_unit: float
    size_mm: tuple[float, float, float]
    support_area_mm2: float
    #: the support columns' volume (None in a report kept before it was measured)
    support_volume_mm3: float | None
    stable: bool
    min_gap_mm: float | None
    min_bore_mm: float | None
    findings: tuple[Finding, ...]
    data: dict

    @classmethod
    def from_dict(cls, d: dict) -> "PrintReport":
        return cls(pose=tuple(map(tuple, d["pose"])), pose_mode=d["pose_mode"],
                   translation_mm=tuple(d["translation_mm"]), mm_per_unit=d["mm_per_unit"],
                   size_mm=tuple(d["size_mm"]), support_area_mm2=d["support_area_mm2"],
                   support_volume_mm3=d.get("support_volume_mm3"), stable=d["stable"], min_gap_mm=d["min_gap_mm"], min_bore_mm=d["min_bore_mm"],
                   findings=tuple(Finding(f["check"], f["severity"], f["message"],
                                          np.asarray(f["indices"], np.int64), f["element"],
                                          f.get("location"), f.get("value"))
                                  for f in d["findings"]),
                   data=d)

    @classmethod
    def from_json(cls, text: str) -> "PrintReport | None":
        """The print checks a sculpture keeps, or None for ``""`` (not run)."""
        return cls.from_dict(json.loads(text)) if text else None

    def to_json(self) -> str:
        return json.dumps(self.data)

    def errors(self) -> list[str]:
        """The messages of the findings that fail the print."""
        return [f.message for f in self.findings if f.severity == ERROR]

    def size_text(self) -> str:
        return size_text(self.size_mm)


def size_text(size_mm) -> str:
    """A printed size, as the panels and reports say it: ``59.0 × 59.0 × 81.0 mm``."""
    return " × ".join(f"{v:.1f}" for v in size_mm) + " mm"
