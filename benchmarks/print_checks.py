"""Our print checks against Blender's own ray casts, side by side.

    .venv/bin/python benchmarks/print_checks.py [NAME ...] [--repeat 3]

For each gallery example (default: whole, dyck_ring_5), built at its gallery
level by the batch entry and read back from the STL it writes (millimetres),
it times, in the same run:
  - ours: ``check_print`` (automatic pose, overhangs, stability, gaps, bores),
    and its gap and bore checks on their own;
  - Blender: a ``mathutils.bvhtree.BVHTree`` of the same triangles and one ray
    per face from its centre, the way the 3D-Print Toolbox measures thickness
    (inwards, up to the minimum wall), and one outwards across the air up to
    twice the minimum bore (what our bore check measures, from many more
    points: ours sample the surface every min_bore/10).
Each figure is the median of --repeat runs, wall-clock and CPU time. Results
are printed and written to print_checks.md beside this script.
"""

import argparse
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
from blender_manifold_addon.core import clearance  # noqa: E402
from blender_manifold_addon.core.io import read_stl  # noqa: E402
from blender_manifold_addon.core.overhang import face_frames  # noqa: E402
from blender_manifold_addon.core.printer import PrinterSettings  # noqa: E402
from blender_manifold_addon.core.printing import check_print  # noqa: E402
from machine import load_text, state  # noqa: E402  (beside this script)


def built(name, folder):
    """The example's solid at its gallery level, in millimetres: (vertices, triangles)."""
    stl = Path(folder) / f"{name}.stl"
    level = str(examples.module(name).LEVELS)
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", name,
                          "--levels", level, "--stl", str(stl), "--quiet"], cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True,
                         text=True)
    if run.returncode != 0:
        raise SystemExit(f"{name}: the batch build failed:\n{run.stderr}")
    mesh = read_stl(stl)
    return mesh.vertices, mesh.triangles()


def timed(work, repeat):
    """(median wall seconds, median CPU seconds, the last result)."""
    walls, cpus = [], []
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        result = work()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus), result


def blender_rays(vertices, triangles, reach, inwards):
    """One BVH ray per face from its centre along the normal (``inwards``: the
    Toolbox's thickness) up to ``reach``; the number of faces hit."""
    from mathutils import Vector
    from mathutils.bvhtree import BVHTree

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


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("names", nargs="*", default=["whole", "dyck_ring_5"])
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args(argv)
    import bpy  # noqa: F401  (mathutils comes with it)

    settings = PrinterSettings()
    start = state()
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for name in args.names:
            v, t = built(name, folder)
            normals = face_frames(v, t)[0]
            print(f"==> {name}: {len(t):,} triangles", flush=True)
            base = memory("VmRSS")
            full = timed(lambda: check_print(v, t, settings, pose="auto"), args.repeat)
            peak = memory("VmHWM") - base  # the first of them: the process's peak then
            gaps = timed(lambda: clearance.gaps(v, t, normals, settings), args.repeat)
            bores = timed(lambda: clearance.bores(v, t, normals, settings), args.repeat)
            thick = timed(lambda: blender_rays(v, t, settings.min_wall, True), args.repeat)
            across = timed(lambda: blender_rays(v, t, settings.min_bore, False), args.repeat)
            report = full[2][1]
            rows.append({"name": name, "level": examples.module(name).LEVELS,
                         "triangles": len(t), "size": np.ptp(v, axis=0).max(),
                         "gap samples": len(gaps[2].samples.points),
                         "bore samples": len(bores[2].samples.points),
                         "full": full, "peak": peak, "parts": full[2][1].timings,
                         "gaps": gaps, "bores": bores, "thick": thick,
                         "across": across, "min_gap": report.gaps.narrowest,
                         "min_bore": report.bores.narrowest})
            print({k: (round(x[0], 2), round(x[1], 2)) if isinstance(x, tuple) else x
                   for k, x in rows[-1].items()}, flush=True)
    write(rows, args.repeat, start, state())


def memory(key):
    """This process's resident memory (VmRSS) or its peak (VmHWM), in bytes."""
    with open("/proc/self/status") as f:
        return int(next(x for x in f if x.startswith(key)).split()[1]) * 1024


def fmt(x):
    return "none within reach" if x is None else f"{x:.2f}"


def write(rows, repeat, start, end):
    lines = ["# Print checks: ours against Blender's BVH ray casts", "",
             f"Measured {time.strftime('%Y-%m-%d %H:%M', time.gmtime())} UTC on "
             f"{platform.machine()}, {os.cpu_count()} cores, CPython "
             f"{platform.python_version()}, bpy {__import__('bpy').app.version_string}, "
             f"median of {repeat} runs. "
             + load_text(start, end, "CPU seconds are this process's own")
             + " Rerun: `.venv/bin/python benchmarks/print_checks.py`.", "",
             "Each example as built at its gallery level, in millimetres, default printer "
             "settings. *all checks* = `check_print` with the automatic pose; *gaps*, "
             "*bores* = those checks alone (samples every min_gap/2 and min_bore/10); "
             "*Blender thickness* = one `BVHTree.ray_cast` per face inwards up to the "
             "minimum wall, as the 3D-Print Toolbox checks thickness; *Blender across* = "
             "one per face outwards up to the minimum bore, the peer of our bore "
             "check (which casts from every sample, several per face). Ratio = our bores / "
             "Blender across, wall-clock (above 1: we take longer). *peak MB*: the "
             "process's resident memory at its peak during the first *all checks* run, less "
             "what it held before; *parts*: that run's `timings` (pose, overhang, stability, "
             "gaps, bores). Target (issue 25): all checks within 3 s and 300 MB per "
             "gallery piece on this 2-core machine.", "",
             "| example | level | triangles | size mm | samples (gap / bore) | all checks s "
             "(CPU) | peak MB | parts s | gaps s (CPU) | bores s (CPU) | Blender thickness s "
             "| Blender across s | ratio | narrowest gap / bore mm |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['name']} | {r['level']} | {r['triangles']:,} | {r['size']:.0f} "
            f"| {r['gap samples']:,} / {r['bore samples']:,} "
            f"| {r['full'][0]:.2f} ({r['full'][1]:.2f}) | {r['peak'] / 1e6:.0f} "
            f"| {' / '.join(f'{x:.1f}' for x in r['parts'].values())} "
            f"| {r['gaps'][0]:.2f} ({r['gaps'][1]:.2f}) "
            f"| {r['bores'][0]:.2f} ({r['bores'][1]:.2f}) | {r['thick'][0]:.2f} "
            f"| {r['across'][0]:.2f} | {r['bores'][0] / r['across'][0]:.2f} "
            f"| {fmt(r['min_gap'])} / {fmt(r['min_bore'])} |")
    (HERE / "print_checks.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
