"""Issue 12: the core CLI over generated OBJ text — valid surfaces in any
vertex, face and corner order, and mutations of them (truncated, bad
numbers, wrong indices, random bytes, huge and tiny coordinates, empty).
It never raises, exits 0, 1 or 2 only, with one ``error:`` line for 2 and
``check failed:`` lines for 1; a run that fails leaves every output path as
it was, and an exit-0 STL passes the independent read-back check."""

import contextlib
import io
import json
import os
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from blender_manifold_addon.core import cli
from blender_manifold_addon.core.mesh import PolyMesh

from . import readback, strategies
from .test_cli import _obj_text
from .test_hostile_inputs import cube_with_split_edges, triangle_and_pentagon


@st.composite
def shuffled(draw, mesh):
    """``mesh`` with its vertices and faces renumbered and each face's corners
    turned, all at random: the same surface."""
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    order = rng.permutation(mesh.n_vertices)
    new_index = np.argsort(order)
    faces = [[int(new_index[v]) for v in f] for f in mesh.faces()]
    faces = [f[k:] + f[:k] for f, k in zip(faces, rng.integers(0, 3, len(faces)))]
    return PolyMesh.from_faces(mesh.vertices[order], [faces[i] for i in
                                                      rng.permutation(len(faces))])


@st.composite
def surface_meshes(draw):
    kind = draw(st.sampled_from(["any", "any", "polygons", "split"]))
    if kind == "polygons":
        mesh = triangle_and_pentagon()
    elif kind == "split":
        mesh = cube_with_split_edges()
    else:
        mesh = draw(strategies.any_surfaces()).mesh
    return draw(shuffled(mesh))


@st.composite
def obj_texts(draw):
    text = _obj_text(draw(surface_meshes())).encode()
    how = draw(st.sampled_from(["as is", "as is", "truncate", "token", "index", "bytes",
                                "scale", "empty"]))
    if how == "truncate":
        text = text[:draw(st.integers(0, len(text)))]
    elif how == "token":
        words = text.split(b" ")
        i = draw(st.integers(0, len(words) - 1))
        words[i] = draw(st.sampled_from([b"1e999", b"nan", b"x", b"-0", b"99999999999", b"",
                                         b"1e38", b"\xff\xfe"]))
        text = b" ".join(words)
    elif how == "index":
        lines = text.splitlines()
        faces = [i for i, line in enumerate(lines) if line.startswith(b"f ")]
        i = draw(st.sampled_from(faces))
        parts = lines[i].split()
        parts[draw(st.integers(1, len(parts) - 1))] = str(draw(st.integers(-50, 5000))).encode()
        lines[i] = b" ".join(parts)
        text = b"\n".join(lines)
    elif how == "bytes":
        text = draw(st.binary(max_size=300)) if draw(st.booleans()) else \
            text + draw(st.binary(max_size=60))
    elif how == "scale":
        factor = draw(st.sampled_from([1e-30, 1e-8, 1e7, 1e31, 1e300]))
        lines = [b"v " + b" ".join(repr(float(x) * factor).encode() for x in line.split()[1:])
                 if line.startswith(b"v ") else line for line in text.splitlines()]
        text = b"\n".join(lines)
    elif how == "empty":
        text = b""
    return text


def snapshot(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@given(obj_texts(), st.integers(0, 2), st.sampled_from([None, 0.05, 0.3]), st.booleans())
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_the_cli_never_raises_and_fails_without_touching_outputs(text, levels, thickness,
                                                                 ascii_obj):
    with tempfile.TemporaryDirectory() as d:
        folder = Path(d)
        (folder / "in.obj").write_bytes(text)
        (folder / "out.stl").write_bytes(b"previous good file")
        args = [str(folder / "in.obj"), "--levels", str(levels), "--json", "--quiet",
                "--stl", str(folder / "out.stl"), "--no-intersections"]
        if thickness is not None:
            args += ["--thickness", str(thickness)]
        if ascii_obj:
            args += ["--obj", str(folder / "out.obj")]
        before = snapshot(folder)
        err, out = io.StringIO(), io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            status = cli.main(args)
        lines = err.getvalue().splitlines()
        assert status in (0, 1, 2), err.getvalue()
        event(f"exit {status}")
        if status == 2:
            assert len([line for line in lines if line.startswith("error:")]) == 1, lines
        if status == 1:
            assert any(line.startswith("check failed:") for line in lines), lines
        if status:
            assert snapshot(folder) == before
        else:
            readback.check(folder / "out.stl", json.loads(out.getvalue())["solid"])
            assert sorted(os.listdir(folder)) == sorted(["in.obj", "out.stl"]
                                                        + (["out.obj"] if ascii_obj else []))
