"""Our print checks on every gallery piece, against Blender's own ray casts, side by side.

    .venv/bin/python benchmarks/print_checks.py [NAME ...] [--repeat 1]

For each gallery example (default: all of them, as ``scripts/gallery.py``
builds them), built at its gallery level by the batch entry and read back from
the STL it writes (millimetres), a fresh process of its own times, in the same
run:
  - ours: ``check_print`` as the gallery runs it (automatic pose, overhangs and
    support, stability, bores, gaps), wall-clock and CPU time, its parts (the
    report's ``timings``) and the process's peak resident memory during it
    above what it held before (the kernel's high-water mark, reset first);
  - Blender: a ``mathutils.bvhtree.BVHTree`` of the same triangles and one ray
    per face from its centre, the way the 3D-Print Toolbox measures thickness
    (inwards, up to the minimum wall), and one outwards across the air up to
    the minimum bore (what our bore check measures, from many more points:
    ours sample the surface every min_bore/10).
Each time is the median of --repeat runs. The target (issue 25): every piece's
print checks within 3 s and 300 MB on this 2-core machine. The verdicts
(narrowest gap and bore, the checks that failed or warned) are recorded beside
the times, so that a faster check can be seen to say the same. Results are
printed and written to print_checks.md beside this script.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from blender_manifold_addon import examples  # noqa: E402
from machine import load_text, state  # noqa: E402  (beside this script)

#: the target per piece: seconds of wall-clock time, and megabytes of peak memory
TARGET_S, TARGET_MB = 3.0, 300.0


def built(name, folder):
    """The example's STL at its gallery level, in millimetres."""
    stl = Path(folder) / f"{name}.stl"
    level = str(examples.module(name).LEVELS)
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", name,
                          "--levels", level, "--stl", str(stl), "--quiet"], cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True,
                         text=True)
    if run.returncode != 0:
        raise SystemExit(f"{name}: the batch build failed:\n{run.stderr}")
    return stl


def memory(key):
    """This process's resident memory (VmRSS) or its peak (VmHWM), in bytes."""
    with open("/proc/self/status") as f:
        return int(next(x for x in f if x.startswith(key)).split()[1]) * 1024


def timed(work, repeat):
    """(median wall seconds, median CPU seconds, the first result, its peak
    bytes above the memory held before it)."""
    walls, cpus, first, peak = [], [], None, None
    for k in range(repeat):
        if k == 0:
            with open("/proc/self/clear_refs", "w") as f:
                f.write("5")  # the high-water mark starts again from here
            base = memory("VmRSS")
        w, c = time.perf_counter(), time.process_time()
        result = work()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
        if k == 0:
            first, peak = result, memory("VmHWM") - base
    return statistics.median(walls), statistics.median(cpus), first, peak


def blender_rays(vertices, triangles, reach, inwards):
    """One BVH ray per face from its centre along the normal (``inwards``: the
    Toolbox's thickness) up to ``reach``; the number of faces hit."""
    from mathutils import Vector
    from mathutils.bvhtree import BVHTree

    from blender_manifold_addon.core.overhang import face_frames

    tree = BVHTree.FromPolygons(vertices.tolist(), triangles.tolist(), all_triangles=True)
    normals = face_frames(vertices, triangles)[0]
    centres = vertices[triangles].mean(axis=1)
    sign = -1.0 if inwards else 1.0
    hits = 0
    for c, n in zip(centres.tolist(), (sign * normals).tolist()):
        d = Vector(n)
        if tree.ray_cast(Vector(c) + d * 1e-4, d, reach)[0] is not None:
            hits += 1
    return hits


def measure(stl, repeat):
    """One piece, in this process: a JSON line of its figures."""
    from blender_manifold_addon.core.io import read_stl
    from blender_manifold_addon.core.printer import PrinterSettings
    from blender_manifold_addon.core.printing import check_print

    import bpy  # noqa: F401  (mathutils comes with it)

    settings = PrinterSettings()
    mesh = read_stl(stl)
    v, t = mesh.vertices, mesh.triangles()
    wall, cpu, (_, report), peak = timed(lambda: check_print(v, t, settings, pose="auto"),
                                         repeat)
    thick = timed(lambda: blender_rays(v, t, settings.min_wall, True), repeat)
    across = timed(lambda: blender_rays(v, t, settings.min_bore, False), repeat)
    found = {kind: sorted({f.check for f in report.findings if f.severity == severity})
             for kind, severity in (("errors", "error"), ("warnings", "warning"))}
    print(json.dumps({"triangles": len(t), "size": float(np.ptp(v, axis=0).max()),
                      "gap samples": len(report.gaps.samples.points),
                      "bore samples": len(report.bores.samples.points),
                      "wall": wall, "cpu": cpu, "peak": peak, "parts": report.timings,
                      "thick": thick[0], "across": across[0],
                      "min_gap": report.gaps.narrowest, "min_bore": report.bores.narrowest,
                      **found}))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("names", nargs="*", help="examples (default: the whole gallery)")
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--measure", help=argparse.SUPPRESS)  # an STL: one piece, this process
    args = p.parse_args(argv)
    if args.measure:
        return measure(args.measure, args.repeat)
    names = args.names or examples.available()
    start = state()
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for name in names:
            stl = built(name, folder)
            print(f"==> {name}", flush=True)
            run = subprocess.run([sys.executable, __file__, "--measure", str(stl),
                                  "--repeat", str(args.repeat)], cwd=ROOT,
                                 capture_output=True, text=True)
            if run.returncode != 0:
                raise SystemExit(f"{name}: the measurement failed:\n{run.stderr}")
            row = {"name": name, "level": examples.module(name).LEVELS,
                   **json.loads(run.stdout.strip().splitlines()[-1])}
            rows.append(row)
            print(row, flush=True)
            stl.unlink()
    write(rows, args.repeat, start, state())


def fmt(x):
    return "none within reach" if x is None else f"{x:.2f}"


def verdict(r):
    said = ("errors: " + ", ".join(r["errors"])) if r["errors"] else "no errors"
    return said + ("; warns: " + ", ".join(r["warnings"]) if r["warnings"] else "")


def write(rows, repeat, start, end):
    met = [r for r in rows if r["wall"] <= TARGET_S and r["peak"] / 1e6 <= TARGET_MB]
    lines = ["# Print checks: ours on every gallery piece, against Blender's BVH ray casts", "",
             f"Measured {time.strftime('%Y-%m-%d %H:%M', time.gmtime())} UTC on "
             f"{platform.machine()}, {os.cpu_count()} cores, CPython "
             f"{platform.python_version()}, median of {repeat} run(s), each piece in a fresh "
             "process. " + load_text(start, end, "CPU seconds are that process's own")
             + " Rerun: `.venv/bin/python benchmarks/print_checks.py`.", "",
             "Each example as built at its gallery level, in millimetres, default printer "
             "settings. *print checks* = `check_print` with the automatic pose, as the gallery "
             "runs it; *parts*: its `timings` (pose, overhang and support, stability, bores, "
             "gaps); *peak MB*: the process's resident memory at its peak during the first "
             "run, less what it held before; *samples*: the gap and bore checks' (every "
             "min_gap/2 and min_bore/10, or coarser within 2,000,000). *Blender thickness* = "
             "one `BVHTree.ray_cast` per face inwards up to the minimum wall, as the 3D-Print "
             "Toolbox checks thickness; *Blender across* = one per face outwards up to the "
             "minimum bore, the peer of our bore check (which casts from every sample, "
             "several per face). Ratio = our bores / Blender across, wall-clock (above 1: we "
             f"take longer). Target (issue 25): {TARGET_S:g} s and {TARGET_MB:g} MB per piece; "
             f"met by {len(met)} of {len(rows)}.", "",
             "| example | level | triangles | size mm | samples (gap / bore) | print checks s "
             "(CPU) | peak MB | target | parts s | Blender thickness s | Blender across s "
             "| ratio | narrowest gap / bore mm | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ok = "met" if r in met else "**missed**"
        bores = r["parts"].get("bores", 0.0)
        lines.append(
            f"| {r['name']} | {r['level']} | {r['triangles']:,} | {r['size']:.0f} "
            f"| {r['gap samples']:,} / {r['bore samples']:,} "
            f"| {r['wall']:.2f} ({r['cpu']:.2f}) | {r['peak'] / 1e6:.0f} | {ok} "
            f"| {' / '.join(f'{x:.1f}' for x in r['parts'].values())} "
            f"| {r['thick']:.2f} | {r['across']:.2f} | {bores / r['across']:.2f} "
            f"| {fmt(r['min_gap'])} / {fmt(r['min_bore'])} | {verdict(r)} |")
    (HERE / "print_checks.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
