"""Sweeps: variants per minute with one and two local Dask workers, against
the batch run variant after variant by hand; Dask's cost per task; and from
those, on paper, what 1,000 variants take on 50 workers.

    .venv/bin/python benchmarks/sweep.py [--variants 6] [--sculpture dyck_disk_loop]

The variants are a grid of one parameter of the sculpture (``--set``), each
built with its print checks at level 1. Three sides, one after another, each
in a fresh results folder:
  - batch: the batch's command line that the sweep runs for each variant,
    run here one variant after another (what a shell loop does);
  - sweep, 1 worker and sweep, 2 workers: ``python -m
    blender_manifold_addon.sweep`` on a LocalCluster, from its start (the
    cluster's start included) to its end.
Then the cost of Dask itself: a LocalCluster of two workers started, and
2,000 empty tasks through it. And the batch's ``model`` stage (running the
build script) against its build, on ``dyck_ring_5`` at level 3 as the gallery
builds it: cold (a fresh Blender user folder: the features' node groups are
built) and warm (they are appended from the library the cold run kept,
``generators.group_library``), medians of --repeat runs each. Results are
printed and written to sweep.md beside this script, with the machine's cores
and load.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path[:0] = [str(ROOT), str(HERE)]

from blender_manifold_addon.headless import sweep  # noqa: E402
from machine import load_text, state  # noqa: E402

EMPTY_TASKS = 2000


def grid(args):
    return ["--set", f"{args.param}={args.start}:{args.stop}:{args.variants}", "--levels", "1",
            "--print-checks"]


def batch_loop(args, out):
    """Seconds to run every variant's batch command one after another."""
    parsed = sweep.parser().parse_args([args.sculpture, *grid(args)])
    env = os.environ | {"PYTHONPATH": str(ROOT)}
    start = time.perf_counter()
    for v in sweep.plan(parsed):
        folder = out / v["name"]
        folder.mkdir(parents=True)
        subprocess.run(sweep.batch_command(v["argv"], folder, png=False), env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def sweep_run(args, out, workers):
    """Seconds of the whole sweep with ``workers`` local workers, and its rows."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "blender_manifold_addon.sweep", args.sculpture,
                    *grid(args), "--out", str(out), "--workers", str(workers)], cwd=ROOT,
                   stderr=subprocess.DEVNULL)
    seconds = time.perf_counter() - start
    return seconds, json.loads((out / "sweep.json").read_text())


def dask_costs():
    """(seconds to start a 2-worker LocalCluster, ms per empty task through it)."""
    from distributed import Client, LocalCluster
    start = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=50) as cluster, \
            Client(cluster) as client:
        started = time.perf_counter() - start
        client.submit(int).result()
        t = time.perf_counter()
        client.gather(client.map(int, range(EMPTY_TASKS)))
        per_task = (time.perf_counter() - t) / EMPTY_TASKS
    return started, 1e3 * per_task


def model_stage(repeat):
    """Median (model, build) seconds the batch reports for dyck_ring_5 at level 3,
    cold (node groups built) and warm (appended from the library)."""
    cold, warm = [], []
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as user:
            env = os.environ | {"PYTHONPATH": str(ROOT), "BLENDER_USER_RESOURCES": user}
            for runs in (cold, warm):
                run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch",
                                      "dyck_ring_5", "--levels", "3", "--json"], env=env,
                                     capture_output=True, text=True, check=True)
                t = json.loads(run.stdout)["timings"]
                runs.append((t["model"], t["build"]))

    def median(runs, k):
        return sorted(r[k] for r in runs)[len(runs) // 2]
    return {name: (median(runs, 0), median(runs, 1)) for name, runs in
            (("cold", cold), ("warm", warm))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sculpture", default="dyck_disk_loop")
    ap.add_argument("--param", default="Loop 1.waist_radius")
    ap.add_argument("--start", type=float, default=0.45)
    ap.add_argument("--stop", type=float, default=0.55)
    ap.add_argument("--variants", type=int, default=6)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    begin = state()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        loop = batch_loop(args, tmp / "batch")
        one, rows = sweep_run(args, tmp / "one", 1)
        two, _ = sweep_run(args, tmp / "two", 2)
    started, per_task_ms = dask_costs()
    stage = model_stage(args.repeat)
    end = state()
    n = args.variants
    built = [r for r in rows if r.get("error") is None]
    per_variant = sum(r["seconds"] for r in built) / max(len(built), 1)
    model = sum(r["model_s"] for r in built) / max(len(built), 1)
    build = sum(r["build_s"] for r in built) / max(len(built), 1)
    rate = {k: 60 * n / s for k, s in (("batch", loop), ("one", one), ("two", two))}
    efficiency = rate["two"] / (2 * rate["one"])
    waves = -(-1000 // 50)
    lines = [
        "# Sweeps: variants per minute on a local Dask cluster",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M')} on {platform.machine()}, "
        f"{begin['cores']} cores, CPython {platform.python_version()}.",
        load_text(begin, end, "the three sides ran one after another, so each saw the load "
                              "of its own minutes"),
        "Rerun: `.venv/bin/python benchmarks/sweep.py`.",
        "",
        f"{n} variants of `{args.sculpture}` (`--set \"{args.param}={args.start}:{args.stop}:"
        f"{n}\" --levels 1 --print-checks`), {len(built)} built. Each variant is the batch "
        f"in a process of its own: on average {per_variant:.1f} s with one worker, of which "
        f"the batch reports {model:.1f} s modelling (running the build script: creating the "
        f"features' Geometry Nodes groups) and {build:.2f} s building with its checks; the "
        f"rest is the process starting (importing bpy) and the STL written.",
        "",
        "| side | seconds | variants per minute | ratio to the batch loop |",
        "|---|---|---|---|",
        f"| the batch, one variant after another | {loop:.1f} | {rate['batch']:.1f} | 1.00 |",
        f"| sweep, 1 worker | {one:.1f} | {rate['one']:.1f} | {rate['one'] / rate['batch']:.2f} |",
        f"| sweep, 2 workers | {two:.1f} | {rate['two']:.1f} | {rate['two'] / rate['batch']:.2f} |",
        "",
        f"Scaling from 1 to 2 workers: {rate['two'] / rate['one']:.2f}×, an efficiency of "
        f"{efficiency:.0%} (2 cores, shared with the scheduler, the client and whatever else the machine runs).",
        f"Dask itself: a LocalCluster of 2 worker processes starts in {started:.1f} s; an "
        f"empty task through it costs {per_task_ms:.2f} ms (2,000 tasks).",
        "",
        "## The batch's model stage",
        "",
        f"`dyck_ring_5 --levels 3`, medians of {args.repeat} runs: *cold* in a fresh Blender "
        "user folder, where the features' Geometry Nodes groups are built (each node, link "
        "and input value added from Python makes Blender update the whole tree), *warm* "
        "with them appended from the library the cold run kept "
        "(`generators/group_library.py`), as every later batch run, sweep variant and "
        "session has them.",
        "",
        "| | model s | build s | model / build |",
        "|---|---|---|---|",
        *(f"| {name} | {m:.2f} | {b:.2f} | {m / b:.2f} |" for name, (m, b) in stage.items()),
        "",
        "## On paper: 1,000 variants on 50 workers",
        "",
        f"A worker builds one variant at a time, so 1,000 variants on 50 workers are "
        f"{waves} waves of variants; the scheduler adds about {per_task_ms:.1f} ms a task "
        f"({1000 * per_task_ms / 1e3:.1f} s for all 1,000, spread over the run), and the "
        f"workers start once. With this run's per-variant cost ({per_variant:.1f} s) that "
        f"is {waves} × {per_variant:.1f} s ≈ {waves * per_variant / 60:.1f} min; with the "
        f"gallery's builds with print checks (6 to 100 s a variant on these cores) "
        f"{waves * 6 / 60:.0f} to {waves * 100 / 60:.0f} min, against "
        f"{1000 * 6 / 3600:.1f} to {1000 * 100 / 3600:.0f} h on one worker. Variants of "
        f"unequal cost fill the waves unevenly: Dask hands the next variant to whichever "
        f"worker is free, so the run ends about one variant's time after the total work "
        f"divided by 50.",
    ]
    (HERE / "sweep.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
