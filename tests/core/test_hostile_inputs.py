"""Issue 12: inputs that once got a false "valid", a wrong result or a
traceback from the core. Every exit-0 solid here is read back from its STL
and checked independently (``readback``)."""

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.core import cli
from blender_manifold_addon.core.refereeing import manifold_status
from blender_manifold_addon.core.io import write_obj
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.subdivide import subdivide
from blender_manifold_addon.core.triangulate import fan_apexes
from blender_manifold_addon.core.validate import validate
from blender_manifold_addon.core.weld import merge_targets

from . import readback, surfaces
from .test_cli import cli as run_cli

ROOT = Path(__file__).resolve().parents[2]


def error_lines(run):
    return [line for line in run.stderr.splitlines() if line.startswith("error:")]


def built(tmp_path, mesh, *args):
    """The CLI's run on ``mesh`` with ``args``, its STL checked when it passed."""
    obj, stl = tmp_path / "in.obj", tmp_path / "out.stl"
    write_obj(obj, mesh)
    run = run_cli(obj, "--stl", stl, "--json", "--quiet", *args)
    assert "Traceback" not in run.stderr, run.stderr
    if run.returncode == 0:
        readback.check(stl, json.loads(run.stdout)["solid"])
    return run


# ---------------------------------------------------------------- 1: nested shells

@pytest.mark.parametrize("levels,thickness", [(2, 10.0), (3, 3.0), (3, 2.5)])
def test_a_wall_thicker_than_the_model_is_not_valid(levels, thickness):
    # the cube sphere has a radius of about 1 once subdivided
    report = build(surfaces.cube_sphere().mesh, levels, thickness, intersections=False).report
    assert not report.valid
    assert any("inner shell of positive volume" in p for p in report.problems), report.problems


def test_a_thin_wall_on_the_same_sphere_is_valid(tmp_path):
    run = built(tmp_path, surfaces.cube_sphere().mesh, "--levels", 3, "--thickness", 0.2)
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize("scale", [1e-8, 1e-30])
def test_a_model_smaller_than_its_wall_is_refused_and_nothing_written(tmp_path, scale):
    """Found by the CLI fuzz test: a disk with holes of 1e-8 or 1e-30 units under the
    default wall of 2 passed every check, yet its STL, welded by position, was no
    closed solid (its offset points collapsed onto each other)."""
    disk = surfaces.disk_with_bands((), holes=(0,)).mesh
    tiny = PolyMesh(disk.vertices * scale, disk.corner_verts, disk.face_offsets)
    run = built(tmp_path, tiny, "--levels", 0, "--no-intersections")
    assert run.returncode == 1, run.stderr
    assert any("as thick as the whole model" in line for line in run.stderr.splitlines()
               if line.startswith("check failed:")), run.stderr
    assert not (tmp_path / "out.stl").exists()


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 200), st.booleans(), st.booleans(),
       st.booleans())
def test_points_that_fall_together_as_float32_are_found_in_any_order(seed, n, clash, line,
                                                                     collide):
    from blender_manifold_addon.core import slow_checks
    from blender_manifold_addon.core.slow_checks import coinciding_points_problem
    if collide:  # every point's hash alike: the whole comparison alone decides
        mix, slow_checks._MIX = slow_checks._MIX, np.zeros(3, dtype=np.uint64)
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(n, 3)) * rng.choice([1e-20, 1.0, 1e6])
    if clash:  # a copy of one point, apart in float64 only
        points = np.vstack([points, points[:1] * (1 + 1e-12)])
    if line:  # points that share x and y only: apart
        points = np.vstack([points, points[1:2] * [1.0, 1.0, 2.0] + [0.0, 0.0, 1.0],
                            points[1:2] * [1.0, 1.0, 3.0] + [0.0, 0.0, 2.0]])
    try:
        found = coinciding_points_problem(points[rng.permutation(len(points))])
    finally:
        if collide:
            slow_checks._MIX = mix
    assert (found is not None) == clash
    if clash:
        assert found.startswith("1 points of the solid fall on another point")


# ---------------------------------------------------------------- 2: float32 as written

@pytest.mark.parametrize("offset", [1e6, 1e7])
def test_far_from_the_origin_float32_cannot_hold_the_wall(tmp_path, offset):
    torus = surfaces.torus(24, 12).mesh
    far = PolyMesh(torus.vertices + [offset, 0, 0], torus.corner_verts, torus.face_offsets)
    run = built(tmp_path, far, "--levels", 1, "--thickness", 0.2)
    assert run.returncode == 1
    assert any("float32" in line for line in run.stderr.splitlines()
               if line.startswith("check failed:")), run.stderr
    assert not (tmp_path / "out.stl").exists()


def test_near_the_origin_the_written_torus_is_the_reported_one(tmp_path):
    torus = surfaces.torus(24, 12).mesh
    near = PolyMesh(torus.vertices + [1e3, 0, 0], torus.corner_verts, torus.face_offsets)
    assert built(tmp_path, near, "--levels", 1, "--thickness", 0.2).returncode == 0


# ---------------------------------------------------------------- 3: levels 0 fans

def cube_with_split_edges():
    """The cube with a vertex in the middle of two of its edges: four
    pentagons, two vertices between two faces only, and corners ordered so
    that the fans from the first corners cut along the same diagonal."""
    cube = surfaces.cube_sphere().mesh
    faces = cube.faces()
    pts = list(cube.vertices)
    for u, w in [(0, 1), (6, 7)]:
        pts.append((cube.vertices[u] + cube.vertices[w]) / 2)
        v = len(pts) - 1
        for i, f in enumerate(faces):
            k = len(f)
            for j in range(k):
                if {f[j], f[(j + 1) % k]} == {u, w}:
                    f = f[:j + 1] + [v] + f[j + 1:]
                    # start the fan at the split edge's end: both faces cut u-w
                    faces[i] = f[j:] + f[:j]
                    break
    return PolyMesh.from_faces(np.array(pts), faces)


def test_level_0_fans_are_cut_where_no_other_face_cuts(tmp_path):
    mesh = cube_with_split_edges()
    assert fan_apexes(PolyMesh(mesh.vertices, mesh.corner_verts, mesh.face_offsets)).any()
    naive = mesh.triangles()
    edges = np.sort(np.stack([naive, np.roll(naive, -1, axis=1)], axis=2).reshape(-1, 2), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert counts.max() > 2  # the clash the turned fans avoid
    run = built(tmp_path, mesh, "--levels", 0, "--thickness", 0.1)
    assert run.returncode == 0, run.stderr


# ---------------------------------------------------------------- 4: per-face decisions

def triangle_and_pentagon():
    """8 corners on 2 faces, which is not two quads."""
    pts = np.array([[0, 0, 0], [2, 0, 0], [3, 1.5, 0], [1, 3, 0], [-1, 1.5, 0], [-1, -1, 0.5]],
                   dtype=float)
    return PolyMesh.from_faces(pts, [[0, 1, 2, 3, 4], [0, 4, 5]])


@given(st.permutations(range(6)), st.booleans())
@settings(max_examples=20, deadline=None)
def test_face_points_are_each_faces_own_centroid(order, pentagon_first):
    mesh = triangle_and_pentagon()
    faces = mesh.faces()[::1 if pentagon_first else -1]
    inverse = np.argsort(order)
    mesh = PolyMesh.from_faces(mesh.vertices[list(order)], [[inverse[v] for v in f] for f in faces])
    he, sides = validate(mesh)
    he.check()
    level = subdivide(mesh, he, sides, 1)
    level.he.check()
    face_points = level.positions[mesh.n_vertices + he.n_edges:]
    want = [mesh.vertices[f].mean(axis=0) for f in mesh.faces()]
    np.testing.assert_allclose(face_points, want, rtol=0, atol=1e-12)
    assert level.mesh().faces() == [level.he.vert[4 * h:4 * h + 4].tolist()
                                    for h in range(he.n_halfedges)]


def test_level_0_obj_keeps_the_faces(tmp_path):
    mesh = triangle_and_pentagon()
    obj, out = tmp_path / "in.obj", tmp_path / "out.obj"
    write_obj(obj, mesh)
    assert run_cli(obj, "--levels", 0, "--obj", out, "--quiet").returncode == 0
    lines = [line.split()[1:] for line in out.read_text().splitlines() if line.startswith("f ")]
    assert [[int(i) - 1 for i in f] for f in lines] == mesh.faces()


@pytest.mark.parametrize("levels", [0, 1, 2])
def test_a_triangle_and_a_pentagon_thicken_into_a_checked_solid(tmp_path, levels):
    run = built(tmp_path, triangle_and_pentagon(), "--levels", levels, "--thickness", 0.1)
    assert run.returncode == 0, run.stderr


# ---------------------------------------------------------------- 5, 6: bad input, exit 2

@pytest.mark.parametrize("text,says", [
    (b"", "no faces"), (b"# only a comment\n\n", "no faces"),
    (b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
    (b"v 0 0 0\nv 1e308 0 0\nv 0 1e308 0\nf 1 2 3\n", "coordinates beyond"),
    (b"v 0 0 0\nv 2e307 0 0\nv 0 2e307 0\nv 0 0 2e307\nf 1 2 3\nf 1 3 4\n",
     "coordinates beyond"),
])
def test_empty_and_huge_meshes_are_bad_input(tmp_path, text, says):
    obj = tmp_path / "in.obj"
    obj.write_bytes(text)
    for extra in ([], ["--thickness", 1, "--stl", tmp_path / "out.stl"]):
        run = run_cli(obj, "--quiet", *extra)
        assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr
        assert len(error_lines(run)) == 1 and says in error_lines(run)[0], run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.obj"]


@pytest.mark.parametrize("value", ["inf", "1e308", "nan", "0", "-2"])
def test_a_wall_that_cannot_be_is_bad_input(value):
    run = run_cli(ROOT / "examples" / "trefoil_band.obj", "--thickness", value, "--quiet")
    assert run.returncode == 2 and len(error_lines(run)) == 1 and "--thickness" in run.stderr


@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=12,
                max_size=12))
@settings(max_examples=50, deadline=None)
def test_manifold3d_gives_a_status_never_an_exception(coordinates):
    status = manifold_status(np.reshape(coordinates, (4, 3)),
                             np.array([[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]]))
    assert isinstance(status, str) and status


# ---------------------------------------------------------------- 13: welding chains

def test_a_chain_of_close_points_welds_onto_one_vertex():
    points = np.array([[0, 0, 0], [100, 0, 0], [0.8, 0, 0], [1.6, 0, 0], [2.4, 0, 0]], float)
    assert merge_targets(points, np.ones(5, bool), 1.0).tolist() == [0, 1, 0, 0, 0]


@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 40), st.floats(0.05, 0.6))
@settings(max_examples=40, deadline=None)
def test_welded_clusters_are_the_components_of_close_pairs(seed, n, tol):
    rng = np.random.default_rng(seed)
    points = rng.random((n, 3))
    selected = rng.random(n) < 0.7
    target = merge_targets(points, selected, tol)
    close = np.linalg.norm(points[:, None] - points[None], axis=2) <= tol
    close &= selected[:, None] & selected[None]
    for i in range(n):
        for j in np.flatnonzero(close[i]):
            assert target[i] == target[j]
        assert target[target[i]] == target[i] and target[i] <= i
        assert selected[i] or target[i] == i
    # each cluster's target is its lowest member, reached by close steps
    reach = close | np.eye(n, dtype=bool)
    for _ in range(n):
        reach = reach | ((reach.astype(int) @ reach.astype(int)) > 0)
    for i in range(n):
        assert target[i] == np.flatnonzero(reach[i]).min()


# ---------------------------------------------------------------- 14: thin walls, folds

def bent_strip():
    pts = np.array([[x, y, 0.0] for x in (0, 1, 2) for y in (0, 1)], dtype=float)
    pts[4:, 0] = 1.0
    pts[4:, 2] = 1.0
    return PolyMesh.from_faces(pts, [[0, 2, 3, 1], [2, 4, 5, 3]])


@pytest.mark.parametrize("fraction,valid", [(0.5, True), (0.75, False)])
def test_the_thinnest_wall_fails_under_the_threshold(fraction, valid):
    # along vertex normals the crease thins the wall to cos 45° = 0.707 of it
    report = build(bent_strip(), 0, 0.1, even=False, intersections=False,
                   min_wall=fraction).report
    assert report.min_wall["value"] == pytest.approx(0.1 * np.sqrt(0.5), rel=1e-6)
    assert report.valid == valid, report.problems
    assert valid or any("thinnest wall" in p for p in report.problems)


def test_min_wall_option_on_the_command_line(tmp_path):
    obj = tmp_path / "strip.obj"
    write_obj(obj, bent_strip())
    run = run_cli(obj, "--levels", 0, "--thickness", 0.1, "--no-even", "--min-wall", 0.75,
                  "--no-intersections", "--quiet")
    assert run.returncode == 1 and "check failed: the thinnest wall" in run.stderr
    assert run_cli(obj, "--min-wall", 2).returncode == 2


def test_the_fold_message_says_what_was_compared():
    report = build(surfaces.torus(16, 6, tube=0.2).mesh, 1, 1.0, intersections=False).report
    fold = next(p for p in report.problems if "turn over" in p)
    w = report.folds["worst"]
    assert f"radius of about {w['radius']:.4g}" in fold
    assert f"half thickness of {w['half_thickness']:.4g}" in fold


def test_cli_main_returns_the_status_in_process(tmp_path, capsys):
    obj = tmp_path / "in.obj"
    obj.write_bytes(b"")
    assert cli.main([str(obj), "--quiet"]) == 2
    assert capsys.readouterr().err.startswith("error:")
