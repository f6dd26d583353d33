"""Command line: ``python -m blender_manifold_addon.core INPUT.obj [options]``.

Exit status: 0 success, 1 a print check failed (nothing written; with
--allow-invalid the output is written and the status is 0), 2 bad input (one
``error:`` line on stderr, nothing written)."""

import argparse
import json
import sys
import time
import warnings

from .errors import MeshError
from .io import MeshFileError, read_obj, write_obj, write_stl
from .pipeline import build

DEFAULT_THICKNESS = 2.0


def add_build_options(p):
    """Options shared with the Blender batch entry."""
    p.add_argument("--levels", type=int, default=3, help="Catmull-Clark levels (default 3)")
    p.add_argument("--thickness", type=float,
                   help=f"wall thickness; builds the solid (default {DEFAULT_THICKNESS} "
                        "when --stl is given)")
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
    p.add_argument("--allow-invalid", action="store_true",
                   help="write the output and exit 0 even when a print check fails "
                        "(the failures are still listed)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def parser():
    p = argparse.ArgumentParser(
        prog="python -m blender_manifold_addon.core",
        description="Classify a 2-manifold control mesh (OBJ), subdivide it with Catmull-Clark "
                    "and thicken it into a printable solid, orientable or not.")
    p.add_argument("input", help="control mesh, Wavefront OBJ")
    add_build_options(p)
    return p


class StderrProgress:
    """One line per stage on stderr, with elapsed time."""

    def __init__(self):
        self.start = time.perf_counter()

    def __call__(self, stage, fraction):
        print(f"[{100 * fraction:3.0f}%] {stage} ({time.perf_counter() - self.start:.2f} s)",
              file=sys.stderr, flush=True)


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    return 2


def check_options(args):
    """An error message for bad build options, or None."""
    if args.levels < 0:
        return f"--levels must be 0 or more, got {args.levels}"
    if args.thickness is not None and not args.thickness > 0:
        return f"--thickness must be positive, got {args.thickness}"
    return None


def main(argv=None):
    args = parser().parse_args(argv)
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
    if thickness is None and args.stl:
        thickness = DEFAULT_THICKNESS
    return run_build(mesh, args, thickness, source=args.input)


def run_build(mesh, args, thickness, source):
    """Build ``mesh`` as the options say, write the outputs, print the report;
    returns the exit status. ``source`` names the input in error messages."""
    progress = None if args.quiet else StderrProgress()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = build(mesh, args.levels, thickness, even=not args.no_even,
                           keep_corners=args.keep_corners,
                           intersections=not args.no_intersections, progress=progress)
        for w in caught:
            print(f"warning: {w.message}", file=sys.stderr)
    except MeshError as err:
        return fail(f"{source}: {err}")

    report = result.report
    ok = report is None or report.valid
    if not ok:
        for problem in report.problems:
            print(f"check failed: {problem}", file=sys.stderr)
    if ok or args.allow_invalid:
        out_mesh = result.solid.mesh if result.solid is not None else result.surface.mesh()
        try:
            if args.stl:
                write_stl(args.stl, out_mesh, ascii=args.ascii)
            if args.obj:
                write_obj(args.obj, out_mesh)
        except OSError as err:
            return fail(f"cannot write output: {err}")
    if args.json:
        json.dump(result.as_dict(), sys.stdout, indent=1)
        print()
    return 0 if ok or args.allow_invalid else 1
