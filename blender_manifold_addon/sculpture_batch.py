"""The batch entry's sculpture builds: an example by name, a build script or
a .blend file, parameter overrides, and the outputs (STL/OBJ in millimetres,
the built .blend, a picture, a JSON report).

Every output is written to a temporary file in its folder and renamed into
place, and only after the build passed its checks (or ``--allow-invalid``),
so a failed build never clobbers an earlier good file."""

import json
import os
import sys
import time
from pathlib import Path

import bpy

from . import examples, features, sculpture
from .core import io

#: the camera angles (render.frame_camera keywords) an example asks for
VIEW_PROPERTY = "bma_view"


def view_of(collection):
    view = collection.get(VIEW_PROPERTY)
    return view.to_dict() if view is not None else {}


class BadInput(ValueError):
    """Bad arguments or a broken script: exit 2 with this message."""


def ensure_registered():
    """The sculpture settings on collections, whether or not the add-on is
    enabled (``python -m`` with the bpy module has no add-ons enabled;
    ``blender -b`` may have it installed, and then it is already there)."""
    if "manifold_sculpture" not in bpy.types.Collection.bl_rna.properties:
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
        bpy.ops.wm.open_mainfile(filepath=str(Path(source).resolve()))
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
        except (AttributeError, SyntaxError, ImportError) as err:
            raise BadInput(f"{source}: {err}") from None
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
    except Exception as err:  # a broken script is bad input, said in one line
        raise BadInput(f"{source}: build() failed: {type(err).__name__}: {err}") from err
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


def replace_into(path, write):
    """``write(tmp)`` then rename onto ``path``: all or nothing."""
    p = Path(path).resolve()
    # a name that does not exist yet, so Blender makes no .blend1 backup of it
    tmp = p.with_name(f".tmp-{os.getpid()}-{time.monotonic_ns()}-{p.name}")
    try:
        write(str(tmp))
        os.replace(tmp, p)
    finally:
        tmp.unlink(missing_ok=True)


def save_blend(path):
    replace_into(path, lambda tmp: bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True,
                                                               compress=True))


def write_outputs(collection, args, many):
    mesh = sculpture.printable_mesh(collection)
    if args.stl:
        io.write_stl(output_path(args.stl, collection, many), mesh, ascii=args.ascii)
    if args.obj:
        io.write_obj(output_path(args.obj, collection, many), mesh)
    if args.png:
        from .render import render
        result = sculpture.settings(collection).result
        replace_into(output_path(args.png, collection, many),
                     lambda tmp: render([result], tmp, **view_of(collection)))


def build_all(args, progress=None):
    """Set up, build and write every sculpture the arguments name; returns
    (exit status, one report per sculpture). Raises ``BadInput``."""
    if progress:
        progress(f"modelling {args.sculpture or bpy.data.filepath}", 0.0)
    collections, modelling = load(args.sculpture)
    apply_settings(collections, args.set)
    reports, status, many = [], 0, len(collections) > 1
    for coll in collections:
        s = sculpture.settings(coll)
        if args.levels is not None:
            s.levels = args.levels
        if args.thickness is not None:
            s.thickness_mm = args.thickness
        try:
            outcome = sculpture.build(coll, progress=progress)
        except sculpture.BuildError as err:
            raise BadInput(f"{coll.name}: {err}") from None
        report = {"sculpture": coll.name, **outcome.report}
        report["timings"] = {**report["timings"], "model": round(modelling, 4),
                             "build": round(outcome.seconds, 4)}
        for warning in report["warnings"]:
            print(f"warning: {coll.name}: {warning}", file=sys.stderr)
        solid = report.get("solid", {})
        if not solid.get("valid"):
            for problem in solid.get("problems", []):
                print(f"check failed: {coll.name}: {problem}", file=sys.stderr)
            where = json.loads(s.last_problem) if s.last_problem else None
            if where:
                print(f"check failed: {coll.name}: at {where['object']} {where['element']}s "
                      f"{', '.join(map(str, where['indices'][:12]))}"
                      f"{' …' if len(where['indices']) > 12 else ''}", file=sys.stderr)
            status = 0 if args.allow_invalid else 1
        if solid.get("valid") or args.allow_invalid:
            write_outputs(coll, args, many)
        reports.append(report)
    if args.blend and status == 0:
        save_blend(args.blend)
    return status, reports
