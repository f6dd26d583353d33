"""The example sculptures and the batch entry for sculptures, through the bpy
module in a subprocess, exactly as a user runs ``python -m
blender_manifold_addon.batch``. Solids are read back from the written STL and
checked by manifold3d, independently of the build's own report."""

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import manifold3d
import numpy as np
import pytest

from addon_state import MODULE

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
examples = importlib.import_module("blender_manifold_addon.examples")
read_stl = importlib.import_module("blender_manifold_addon.core.io").read_stl

SMALLEST = "dyck_ring_5"


def batch(*args, cwd=ROOT):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", *map(str, args)],
                          cwd=cwd, env=env, capture_output=True, text=True)


def error_lines(run):
    return [line for line in run.stderr.splitlines() if line.startswith("error:")]


def manifold_of(path):
    mesh = read_stl(path)
    tris = mesh.corner_verts.reshape(-1, 3).astype(np.uint32)
    return manifold3d.Manifold(manifold3d.Mesh(mesh.vertices.astype(np.float32), tris))


def test_list_examples_names_every_script_with_a_description():
    run = batch("--list-examples")
    assert run.returncode == 0, run.stderr
    listing = json.loads(run.stdout)
    assert [e["name"] for e in listing] == examples.available()
    assert set(examples.available()) <= set(examples.NAMES)
    for entry in listing:
        assert entry["title"] and entry["description"], entry["name"]
        assert set(entry["expect"]) == {"borders", "sides", "euler", "genus"}, entry["name"]
        assert entry["figure"] and entry["symmetry"], entry["name"]


@pytest.mark.parametrize("name", examples.available())
def test_example_builds_a_valid_solid_with_the_topology_of_its_construction(name, tmp_path):
    mod = examples.module(name)
    levels = getattr(mod, "TEST_LEVELS", mod.LEVELS)
    stl = tmp_path / f"{name}.stl"
    run = batch(name, "--levels", levels, "--stl", stl, "--json", "--quiet")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    # a shipped example builds without a warning of ours or of Python's (a stray
    # vertex, a rim held back)
    assert report["warnings"] == [], report["warnings"]
    assert [line for line in run.stderr.splitlines()
            if line.startswith("warning:") or "Warning:" in line] == []
    got = {k: report[k] for k in mod.EXPECT}
    assert got == mod.EXPECT
    # a model the paper counts the vertices of (Fig. 12b's 72) has them
    assert report["vertices"] == getattr(mod, "VERTICES", report["vertices"])
    # what the paper states; it counts the genus as handles, (2 - χ - b)/2
    handles = (2 - report["euler"] - report["borders"]) / 2
    stated = {"genus": handles, "borders": report["borders"], "sides": report["sides"]}
    assert {k: stated[k] for k in getattr(mod, "PAPER", {})} == getattr(mod, "PAPER", {})
    # formula (1) holds for what the classifier found
    assert report["genus"] * report["sides"] == 2 - report["euler"] - report["borders"]
    assert report["components"] == 1
    solid = report["solid"]
    assert solid["valid"], solid["problems"]
    assert solid["genus"] == 1 - report["euler"]
    assert set(report["timings"]) >= {"model", "build", "subdivide", "thicken", "check"}
    m = manifold_of(stl)
    assert m.status() == manifold3d.Error.NoError
    # the STL is in millimetres: the solid's volume scaled by mm per unit cubed
    assert m.volume() > 0
    assert m.genus() == solid["genus"]


def test_obj_output_and_progress_on_stderr(tmp_path):
    obj = tmp_path / "ring.obj"
    run = batch(SMALLEST, "--levels", 1, "--obj", obj)
    assert run.returncode == 0, run.stderr
    stages = [line for line in run.stderr.splitlines() if line.startswith("[")]
    assert any("modelling" in line for line in stages) and "done" in stages[-1]
    assert run.stdout == ""
    faces = [line for line in obj.read_text().splitlines() if line.startswith("f ")]
    stl = tmp_path / "ring.stl"
    batch(SMALLEST, "--levels", 1, "--stl", stl, "--quiet")
    assert len(faces) * 2 == manifold_of(stl).num_tri()


def test_set_changes_a_feature_and_the_connector_follows(tmp_path):
    base = json.loads(batch(SMALLEST, "--levels", 1, "--json", "--quiet").stdout)
    run = batch(SMALLEST, "--levels", 1, "--json", "--quiet", "--set", "Disk 1.stub_length=0.9",
                "--set", "Disk 2.disk_radius=1.4")
    assert run.returncode == 0, run.stderr
    changed = json.loads(run.stdout)
    for key in ("vertices", "faces", "euler", "borders", "sides"):
        assert changed[key] == base[key], key
    assert changed["solid"]["valid"], changed["solid"]["problems"]
    assert changed["solid"]["volume"] != pytest.approx(base["solid"]["volume"], rel=1e-3)


@pytest.mark.parametrize("args, says", [
    (["no_such_example"], "unknown example"),
    (["missing.py"], "no such file"),
    (["missing.blend"], "no such file"),
    ([SMALLEST, "--set", "Nobody.stub_length=1"], "no feature named"),
    ([SMALLEST, "--set", "Disk 1.nonesuch=1"], "has no parameter"),
    ([SMALLEST, "--set", "Disk 1.stub_length=long"], "is not a number"),
    ([SMALLEST, "--set", "stub_length=1"], "FEATURE.PARAM=VALUE"),
    ([SMALLEST, "--levels", "-1"], "--levels"),
    ([SMALLEST, "--thickness", "0"], "--thickness"),
    ([SMALLEST, "--feature", "funnel"], "not both"),
    ([], "give a sculpture"),
])
def test_bad_input_exits_2_with_one_clear_line(args, says, tmp_path):
    stl = tmp_path / "out.stl"
    run = batch(*args, "--stl", stl)
    assert run.returncode == 2, run.stderr
    lines = error_lines(run)
    assert len(lines) == 1 and says in lines[0], run.stderr
    assert "Traceback" not in run.stderr
    assert not stl.exists()


def test_a_broken_build_script_is_bad_input(tmp_path):
    script = tmp_path / "broken.py"
    script.write_text("def build():\n    raise RuntimeError('the rim is missing')\n")
    run = batch(script)
    assert run.returncode == 2
    assert "the rim is missing" in error_lines(run)[0]
    script.write_text("TITLE = 'no build function'\n")
    run = batch(script)
    assert run.returncode == 2 and "build()" in error_lines(run)[0]


def test_failed_print_check_exits_1_and_keeps_the_previous_file(tmp_path):
    stl = tmp_path / "ring.stl"
    stl.write_bytes(b"a previous good file")
    # a wall far thicker than the tubes are wide folds the offset sheets
    run = batch(SMALLEST, "--levels", 1, "--thickness", 40, "--stl", stl, "--json", "--quiet")
    assert run.returncode == 1, run.stderr
    failed = [line for line in run.stderr.splitlines() if line.startswith("check failed:")]
    # the problem is said on the artist's objects, as Select Problem selects it
    assert any(" at Dyck Ring 5 Connector faces " in line or " at Disk " in line
               for line in failed), failed
    assert not json.loads(run.stdout)["solid"]["valid"]
    assert stl.read_bytes() == b"a previous good file"
    run = batch(SMALLEST, "--levels", 1, "--thickness", 40, "--stl", stl, "--allow-invalid",
                "--quiet")
    assert run.returncode == 0
    assert [line for line in run.stderr.splitlines() if line.startswith("check failed:")]
    assert stl.read_bytes() != b"a previous good file"


def assert_fills_the_picture(png):
    """The shape is framed: it spans most of the picture's width or height and
    touches none of its edges."""
    import bpy
    image = bpy.data.images.load(str(png))
    try:
        w, h = image.size
        px = np.empty(w * h * 4, dtype=np.float32)
        image.pixels.foreach_get(px)
    finally:
        bpy.data.images.remove(image)
    rgb = px.reshape(h, w, 4)[:, :, :3]
    shape = np.abs(rgb - rgb[0, 0]).max(axis=2) > 0.02
    rows, cols = np.flatnonzero(shape.any(axis=1)), np.flatnonzero(shape.any(axis=0))
    assert len(rows) and len(cols)
    assert rows[0] > 0 and cols[0] > 0 and rows[-1] < h - 1 and cols[-1] < w - 1
    assert max((rows[-1] - rows[0]) / h, (cols[-1] - cols[0]) / w) > 0.8


def test_a_build_script_by_path_and_the_saved_blend_rebuild_alike(tmp_path):
    script = tmp_path / "two_funnels.py"
    script.write_text(
        "from blender_manifold_addon.modeling import Sculpt\n"
        "def build():\n"
        "    s = Sculpt('Pair', levels=1, thickness_mm=1.0, mm_per_unit=20.0)\n"
        "    low = s.feature('funnel', name='Low', segments=12, rings=2)\n"
        "    high = s.feature('funnel', name='High', location=(0, 0, 2.5), segments=12,\n"
        "                     rings=2, bottom_radius=1.5, top_radius=0.6)\n"
        "    s.band(low, 'top', high, 'bottom', rows=2)\n"
        "    return s.collection\n")
    blend, png = tmp_path / "pair.blend", tmp_path / "pair.png"
    run = batch(script, "--json", "--quiet", "--blend", blend, "--png", png, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    first = json.loads(run.stdout)
    assert first["components"] == 1 and first["solid"]["valid"], first["solid"]["problems"]
    assert_fills_the_picture(png)
    again = batch(blend, "--json", "--quiet")
    assert again.returncode == 0, again.stderr
    second = json.loads(again.stdout)
    for key in ("vertices", "faces", "euler", "borders", "sides", "genus"):
        assert second[key] == first[key], key
    assert second["solid"]["volume"] == pytest.approx(first["solid"]["volume"], rel=1e-6)
    assert not list(tmp_path.glob(".tmp-*")) and not list(tmp_path.glob("*.blend1"))


def test_runs_as_a_script_the_way_blender_python_does(tmp_path):
    """``blender -b --python batch.py -- ARGS``: the file runs as __main__ and
    the arguments after ``--`` are the batch's."""
    stl = tmp_path / "ring.stl"
    run = subprocess.run([sys.executable, str(ROOT / "blender_manifold_addon" / "batch.py"),
                          "--", SMALLEST, "--levels", "1", "--stl", str(stl), "--json", "--quiet"],
                         cwd="/", capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["sides"] == 1
    assert manifold_of(stl).status() == manifold3d.Error.NoError


def draws_examples(menu, submenu):
    """Whether ``menu`` draws ``submenu`` (its appended draw functions, run on a recorder)."""
    calls = []

    class Recorder:
        def __getattr__(self, name):
            return lambda *a, **k: calls.append((name, a))

    holder = type("Holder", (), {"layout": Recorder()})()
    for draw in menu._dyn_ui_initialize()[1:]:
        draw(holder, None)
    return ("menu", (submenu,)) in [(n, a[:1]) for n, a in calls]


def test_add_example_operator_models_and_builds_it_in_the_scene(empty_scene):
    import bpy
    module = importlib.import_module(f"{MODULE}.model.sculpture")
    menu = bpy.types.VIEW3D_MT_manifold_examples
    assert draws_examples(bpy.types.VIEW3D_MT_manifold_add, menu.bl_idname)
    assert bpy.ops.object.manifold_add_example(example=SMALLEST) == {"FINISHED"}
    colls = [c for c in bpy.data.collections if module.is_sculpture(c)]
    assert len(colls) == 1
    report = json.loads(module.settings(colls[0]).last_report)
    expect = examples.module(SMALLEST).EXPECT
    assert {k: report[k] for k in expect} == expect
    assert report["solid"]["valid"]


def test_a_file_with_two_sculptures_builds_both_into_named_outputs(tmp_path):
    script = tmp_path / "two.py"
    script.write_text(
        "from blender_manifold_addon.modeling import Sculpt\n"
        "def build():\n"
        "    for name, z in (('Left', 0.0), ('Right', 4.0)):\n"
        "        s = Sculpt(name, levels=1, thickness_mm=1.0, mm_per_unit=20.0)\n"
        "        f = s.feature('funnel', name=name + ' Funnel', location=(0, 0, z), segments=8,\n"
        "                      rings=2)\n"
        "        t = s.feature('tunnel', name=name + ' Tunnel', location=(0, 0, z + 2.6),\n"
        "                      segments=8, rings=2, end_radius_a=1.5)\n"
        "        s.band(f, 'top', t, 'end_a')\n"
        "    return s.collection\n")
    blend = tmp_path / "two.blend"
    assert batch(script, "--blend", blend, "--quiet").returncode == 0
    run = batch(blend, "--json", "--quiet", "--stl", tmp_path / "out.stl",
                "--set", "Right Funnel.height=2.0")
    assert run.returncode == 0, run.stderr
    reports = json.loads(run.stdout)
    assert sorted(r["sculpture"] for r in reports) == ["Left", "Right"]
    assert all(r["borders"] == 2 and r["solid"]["valid"] for r in reports)
    # the two were modelled alike; --set changed one of them only
    left, right = sorted(reports, key=lambda r: r["sculpture"])
    assert right["solid"]["volume"] != pytest.approx(left["solid"]["volume"], rel=1e-3)
    for name in ("Left", "Right"):
        assert manifold_of(tmp_path / f"out-{name}.stl").status() == manifold3d.Error.NoError


def test_pictures_are_reproducible_byte_for_byte(tmp_path):
    first, second = tmp_path / "a.png", tmp_path / "b.png"
    for png in (first, second):
        assert batch(SMALLEST, "--levels", 1, "--png", png, "--quiet").returncode == 0
    assert first.read_bytes() == second.read_bytes()


def test_the_heptoroid_border_is_a_4_3_torus_knot():
    """Its control mesh's one border lies on the torus of the flange tips and
    winds four times round the ring and three times round its core (as its
    docstring says): the (4, 3) torus knot."""
    mod = examples.module("heptoroid")
    points, faces = mod.mesh()
    points = np.asarray(points)
    count = {}
    for face in faces:
        for a, b in zip(face, face[1:] + face[:1]):
            key = (min(a, b), max(a, b))
            count[key] = count.get(key, 0) + 1
    border = [e for e, n in count.items() if n == 1]
    after = {}
    for a, b in border:
        after.setdefault(a, []).append(b)
        after.setdefault(b, []).append(a)
    loop, prev = [border[0][0]], None
    while True:
        here = loop[-1]
        step = next(v for v in after[here] if v != prev)
        if step == loop[0]:
            break
        prev = here
        loop.append(step)
    assert len(loop) == len(after)  # one loop through every border vertex
    p = points[loop + loop[:1]]
    ring = np.arctan2(p[:, 0], p[:, 2])  # the ring lies in the xz plane
    core = mod.RING * np.stack([np.sin(ring), np.zeros_like(ring), np.cos(ring)], axis=1)
    off = p - core
    radial = np.stack([np.sin(ring), np.zeros_like(ring), np.cos(ring)], axis=1)
    assert np.allclose(np.linalg.norm(off, axis=1), mod.FLANGE)
    round_core = np.arctan2(off[:, 1], (off * radial).sum(axis=1))
    windings = [abs(round(float(np.sum(np.angle(np.exp(1j * np.diff(a))))) / (2 * np.pi)))
                for a in (ring, round_core)]
    assert windings == [4, 3]
