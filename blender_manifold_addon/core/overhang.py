"""Overhangs: faces that look down more steeply than the printer can bridge.

A face overhangs when its outward normal points down and the face leans
further than ``overhang_angle`` from the vertical: ``-n_z > sin(angle)``.
Faces lying on the bed are not overhangs. The support an overhang needs is
measured by its footprint (the overhanging faces' area projected onto the
bed, the area the support's top meets) and by the columns under it
(``support``: their volume, down to the bed or the part below, their
outline, and the filament they take)."""

from dataclasses import dataclass

import numpy as np

from .findings import WARNING, Finding
from .printer import PrinterSettings
from .support import Support, support
from .vectors import row_norms

#: entries of one (faces × candidates) block, to bound memory
_BLOCK = 1 << 22


def face_frames(vertices: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit outward normals (m, 3) and areas (m,) of the triangles."""
    p = vertices[triangles]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    double = row_norms(cross)
    return cross / np.maximum(double, 1e-300)[:, None], 0.5 * double


def _overhanging(down_dot: np.ndarray, heights: np.ndarray, triangles: np.ndarray,
                 settings: PrinterSettings) -> np.ndarray:
    """Which faces overhang, per column of ``down_dot`` (normal · the
    direction to the bed) and ``heights`` (per vertex, along that direction,
    the bed at the largest)."""
    bed = heights.max(axis=0) - settings.bed_tolerance
    low = heights >= bed  # per vertex first: an eighth of the bytes of the corners' heights
    on_bed = low[triangles[:, 0]] & low[triangles[:, 1]] & low[triangles[:, 2]]
    return (down_dot > np.sin(np.radians(settings.overhang_angle))) & ~on_bed


def support_areas(vertices: np.ndarray, triangles: np.ndarray, downs: np.ndarray,
                  settings: PrinterSettings, frames=None) -> tuple[np.ndarray, np.ndarray]:
    """For each unit direction in ``downs`` (k, 3) taken as the direction to
    the bed: the projected overhang area, and the volume of its columns were
    they all to stand on the bed (an upper bound of ``support``'s)."""
    normals, areas = face_frames(vertices, triangles) if frames is None else frames
    centres = vertices[triangles].mean(axis=1)
    step = max(1, _BLOCK // max(len(triangles), 1))
    area, volume = [], []
    for s in range(0, len(downs), step):
        d = downs[s:s + step].T
        dot = normals @ d
        heights = vertices @ d
        over = _overhanging(dot, heights, triangles, settings)
        footprint = np.where(over, areas[:, None] * dot, 0.0)
        area.append(footprint.sum(axis=0))
        volume.append(np.einsum("ij,ij->j", footprint, heights.max(axis=0) - centres @ d))
    return (np.concatenate(area), np.concatenate(volume)) if area else (np.zeros(0),) * 2


@dataclass
class Overhang:
    faces: np.ndarray
    area_mm2: float
    support_area_mm2: float
    #: per face of the mesh: 1 where it overhangs, else 0 (a face attribute)
    mask: np.ndarray
    columns: Support

    def findings(self, settings: PrinterSettings) -> list[Finding]:
        if not len(self.faces):
            return []
        return [Finding("overhang", WARNING,
                        f"{len(self.faces)} triangles ({self.area_mm2:.1f} mm²) lean more than "
                        f"{settings.overhang_angle:g}° from the vertical and need support under "
                        f"{self.support_area_mm2:.1f} mm² ({self.columns.volume_mm3:.0f} mm³ of "
                        f"columns)", self.faces,
                        value=self.support_area_mm2)]


def overhang(posed: np.ndarray, triangles: np.ndarray, settings: PrinterSettings,
             frames: tuple[np.ndarray, np.ndarray] | None = None) -> Overhang:
    """The overhang map of ``posed`` (millimetres, bed at the lowest z)."""
    normals, areas = face_frames(posed, triangles) if frames is None else frames
    dot = -normals[:, 2]
    mask = _overhanging(dot, -posed[:, 2], triangles, settings)
    faces = np.flatnonzero(mask)
    return Overhang(faces, float(areas[faces].sum()), float(areas[faces] @ dot[faces]),
                    mask.astype(np.uint8), support(posed, triangles, normals, areas, faces))
