"""Issue 27: sweeps on a local Dask cluster of two workers. Each variant is
the batch's build (same JSON, same files); a worker killed mid-build loses
nothing; a variant the batch refuses is a row with its error; an
interrupted sweep resumes where it stopped. Small: a rim alone at level 1.

Dask is installed in the development venv (.venv) only: elsewhere these
tests are skipped."""

import json
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")
psutil = pytest.importorskip("psutil")  # installed with distributed

ROOT = Path(__file__).resolve().parents[2]
RIM = str(ROOT / "tests" / "blender" / "data" / "rim_alone.py")
#: three variants: 32 and 33 segments build, 32.5 is refused by the batch
GRID = ["--set", "Rim.segments=32:33:3", "--levels", "1"]


def sweep_command(out, *extra):
    return [sys.executable, "-m", "blender_manifold_addon.sweep", RIM, *GRID, "--out", str(out),
            "--workers", "2", *extra]


def no_traceback(text):
    assert "Traceback (most recent call last)" not in text, text


def kill_a_worker_mid_build(sweep, killed):
    """Kill (SIGKILL) the worker process of the first batch build that runs
    under ``sweep``; its pid into ``killed``."""
    while sweep.poll() is None and not killed:
        try:
            for child in psutil.Process(sweep.pid).children(recursive=True):
                if "blender_manifold_addon.batch" in " ".join(child.cmdline()):
                    worker = child.parent()
                    killed.append(worker.pid)
                    worker.send_signal(signal.SIGKILL)
                    return
        except psutil.Error:
            pass
        time.sleep(0.05)


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """A sweep of three variants during which one worker is killed."""
    out = tmp_path_factory.mktemp("sweep")
    sweep = subprocess.Popen(sweep_command(out, "--png"), cwd=ROOT, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    killed = []
    watch = threading.Thread(target=kill_a_worker_mid_build, args=(sweep, killed))
    watch.start()
    stdout, stderr = sweep.communicate()
    watch.join()
    return out, sweep.returncode, stderr, killed


def rows_of(out):
    return {row["parameters"]["Rim.segments"]: row
            for row in json.loads((out / "sweep.json").read_text())}


def test_a_killed_worker_loses_nothing(swept):
    out, status, stderr, killed = swept
    no_traceback(stderr)
    assert killed, "no batch build was seen running"
    assert not psutil.pid_exists(killed[0]) or psutil.Process(killed[0]).status() == "zombie"
    rows = rows_of(out)
    assert sorted(rows) == ["32", "32.5", "33"]
    assert rows["32"]["error"] is None and rows["33"]["error"] is None, rows
    assert rows["32"]["printable"] and rows["32"]["genus"] == 0 and rows["32"]["borders"] == 2
    # every variant done once, in its folder; nothing half-written is left
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == sorted(
        row["variant"] for row in rows.values())
    for row in rows.values():
        no_traceback((out / row["variant"] / "log.txt").read_text())
    assert status == 1 and "2 of 3 variants built" in stderr, stderr


def test_a_failing_variant_is_a_row_with_its_error(swept):
    out, _, stderr, _ = swept
    row = rows_of(out)["32.5"]
    assert row["error"] == "--set Rim.segments=32.5: Rim: segments takes a whole number"
    assert row["error"] in stderr
    table = (out / "sweep.csv").read_text().splitlines()
    assert table[0].startswith("variant,label,parameters,printable")
    assert len(table) == 4 and sum(row["error"] in line for line in table) == 1


def test_a_variant_is_what_the_batch_builds(swept, tmp_path):
    """The batch run by hand with the variant's arguments: the same JSON but
    for the timings, the same STL byte for byte, the same picture."""
    out, *_ = swept
    row = rows_of(out)["33"]
    stl, png = tmp_path / "solid.stl", tmp_path / "render.png"
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", *row["argv"],
                          "--json", "--allow-invalid", "--stl", str(stl), "--png", str(png)],
                         cwd=ROOT, capture_output=True, text=True)
    no_traceback(run.stderr)
    assert run.returncode == 0, run.stderr
    here, there = json.loads(run.stdout), json.loads((out / row["variant"] / "report.json")
                                                      .read_text())
    assert here.pop("timings").keys() == there.pop("timings").keys()
    assert here == there
    assert stl.read_bytes() == (out / row["variant"] / "solid.stl").read_bytes()
    assert png.read_bytes() == (out / row["variant"] / "render.png").read_bytes()
    assert (out / "contact.png").stat().st_size > 0


def test_an_interrupted_sweep_resumes(swept, tmp_path):
    """Interrupted (SIGINT) once a variant is done, one line says so; run
    again, the sweep builds only the variants not done, and its table is
    the uninterrupted sweep's."""
    command = sweep_command(tmp_path, "--workers", "1")
    sweep = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    while sweep.poll() is None and not list(tmp_path.glob("v-*/result.json")):
        time.sleep(0.05)
    sweep.send_signal(signal.SIGINT)
    _, stderr = sweep.communicate()
    no_traceback(stderr)
    done = {p.parent.name: p.read_bytes() for p in tmp_path.glob("v-*/result.json")}
    assert 1 <= len(done) and sweep.returncode in (130, 1), stderr
    if sweep.returncode == 130:
        assert stderr.strip().splitlines()[-1].startswith("error: interrupted"), stderr
    again = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    no_traceback(again.stderr)
    assert f"3 variants, {len(done)} done earlier" in again.stderr, again.stderr
    assert {name: (tmp_path / name / "result.json").read_bytes() for name in done} == done
    strip = ("seconds", "model_s", "build_s")
    assert ({k: {f: v for f, v in row.items() if f not in strip} for k, row in
             rows_of(tmp_path).items()} ==
            {k: {f: v for f, v in row.items() if f not in strip} for k, row in
             rows_of(swept[0]).items()})


def test_grids_seeds_and_topology_variants_multiply():
    from blender_manifold_addon.headless import sweep
    args = sweep.parser().parse_args([RIM, "--variants", "0-1", "--jitter", "4,7-8", "--set",
                                      "Rim.radius=1:2:2", "--set", "Rim.width=0.3"])
    plan = sweep.plan(args)
    assert len(plan) == len({v["name"] for v in plan}) == 2 * 3 * 2
    assert {(v["parameters"]["variant"], v["parameters"]["jitter"], v["parameters"]["Rim.radius"])
            for v in plan} == {(k, s, r) for k in (0, 1) for s in (4, 7, 8) for r in ("1", "2")}
    for v in plan:
        assert v["argv"].count("--variant") == v["argv"].count("--jitter") == 1
        assert "Rim.width=0.3" in v["argv"] and "Rim.width" not in v["label"]
    for bad, message in ((["--jitter", "9-3"], "--jitter 9-3"), (["--variants", "x"], "--variants x"),
                         (["--set", "Rim.radius=1:2"], "START:STOP:COUNT")):
        with pytest.raises(sweep.BadInput, match=message):
            sweep.plan(sweep.parser().parse_args([RIM, *bad]))
