"""Print checks of a sculpture's result object: ``core.printing.check_print``
on the built solid, with the sculpture's pose, scale and printer.

``run`` stores the report on the sculpture (``PrintSettings.report``, JSON
saved in the .blend) with each finding's faces restated as faces of the
result object (the core checks its triangles), and writes the overhang map
onto the result as a face attribute and a colour. The checks are slow, so
they run on request (Run Print Checks, Make Printable, 3MF export), never on
a live rebuild; ``stale`` tells a report of an older build or older settings.
"""

import functools
import json
from dataclasses import replace

import numpy as np

from ..model import sculpture
from ..bl.mesh import to_polymesh
from ..core.reports import PrintReport
from ..core.printing import check_print
from ..model.print_settings import fit, printer_of
from . import build
from ..names import OVERHANG_ATTRIBUTE, OVERHANG_COLOR

COLORS = {False: (0.8, 0.8, 0.8, 1.0), True: (0.9, 0.15, 0.1, 1.0)}


def checked_key(collection) -> str:
    """What a print check of the sculpture reads: its build and its print settings."""
    s = sculpture.settings(collection)
    p = s.printing
    return json.dumps([s.built_from, s.mm_per_unit, p.pose, fit(p),
                       printer_of(p).as_dict()])


def _result(collection):
    obj = sculpture.result_of(collection)
    if obj is None or obj.type != "MESH" or not len(obj.data.polygons):
        raise build.ExportError(f"{collection.name} has no printable result yet: build it "
                                    f"first")
    return obj


def _thinnest_wall(collection):
    """The build's thinnest wall, in model units, if it measured one."""
    report = sculpture.report_of(collection)
    return report.solid.min_wall if report is not None and report.solid else None


def run(collection) -> dict:
    """Check the sculpture's result as a print; returns (and stores) the report."""
    s = sculpture.settings(collection)
    obj = _result(collection)
    poly = to_polymesh(obj.data)
    face_of = np.repeat(np.arange(poly.n_faces), poly.face_sizes - 2)
    _, report = check_print(poly.vertices, poly.triangles(), printer_of(s.printing),
                            s.mm_per_unit, s.printing.pose, fit(s.printing),
                            thinnest_wall=_thinnest_wall(collection))
    # a finding's triangles → the result's faces
    findings = [replace(f, indices=np.unique(face_of[f.indices])) if f.element == "face" else f
                for f in report.findings]
    kept = PrintReport.from_dict({**report.as_dict(), "findings": [f.as_dict() for f in findings]})
    over = np.zeros(poly.n_faces, bool)
    over[face_of[report.overhang.mask.astype(bool)]] = True
    _write_overhang(obj.data, over)
    s.printing.report = kept.to_json()
    s.printing.checked_from = checked_key(collection)
    return kept


def _write_overhang(mesh, over):
    for name in (OVERHANG_ATTRIBUTE, OVERHANG_COLOR):
        old = mesh.attributes.get(name)
        if old is not None:
            mesh.attributes.remove(old)
    mesh.attributes.new(OVERHANG_ATTRIBUTE, "BOOLEAN", "FACE").data.foreach_set("value", over)
    sizes = np.empty(len(mesh.polygons), np.int64)
    mesh.polygons.foreach_get("loop_total", sizes)
    colour = np.where(np.repeat(over, sizes)[:, None], COLORS[True], COLORS[False])
    mesh.color_attributes.new(OVERHANG_COLOR, "BYTE_COLOR", "CORNER").data.foreach_set(
        "color", colour.astype(np.float32).ravel())
    mesh.update()


@functools.lru_cache(maxsize=8)
def _parse(text):
    return PrintReport.from_json(text)


def report_of(collection) -> PrintReport | None:
    """The last print check's report (``core.reports.PrintReport``), or None; parsed once
    per report (panels redraw often)."""
    return _parse(sculpture.settings(collection).printing.report)


def stale(collection) -> bool:
    """Whether the last print check is of another build or other settings, or of a result
    the artist has since deleted."""
    p = sculpture.settings(collection).printing
    return bool(p.report) and (p.checked_from != checked_key(collection)
                               or sculpture.result_of(collection) is None)


def current_report(collection) -> PrintReport:
    """The print report of the result as it is now: the stored one, or a new check."""
    report = report_of(collection)
    return run(collection) if report is None or stale(collection) else report


def posed_vertices(collection, report: PrintReport) -> np.ndarray:
    """The result's vertices in millimetres as the report poses them on the bed."""
    poly = to_polymesh(_result(collection).data)
    rotation = np.asarray(report.pose)
    return (poly.vertices * report.mm_per_unit) @ rotation.T + np.asarray(report.translation_mm)
