"""Headless builds in Blender.

    python -m blender_manifold_addon.batch --feature KIND [--set NAME=VALUE ...]
        [--levels N] [--thickness T] [--stl OUT] [--obj OUT] [--json]
    python -m blender_manifold_addon.batch --list-features
    blender -b --python blender_manifold_addon/batch.py -- ARGS

The first form needs the bpy module; under ``blender -b --python`` the
arguments after ``--`` are used. A feature is created in a fresh empty scene
from its Geometry Nodes group, evaluated, and built by the core pipeline as a
printable test piece. Exit status as the core CLI: 0 success, 1 a print check
failed, 2 bad input (one ``error:`` line on stderr).
"""

import argparse
import json
import sys

if __package__ in (None, ""):
    # run as a script by ``blender --python``: make the package importable
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    __package__ = "blender_manifold_addon"  # noqa: A001

from .core import cli  # noqa: E402
from .generators import KINDS  # noqa: E402


def parser():
    p = argparse.ArgumentParser(prog="python -m blender_manifold_addon.batch",
                                description="Build features into printable test pieces "
                                            "in headless Blender.")
    p.add_argument("--feature", help="feature kind (see --list-features)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="set a parameter (repeatable)")
    p.add_argument("--list-features", action="store_true",
                   help="print every kind with its parameters as JSON")
    cli.add_build_options(p)
    return p


class BadInput(ValueError):
    pass


def parse_settings(kind, items):
    """NAME=VALUE strings into clamped values; BadInput names the culprit."""
    out = {}
    names = [p.name for p in kind.params]
    for item in items:
        name, eq, text = item.partition("=")
        if not eq:
            raise BadInput(f"--set {item!r}: expected NAME=VALUE")
        if name not in names:
            raise BadInput(f"--set {name}: {kind.name} has no parameter {name!r} "
                           f"(it has {', '.join(names)})")
        try:
            value = float(text)
        except ValueError:
            raise BadInput(f"--set {name}={text}: {text!r} is not a number") from None
        param = kind.param(name)
        if param.integer and value != int(value):
            raise BadInput(f"--set {name}={text}: {name} takes a whole number")
        clamped = param.clamp(value)
        if clamped != value:
            print(f"warning: {name}={text} is outside {param.min}..{param.max}; "
                  f"using {clamped}", file=sys.stderr)
        out[name] = clamped
    return out


def list_features():
    return [{"name": k.name, "label": k.label, "description": k.description,
             "params": [p.as_dict() for p in k.params]} for k in KINDS.values()]


def feature_mesh(kind, values):
    """Create the feature in a fresh empty scene and read back its evaluated mesh."""
    import bpy

    from . import features
    from .blender_mesh import evaluated_feature

    bpy.ops.wm.read_homefile(use_empty=True)
    obj = features.create(kind, values)
    return evaluated_feature(obj)


def main(argv=None):
    args = parser().parse_args(argv)
    if args.list_features:
        json.dump(list_features(), sys.stdout, indent=1)
        print()
        return 0
    if not args.feature:
        return cli.fail("give --feature KIND or --list-features")
    kind = KINDS.get(args.feature)
    if kind is None:
        return cli.fail(f"unknown feature kind {args.feature!r}; "
                        f"known: {', '.join(KINDS)}")
    try:
        values = kind.values(parse_settings(kind, args.set))
    except BadInput as err:
        return cli.fail(str(err))
    problem = cli.check_options(args)
    if problem:
        return cli.fail(problem)
    mesh = feature_mesh(kind, values).mesh
    # a test piece is always thickened, by default with the kind's test wall
    thickness = args.thickness or kind.test_thickness(values)
    return cli.run_build(mesh, args, thickness, source=f"feature {kind.name}")


def blender_argv():
    """Arguments after ``--`` when run by ``blender --python``."""
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


if __name__ == "__main__":
    sys.exit(main(blender_argv() if "--" in sys.argv else None))
