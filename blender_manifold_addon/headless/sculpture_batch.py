"""The batch entry's sculpture builds: an example by name, a build script or
a .blend file, parameter overrides, and the outputs (STL/OBJ in millimetres,
the built .blend, a picture, a JSON report).

Every output path is checked before the build; each output is written to a
temporary file in its folder, and all are renamed into place together, only
after every sculpture passed its checks (or ``--allow-invalid``), so a
failed build never clobbers an earlier good file (``core.outputs``)."""

import sys
import time
from dataclasses import replace
from pathlib import Path

import bpy
import numpy as np

from ..services import display, grade, jitter
from .. import examples
from ..assembly import stages
from ..model import features, sculpture
from ..model.settings import SETTINGS, BuildSettings
from ..core import io, outputs, printing, referee
from ..core.budget import BudgetError
from ..core.cli import memory_limit, wants_print_checks
from ..core.findings import ERROR
from ..core.threemf import write_3mf
from ..services import build
from ..names import SCULPTURE_SETTINGS, VIEW_PROPERTY



def view_of(collection):
    view = collection.get(VIEW_PROPERTY)
    return view.to_dict() if view is not None else {}


class BadInput(ValueError):
    """Bad arguments or a broken script: exit 2 with this message."""


def ensure_registered():
    """The sculpture settings on collections, whether or not the add-on is
    enabled (``python -m`` with the bpy module has no add-ons enabled;
    ``blender -b`` may have it installed, and then it is already there)."""
    if SCULPTURE_SETTINGS not in bpy.types.Collection.bl_rna.properties:
        for cls in sculpture.classes:
            bpy.utils.register_class(cls)
        sculpture.register()


def load(source):
    """Set the scene up from ``source``; returns (sculpture collections, seconds
    spent modelling). ``source`` None uses the file Blender already opened."""
    start = time.perf_counter()
    ensure_registered()
    if source is None:
        if not bpy.data.filepath:
            raise BadInput("give a sculpture: an example name (see --list-examples), a build "
                           "script (.py) or a .blend file")
    elif source.endswith(".blend"):
        if not Path(source).is_file():
            raise BadInput(f"{source}: no such file")
        try:
            bpy.ops.wm.open_mainfile(filepath=str(Path(source).resolve()))
        except RuntimeError as err:  # not a .blend file, or a damaged one
            raise BadInput(f"{source}: cannot open: {str(err).strip()}") from None
    else:
        run_script(source)
    found = [c for c in bpy.data.collections if sculpture.is_sculpture(c)]
    if not found:
        raise BadInput(f"{source or bpy.data.filepath}: has no sculptures")
    return found, time.perf_counter() - start


def script_module(source):
    if source.endswith(".py"):
        if not Path(source).is_file():
            raise BadInput(f"{source}: no such file")
        try:
            return examples.load_script(source)
        except (Exception, SystemExit) as err:  # a broken script is bad input
            raise BadInput(f"{source}: {type(err).__name__}: {err}") from None
    try:
        return examples.module(source)
    except KeyError:
        raise BadInput(f"unknown example {source!r}; known: "
                       f"{', '.join(examples.available())}") from None


def run_script(source):
    """A fresh empty scene modelled by the script's ``build()``."""
    mod = script_module(source)
    bpy.ops.wm.read_homefile(use_empty=True)
    ensure_registered()
    try:
        coll = mod.build()
    except (Exception, SystemExit) as err:  # a broken script is bad input, said in one line
        raise BadInput(f"{source}: build() failed: {type(err).__name__}: {err}") from None
    if getattr(mod, "VIEW", None) and coll is not None:
        coll[VIEW_PROPERTY] = mod.VIEW  # kept in a saved .blend too


def apply_settings(collections, items):
    """``--set FEATURE.PARAM=VALUE`` on the sculptures' feature objects."""
    by_name = {o.name: o for c in collections for o in sculpture.feature_objects(c)}
    for item in items:
        target, eq, text = item.partition("=")
        name, dot, param = target.rpartition(".")
        if not eq or not dot:
            raise BadInput(f"--set {item!r}: expected FEATURE.PARAM=VALUE")
        obj = by_name.get(name)
        if obj is None:
            raise BadInput(f"--set {item}: no feature named {name!r} (features: "
                           f"{', '.join(sorted(by_name))})")
        try:
            value, warning = features.kind_of(obj).parse(param, text)
        except ValueError as err:
            raise BadInput(f"--set {item}: {name}: {err}") from None
        if warning:
            print(f"warning: {name}.{warning}", file=sys.stderr)
        features.set_params(obj, {param: value})
    bpy.context.view_layer.update()


def output_path(path, collection, many):
    """The path for one sculpture's output; with several, the name is appended."""
    if not many:
        return path
    p = Path(path)
    return str(p.with_name(f"{p.stem}-{bpy.path.clean_name(collection.name)}{p.suffix}"))


def save_blend(out, path):
    # into a new temporary folder: no file there yet, so Blender makes no .blend1 backup
    out.add(path, lambda tmp: bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True,
                                                          compress=True))


def write_outputs(out, collection, args, many, posed=None):
    """Stage the sculpture's outputs in ``out`` (renamed into place together);
    ``posed``: its vertices as the print checks placed them, for the 3MF.
    Returns what the report adds of them: the faces the skeleton drew."""
    drawn = {}
    mesh = build.printable_mesh(collection)
    if args.three_mf and posed is None:
        print(f"warning: {collection.name}: no 3MF written: the print checks run on a valid "
              f"solid only", file=sys.stderr)
    elif args.three_mf:
        out.add(output_path(args.three_mf, collection, many),
                lambda tmp: write_3mf(tmp, posed, mesh.triangles(), title=collection.name))
    if args.stl:
        out.add(output_path(args.stl, collection, many),
                outputs.file_writer(io.stl_writer(mesh, args.ascii)))
    if args.obj:
        out.add(output_path(args.obj, collection, many),
                outputs.file_writer(io.obj_writer(mesh)))
    if args.png:
        from ..bl.render import render
        result = sculpture.settings(collection).result
        out.add(output_path(args.png, collection, many),
                lambda tmp: render([result], tmp, **view_of(collection)))
    if args.skeleton_png:
        out.add(output_path(args.skeleton_png, collection, many),
                lambda tmp: drawn.update(skeleton=render_skeleton(collection, tmp, args.stage)))
    return drawn


def skeleton_of(collection):
    return build.gather(collection, bpy.context.evaluated_depsgraph_get())


def stage_of(collection, assembly, stage):
    """The control faces ``stage`` shows of the sculpture (all without one);
    raises ``BadInput`` for a stage it cannot show."""
    if stage is None:
        return np.ones(assembly.mesh.n_faces, dtype=bool)
    try:
        return stages.stage_faces(assembly, stage)
    except stages.StageError as err:
        raise BadInput(f"--stage {stage}: {collection.name} cannot show it: {err}") from None


def check_stages(collections, args):
    """Refuse, before any build, a ``--stage`` a sculpture cannot show."""
    if args.stage is not None:
        for coll in collections:
            stage_of(coll, skeleton_of(coll), args.stage)


def stage_problem(args):
    """What is wrong with --stage, or None."""
    if args.stage is not None and not args.skeleton_png:
        return f"--stage {args.stage} is a stage of the --skeleton-png picture: give one"
    return None


def render_skeleton(collection, path, stage=None):
    """The sculpture's control mesh coloured by kind (``display.skeleton``),
    seen as its result picture is, to the PNG file ``path``; with ``stage``
    only the faces of that stage (``assembly.stages``), framed as the whole.
    Returns the stage and how many of the control faces it drew."""
    from ..bl.render import render
    assembly = skeleton_of(collection)
    shown = stage_of(collection, assembly, stage)
    name = f"{collection.name} Skeleton"
    whole = display.skeleton(assembly, name)
    objects = whole if stage is None else display.skeleton(assembly, f"{name} ({stage})", shown)
    try:
        render(objects, path, color_type="VERTEX", framing=whole, **view_of(collection))
    finally:
        display.remove(objects if stage is None else objects + whole)
    return {"stage": stage or "whole", "faces": int(shown.sum()), "control_faces": len(shown)}


def build_all(args, progress=None):
    """Set up, build and write every sculpture the arguments name; returns
    (exit status, one report per sculpture). Raises ``BadInput``."""
    if progress:
        progress(f"modelling {args.sculpture or bpy.data.filepath}", 0.0)
    collections, modelling = load(args.sculpture)
    apply_settings(collections, args.set)
    check_stages(collections, args)
    variants = [apply_variant(c, args.variant) for c in collections] \
        if args.variant is not None else None
    with outputs.Outputs() as out:
        status, reports = build_each(collections, args, modelling, out, progress)
        for report, change in zip(reports, variants or ()):
            report["variant"] = {"number": args.variant, "change": change.line()}
        if status:
            out.discard()
        elif args.blend:
            save_blend(out, args.blend)
    return status, reports


def apply_variant(collection, number):
    """Make variant ``number`` of the explorer's list (``moves``); its change."""
    from ..services import moves
    try:
        return moves.apply_variant(collection, number)
    except moves.MoveError as err:
        raise BadInput(f"--variant {number}: {collection.name}: {err}") from None


def jitter_amount(args):
    return jitter.DEFAULT_AMOUNT if args.jitter_amount is None else args.jitter_amount


def jitter_problem(args):
    """What is wrong with the --jitter options, or None."""
    if args.jitter is None:
        return "--jitter-amount needs --jitter SEED" if args.jitter_amount is not None else None
    if args.jitter < 0:
        return f"--jitter {args.jitter}: a seed is a whole number from 0 up"
    problem = jitter.check_amount(jitter_amount(args))
    return f"--jitter-amount: {problem}" if problem else None


def grade_values(args):
    """(scale, turn) of --grade SCALE[,TURN]; raises ValueError saying what is wrong."""
    parts = args.grade.split(",")
    try:
        values = [float(v) for v in parts]
    except ValueError:
        values = []
    if not 1 <= len(values) <= 2:
        raise ValueError(f"--grade {args.grade}: give SCALE or SCALE,TURN (numbers; the turn "
                         "in degrees), e.g. --grade 0.9,-10")
    scale, turn = values + [0.0] * (2 - len(values))
    problem = grade.check(scale, turn)
    if problem:
        raise ValueError(f"--grade {args.grade}: {problem}")
    return scale, turn


def grade_problem(args):
    """What is wrong with --grade, or None."""
    try:
        args.grade is None or grade_values(args)
    except ValueError as err:
        return str(err)
    return None


def print_checks(collection, args, thinnest_wall_mm=None):
    """(posed vertices, ``printing.PrintReport``) of the sculpture's built solid,
    in millimetres, its thinnest wall held to the printer's minimum."""
    mesh = build.printable_mesh(collection)
    try:
        return printing.check_print(mesh.vertices, mesh.triangles(), pose=args.pose or "model",
                                    fit_mm=args.fit_mm, memory=memory_limit(args),
                                    thinnest_wall=thinnest_wall_mm)
    except (BudgetError, printing.ScaleError) as err:
        raise BadInput(f"{collection.name}: {err}") from None


#: the batch's options that override a build setting: (setting, option, its args name)
OVERRIDES = (("levels", "--levels", "levels"), ("thickness_mm", "--thickness", "thickness"))


def settings_overrides(args):
    """The build settings the options override, within the settings' own bounds; the
    scene keeps its own."""
    overrides = {}
    for name, option, dest in OVERRIDES:
        value, spec = getattr(args, dest), SETTINGS[name]
        if value is None:
            continue
        if value < spec.min or spec.max is not None and value > spec.max:
            most = f"at most {spec.max:g}" if spec.max is not None else "no more"
            raise BadInput(f"{option} {value:g}: {spec.label} is at least {spec.min:g} and {most}")
        overrides[name] = value
    return overrides


def build_each(collections, args, modelling, out, progress):
    """Build every sculpture and stage its outputs in ``out``; returns (exit
    status, reports)."""
    reports, status, many = [], 0, len(collections) > 1
    overrides = settings_overrides(args)
    for coll in collections:
        s = sculpture.settings(coll)

        def rebuild():
            # read now: a jitter unfolds the symmetry between builds
            return build.build(coll, progress=progress, min_wall=args.min_wall,
                               memory=memory_limit(args), referee=referee.in_process,
                               settings=replace(BuildSettings.of(coll), **overrides))
        jittered = graded = None
        try:
            if args.grade is not None:
                graded = grade.apply(coll, *grade_values(args), rebuild)
                outcome = graded.outcome
            if args.jitter is not None:
                jittered = jitter.apply(coll, args.jitter, jitter_amount(args), rebuild)
                outcome = jittered.outcome
            elif graded is None:
                outcome = rebuild()
        except build.BuildError as err:
            raise BadInput(f"{coll.name}: {err}") from None
        except grade.GradeError as err:
            raise BadInput(f"--grade {args.grade}: {err}") from None
        except jitter.JitterError as err:
            raise BadInput(f"--jitter {args.jitter}: {err}") from None
        built = outcome.report
        # the batch's JSON: the build's report, then what the batch adds
        report = {"sculpture": coll.name, **built.in_millimetres(s.mm_per_unit)}
        if jittered is not None:
            report["jitter"] = jittered.as_dict()
        if graded is not None:
            report["grade"] = graded.as_dict()
        report["timings"] = {**report["timings"], "model": round(modelling, 4),
                             "build": round(outcome.seconds, 4)}
        for warning in built.warnings:
            print(f"warning: {coll.name}: {warning}", file=sys.stderr)
        valid = built.solid is not None and bool(built.solid.valid)
        if not valid:
            for problem in built.solid.problems if built.solid else ():
                print(f"check failed: {coll.name}: {problem}", file=sys.stderr)
            where = sculpture.problem_of(coll)
            if where is not None:
                print(f"check failed: {coll.name}: at {where.where()}", file=sys.stderr)
            status = 0 if args.allow_invalid else 1
        posed = None
        if valid and wants_print_checks(args):
            if progress:
                progress(f"print checks of {coll.name}", 1.0)
            wall = built.solid.min_wall
            posed, printed = print_checks(coll, args, None if wall is None else wall * s.mm_per_unit)
            report["print"] = printed.as_dict()
            report["timings"] = {**report["timings"], **printed.timing_dict()}
            for finding in printed.findings:
                if finding.severity == ERROR:
                    print(f"check failed: {coll.name}: {finding.message}", file=sys.stderr)
                    status = 0 if args.allow_invalid else 1
        held = build.referee_refusal(coll)
        if held:  # manifold3d has not confirmed our proof: nothing leaves, even invalid
            print(f"check failed: {held}", file=sys.stderr)
            status = 1
        elif valid or args.allow_invalid:
            report.update(write_outputs(out, coll, args, many, posed))
        reports.append(report)
    return status, reports
