"""Command line: ``python -m blender_manifold_addon.core INPUT.obj [options]``.

Exit status: 0 success, 1 a print check failed (nothing written; with
--allow-invalid the output is written and the status is 0), 2 bad input (one
``error:`` line on stderr, nothing written); 130 or 143 when interrupted by
SIGINT or SIGTERM (nothing written, no temporary file left)."""

import argparse
import contextlib
import json
import signal
import sys
import tempfile
import threading
import time
import warnings
from collections.abc import Iterator, Sequence

from pathlib import Path

import numpy as np

from . import outputs, printing
from ..names import LEVELS, MAX_LEVELS
from .checks import MIN_WALL
from .errors import MeshError
from .findings import ERROR
from .io import MeshFileError, obj_writer, read_obj, stl_writer
from .mesh import PolyMesh
from .pipeline import Build, build, thickness_problem
from .pose import MODES
from .refereeing import keep_case, referee_problem
from .printer import scale_problem
from .threemf import write_3mf

DEFAULT_THICKNESS = 2.0


class Parser(argparse.ArgumentParser):
    """argparse that says a bad argument as every other bad input is said: one line
    beginning ``error:`` on stderr, exit status 2 (not the usage and the program's name)."""

    def error(self, message: str) -> None:
        print(f"error: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def add_build_options(p: argparse.ArgumentParser) -> None:
    """The options of a build's outputs and checks, shared with the Blender batch entry
    (each entry says its own ``--levels`` and ``--thickness``: their defaults differ)."""
    p.add_argument("--stl", help="write the solid as binary STL")
    p.add_argument("--ascii", action="store_true", help="write ASCII STL instead of binary")
    p.add_argument("--obj", help="write the solid (or, without a thickness, the subdivided "
                                 "surface) as OBJ")
    p.add_argument("--json", action="store_true", help="print a JSON report on stdout")
    p.add_argument("--no-even", action="store_true",
                   help="offset along vertex normals instead of keeping the wall even")
    p.add_argument("--keep-corners", action="store_true",
                   help="keep border vertices with a single face as corners")
    p.add_argument("--no-intersections", action="store_true",
                   help="skip the self-intersection check")
    p.add_argument("--min-wall", type=float, default=MIN_WALL, metavar="FRACTION",
                   help=f"fail a wall thinner than this fraction of the thickness "
                        f"(default {MIN_WALL})")
    p.add_argument("--max-memory", type=float, metavar="GB",
                   help="refuse a build that would need more memory than this "
                        "(default: the memory available; inf: no bound)")
    p.add_argument("--allow-invalid", action="store_true",
                   help="write the output and exit 0 even when a print check fails "
                        "(the failures are still listed)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--print-checks", action="store_true",
                   help="check the solid as a print: pose, overhangs, stability, gaps between "
                        "walls, bores, fit on the bed (implied by --pose, --fit-mm, --3mf)")
    p.add_argument("--pose", choices=MODES,
                   help="how the piece lies on the bed: as modelled, standing on its lowest "
                        "stable base, or the stable pose with the least support (default model)")
    p.add_argument("--fit-mm", type=float, metavar="MM",
                   help="scale the print so that its longest side is this long")
    p.add_argument("--3mf", dest="three_mf", metavar="OUT.3mf",
                   help="write the solid, posed on the bed, as 3MF in millimetres")


def memory_limit(args: argparse.Namespace) -> float | None:
    """The bytes ``--max-memory`` allows (infinite for ``inf`` or more GB than
    a float holds as bytes), or None for the memory available."""
    return None if args.max_memory is None else args.max_memory * 1e9


def wants_print_checks(args: argparse.Namespace) -> bool:
    return bool(args.print_checks or args.pose or args.fit_mm or args.three_mf)


def parser() -> argparse.ArgumentParser:
    p = Parser(
        prog="python -m blender_manifold_addon.core",
        description="Classify a 2-manifold control mesh (OBJ), subdivide it with Catmull-Clark "
                    "and thicken it into a printable solid, orientable or not.")
    p.add_argument("input", help="control mesh, Wavefront OBJ")
    p.add_argument("--levels", type=int, default=LEVELS,
                   help=f"Catmull-Clark levels (default {LEVELS}, at most {MAX_LEVELS})")
    p.add_argument("--thickness", type=float,
                   help=f"wall thickness in model units; builds the solid (default "
                        f"{DEFAULT_THICKNESS} when --stl is given)")
    add_build_options(p)
    p.add_argument("--mm-per-unit", type=float, default=1.0,
                   help="millimetres per model unit, for the print checks and 3MF (default 1)")
    return p


class StderrProgress:
    """One line per stage on stderr, with elapsed time."""

    def __init__(self):
        self.start = time.perf_counter()

    def __call__(self, stage: str, fraction: float) -> None:
        print(f"[{100 * fraction:3.0f}%] {stage} ({time.perf_counter() - self.start:.2f} s)",
              file=sys.stderr, flush=True)


def fail(message: str) -> int:
    print(f"error: {message}", file=sys.stderr)
    return 2


def check_options(args: argparse.Namespace) -> str | None:
    """An error message for bad build options or output paths, or None."""
    if args.levels is not None and args.levels < 0:
        return f"--levels must be 0 or more, got {args.levels}"
    if not 0 <= args.min_wall <= 1:
        return f"--min-wall must be a fraction from 0 to 1, got {args.min_wall}"
    if args.max_memory is not None and not args.max_memory > 0:
        return f"--max-memory must be positive, got {args.max_memory}"
    for name in ("fit_mm", "mm_per_unit"):
        value = getattr(args, name, None)
        if value is not None and not 0 < value < float("inf"):
            return f"--{name.replace('_', '-')} must be a positive number, got {value}"
    problem = scale_problem(getattr(args, "mm_per_unit", None), args.fit_mm)
    if problem:
        return problem
    try:
        checked = [outputs.target(path) for path in output_paths(args)]
    except OSError as err:
        return str(err)
    if len(set(checked)) < len(checked):
        return "two outputs name the same file"
    if args.thickness is not None:
        problem = thickness_problem(args.thickness)
        return problem and f"--{problem}"
    return None


def output_paths(args: argparse.Namespace) -> list[str]:
    """The files the options ask for (``--blend``, ``--png`` and
    ``--skeleton-png`` in the batch)."""
    return [p for p in (args.stl, args.obj, args.three_mf, getattr(args, "blend", None),
                        getattr(args, "png", None), getattr(args, "skeleton_png", None)) if p]


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C, so that temporary files are cleaned up."""


def _terminate(signum, frame):
    raise Terminated()


@contextlib.contextmanager
def interrupts_as_errors() -> Iterator[None]:
    """SIGTERM raises ``Terminated`` while this runs (where a handler can be
    set: in the main thread)."""
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if main_thread else None
    try:
        yield
    finally:
        if main_thread:
            signal.signal(signal.SIGTERM, previous)


def interrupted(err: KeyboardInterrupt) -> int:
    """Report an interrupt in one line; the exit status of the signal."""
    sig = signal.SIGTERM if isinstance(err, Terminated) else signal.SIGINT
    print(f"error: interrupted by {sig.name}", file=sys.stderr)
    return 128 + sig


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        with interrupts_as_errors():
            return _main(args)
    except KeyboardInterrupt as err:
        return interrupted(err)


def _main(args):
    problem = check_options(args)
    if problem:
        return fail(problem)
    try:
        mesh = read_obj(args.input)
    except MeshFileError as err:
        return fail(str(err))
    except OSError as err:
        return fail(f"{args.input}: {err.strerror or err}")
    thickness = args.thickness
    if thickness is None and (args.stl or wants_print_checks(args)):
        thickness = DEFAULT_THICKNESS
    return run_build(mesh, args, thickness, source=args.input)


def run_build(mesh: PolyMesh, args: argparse.Namespace, thickness: float | None,
              source: str) -> int:
    """Build ``mesh`` as the options say, write the outputs, print the report;
    returns the exit status. ``source`` names the input in error messages."""
    progress = None if args.quiet else StderrProgress()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = build(mesh, args.levels, thickness, even=not args.no_even,
                           keep_corners=args.keep_corners,
                           intersections=not args.no_intersections, min_wall=args.min_wall,
                           memory=memory_limit(args), progress=progress)
        for w in caught:
            print(f"warning: {w.message}", file=sys.stderr)
    except MeshError as err:
        return fail(f"{source}: {err}")

    report = result.report
    ok = report is None or report.valid
    problems = [] if ok else list(report.problems)
    try:
        printed = print_checks(result, args) if wants_print_checks(args) and result.solid \
            else None
    except MeshError as err:  # the print checks' memory budget
        return fail(f"{source}: {err}")
    if printed is not None:
        problems += [f.message for f in printed[1].findings if f.severity == ERROR]
        ok = not problems
    for problem in problems:
        print(f"check failed: {problem}", file=sys.stderr)
    held = report is not None and unconfirmed(result)
    if held:  # manifold3d has not confirmed our proof: nothing leaves, even invalid
        print(f"check failed: {held}", file=sys.stderr)
    elif ok or args.allow_invalid:
        out_mesh = result.solid.mesh if result.solid is not None else result.surface.mesh()
        try:
            with outputs.Outputs() as out:
                if args.stl:
                    out.add(args.stl, outputs.file_writer(stl_writer(out_mesh, args.ascii)))
                if args.obj:
                    out.add(args.obj, outputs.file_writer(obj_writer(out_mesh)))
                if args.three_mf:
                    posed, _ = printed
                    out.add(args.three_mf, lambda tmp: write_3mf(
                        tmp, posed, out_mesh.triangles(), title=Path(source).stem))
        except OSError as err:
            return fail(f"cannot write output: {err}")
    if args.json:
        out_report = result.as_dict()
        if printed is not None:
            out_report["print"] = printed[1].as_dict()
            out_report["timings"] = {**out_report.get("timings", {}), **printed[1].timing_dict()}
        json.dump(out_report, sys.stdout, indent=1)
        print()
    return 0 if (ok or args.allow_invalid) and not held else 1


#: where the command line keeps solids our proof and manifold3d disagree on
DISAGREEMENTS = Path(tempfile.gettempdir()) / "blender_manifold_addon-disagreements"


def unconfirmed(result: Build) -> str | None:
    """Why manifold3d keeps the solid of ``result`` from leaving (its report
    judged, ``refereeing``), or None; a case the verdicts differ on is kept."""
    report = result.report
    problem = referee_problem(report.manifold, report.disagreement)
    if report.disagreement:
        mesh = result.solid.mesh
        problem += f" ({keep_case(DISAGREEMENTS, mesh.vertices, mesh.triangles(), report)})"
    return problem


def print_checks(result: Build, args: argparse.Namespace
                 ) -> tuple[np.ndarray, printing.PrintReport]:
    """(posed vertices in mm, ``printing.PrintReport``) of the built solid."""
    solid = result.solid.mesh
    return printing.check_print(solid.vertices, solid.triangles(),
                                mm_per_unit=getattr(args, "mm_per_unit", 1.0),
                                pose=args.pose or "model", fit_mm=args.fit_mm,
                                memory=memory_limit(args),
                                thinnest_wall=result.report and result.report.min_wall["value"])
