"""Headless builds in Blender: sculptures and single features.

    python -m blender_manifold_addon.batch SCULPTURE [--set FEATURE.PARAM=VALUE ...]
        [--levels N] [--thickness MM] [--stl OUT] [--obj OUT] [--blend OUT]
        [--png OUT] [--skeleton-png OUT [--stage STAGE]] [--json] [--allow-invalid] [--variant K]
    python -m blender_manifold_addon.batch SCULPTURE --explore [--json]
    python -m blender_manifold_addon.batch --feature KIND [--set NAME=VALUE ...]
        [--levels N] [--thickness T] [--stl OUT] [--obj OUT] [--json]
    python -m blender_manifold_addon.batch --list-examples | --list-features
    blender -b [FILE.blend] --python blender_manifold_addon/batch.py -- ARGS

SCULPTURE is an example name, a build script (.py with a ``build()``) or a
.blend file with sculptures in it; under ``blender -b FILE.blend`` it may be
left out. Sculptures are built with their own settings unless ``--levels``
or ``--thickness`` (the printed wall, in millimetres) say otherwise, and
written in millimetres. The print checks run on a sculpture's solid in
millimetres (its own scale); ``--json`` then reports their ``print`` block
and a failed check (an error finding) fails the build. A feature is created in a fresh empty scene from its
Geometry Nodes group and built by the core pipeline as a printable test
piece, in model units. The first form needs the bpy module; under ``blender
-b --python`` the arguments after ``--`` are used. Exit status as the core
CLI: 0 success, 1 a print check failed (nothing written; with
--allow-invalid written anyway, status 0), 2 bad input (one ``error:`` line on stderr).
"""

import contextlib
import json
import os
import sys

if __package__ in (None, ""):
    # run as a script by ``blender --python``: make the package importable
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    __package__ = "blender_manifold_addon"  # noqa: A001

from . import examples  # noqa: E402
from .core import cli  # noqa: E402
from .generators import KINDS  # noqa: E402
from .model.settings import SETTINGS, SKELETON_STAGES  # noqa: E402
from .names import LEVELS  # noqa: E402


def parser():
    p = cli.Parser(prog="python -m blender_manifold_addon.batch",
                                description="Build features into printable test pieces "
                                            "in headless Blender.")
    p.add_argument("sculpture", nargs="?",
                   help="example name, build script (.py) or .blend file")
    p.add_argument("--feature", help="build one feature kind instead (see --list-features)")
    p.add_argument("--set", action="append", default=[], metavar="[FEATURE.]PARAM=VALUE",
                   help="set a parameter (repeatable); FEATURE is the object's name")
    p.add_argument("--list-features", action="store_true",
                   help="print every kind with its parameters as JSON")
    p.add_argument("--list-examples", action="store_true",
                   help="print every example sculpture's name and description as JSON")
    p.add_argument("--blend", help="save the built scene as a .blend file")
    p.add_argument("--png", help="render the built solid to a PNG picture")
    p.add_argument("--jitter", type=int, metavar="SEED",
                   help="break the sculpture's symmetry: copies made independent, features "
                        "and parameters perturbed by a smooth field drawn from SEED (the same "
                        "seed gives the same sculpture)")
    p.add_argument("--jitter-amount", type=float, metavar="A",
                   help="how far --jitter perturbs, as a fraction of each feature's size "
                        "(default 0.05, at most 1)")
    p.add_argument("--grade", metavar="SCALE[,TURN]",
                   help="graded symmetry breaking (Fig. 19): the symmetry copies made "
                        "independent, copy k scaled by SCALE**k about the origin and turned "
                        "by k*TURN degrees about z (before any --jitter)")
    p.add_argument("--skeleton-png", metavar="PNG",
                   help="render the sculpture's skeleton (its control mesh, features and "
                        "connecting mesh coloured by kind) to a PNG picture")
    p.add_argument("--stage", choices=tuple(SKELETON_STAGES),
                   help="draw in --skeleton-png only a stage of the modelling: "
                        + "; ".join(f"{k}: {v}" for k, v in SKELETON_STAGES.items())
                        + "; framed as the whole skeleton is")
    p.add_argument("--explore", action="store_true",
                   help="list the variants the orientation choices of the sculpture's bands "
                        "and tubes allow, by borders, sides, χ and genus (builds nothing)")
    p.add_argument("--variant", type=int, metavar="K",
                   help="build variant K of --explore's list instead of the sculpture")
    levels, wall = SETTINGS["levels"], SETTINGS["thickness_mm"]
    p.add_argument("--levels", type=int,
                   help=f"Catmull-Clark levels, {levels.min}–{levels.max} (default: each "
                        f"sculpture's own setting; a --feature test piece {LEVELS})")
    p.add_argument("--thickness", type=float, metavar="T",
                   help=f"the wall: for a sculpture the printed wall in millimetres, at least "
                        f"{wall.min:g} (default: its own setting); for a --feature test piece "
                        f"in model units (default: the kind's test wall)")
    cli.add_build_options(p)
    return p


class BadInput(ValueError):
    pass


def parse_settings(kind, items):
    """NAME=VALUE strings into clamped values; BadInput names the culprit."""
    out = {}
    for item in items:
        name, eq, text = item.partition("=")
        if not eq:
            raise BadInput(f"--set {item!r}: expected NAME=VALUE")
        try:
            out[name], warning = kind.parse(name, text)
        except ValueError as err:
            raise BadInput(f"--set {item}: {err}") from None
        if warning:
            print(f"warning: {warning}", file=sys.stderr)
    return out


def list_features():
    return [{"name": k.name, "label": k.label, "description": k.description,
             "params": [p.as_dict() for p in k.params],
             "ports": [port.name for port in k.ports]} for k in KINDS.values()]


def feature_mesh(kind, values):
    """Create the feature in a fresh empty scene and read back its evaluated mesh."""
    import bpy

    from .model import features
    from .bl.mesh import evaluated_feature

    bpy.ops.wm.read_homefile(use_empty=True)
    obj = features.create(kind, values)
    found = features.errors(obj)  # those only its Blender object tells: a sweep's path
    if found:
        raise BadInput("; ".join(found))
    return evaluated_feature(obj)


def write_json(value, report):
    json.dump(value, report, indent=1)
    print(file=report)


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        with cli.interrupts_as_errors(), report_on_stdout() as report:
            return run(args, report)
    except KeyboardInterrupt as err:
        return cli.interrupted(err)


def run(args, report):
    """The batch's work for parsed ``args``; JSON goes to ``report`` (the real stdout)."""
    if args.list_features or args.list_examples:
        listing = list_features() if args.list_features else \
            [examples.summary(examples.module(n)) for n in examples.available()]
        write_json(listing, report)
        return 0
    if args.feature and args.sculpture:
        return cli.fail("give a sculpture or --feature KIND, not both")
    if not args.feature:
        if args.explore:
            return explore_sculptures(args, report)
        return build_sculptures(args, report)
    if args.blend or args.png or args.skeleton_png or args.stage or args.jitter is not None \
            or args.jitter_amount is not None or args.explore or args.variant is not None \
            or args.grade is not None:
        return cli.fail("--blend, --png, --skeleton-png, --stage, --jitter, --grade, --explore "
                        "and --variant are for sculptures, not --feature test pieces")
    if args.levels is None:
        args.levels = LEVELS
    kind = KINDS.get(args.feature)
    if kind is None:
        return cli.fail(f"unknown feature kind {args.feature!r}; "
                        f"known: {', '.join(KINDS)}")
    try:
        values = kind.values(parse_settings(kind, args.set))
    except BadInput as err:
        return cli.fail(str(err))
    if kind.errors(values):
        return cli.fail(f"{kind.name}: {'; '.join(kind.errors(values))}")
    problem = cli.check_options(args)
    if problem:
        return cli.fail(problem)
    try:
        mesh = feature_mesh(kind, values).mesh
    except BadInput as err:
        return cli.fail(str(err))
    # a test piece is always thickened, by default with the kind's test wall
    thickness = args.thickness or kind.test_thickness(values)
    with contextlib.redirect_stdout(report):
        return cli.run_build(mesh, args, thickness, source=f"feature {kind.name}")


def build_sculptures(args, report):
    """Model or open the sculptures, build each, write the outputs; the exit status."""
    from .headless import sculpture_batch as sb

    problem = cli.check_options(args) or sb.jitter_problem(args) or sb.grade_problem(args) \
        or sb.stage_problem(args)
    if problem:
        return cli.fail(problem)
    progress = None if args.quiet else cli.StderrProgress()
    try:
        status, reports = sb.build_all(args, progress)
    except sb.BadInput as err:
        return cli.fail(str(err))
    except OSError as err:
        return cli.fail(f"cannot write output: {err}")
    if args.json:
        write_json(reports[0] if len(reports) == 1 else reports, report)
    return status


def explore_sculptures(args, report):
    """List the variants of every sculpture (``moves.explore_table``); the exit status."""
    from .headless import sculpture_batch as sb
    from .services import moves

    if args.variant is not None or args.jitter is not None or any(
            getattr(args, name) for name in ("stl", "obj", "blend", "png", "skeleton_png",
                                             "stage")):
        return cli.fail("--explore lists variants and builds nothing: drop the outputs (and "
                        "--variant, --jitter), or build one with --variant K")
    try:
        collections, _ = sb.load(args.sculpture)
        sb.apply_settings(collections, args.set)
        tables = [moves.explore_table(c) for c in collections]
    except sb.BadInput as err:
        return cli.fail(str(err))
    except moves.MoveError as err:
        return cli.fail(f"--explore: {err}")
    if args.json:
        write_json(tables[0] if len(tables) == 1 else tables, report)
    else:
        report.write("".join(moves.explore_text(t) for t in tables))
    return 0


@contextlib.contextmanager
def report_on_stdout():
    """A stream on the real stdout for the JSON report, while everything else
    written to stdout goes to stderr: Blender's messages come both from C (from
    5.2 on, a colour-management line as bpy is imported when OCIO is set) and
    through ``sys.stdout`` (operator reports such as "Saved copy as")."""
    sys.stdout.flush()
    report = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    try:
        yield report
    finally:
        sys.stdout.flush()
        report.flush()
        os.dup2(report.fileno(), 1)
        report.close()


def blender_argv():
    """Arguments after ``--`` when run by ``blender --python``."""
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


if __name__ == "__main__":
    sys.exit(main(blender_argv() if "--" in sys.argv else None))
