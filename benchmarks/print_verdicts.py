"""The print checks' verdicts and costs on STLs, dumped to compare two versions.

    .venv/bin/python benchmarks/print_verdicts.py dump OUT STL ...
    .venv/bin/python benchmarks/print_verdicts.py compare BEFORE AFTER

``dump`` runs ``check_print`` (automatic pose, default settings, as the
gallery does) on each STL in a fresh process of its own and writes
OUT/<name>.json: the report's JSON ``print`` block, digests of the posed
vertices and of every per-sample array of the gap and bore checks (widths,
faces across, far points, samples), the CPU seconds of each part (the host is
shared: wall-clock time is noisy, a process's CPU time much less) and the
peak memory above what the process held before the checks.

``compare`` says, per piece in both, whether the two are the same to the last
bit (every digest and the whole ``print`` block), else whether the verdicts
are: the same findings (check, severity, faces), the same pose, and the
narrowest gap and bore within 0.01 mm; and prints the CPU seconds and peak MB
side by side.
"""

import argparse
import hashlib
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

#: how far the narrowest gap and bore may move where the checks are not exact (mm)
TOLERANCE_MM = 0.01


def digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(memoryview(a.tobytes()))
    return h.hexdigest()[:16]


def memory(key: str) -> int:
    """This process's resident memory (VmRSS) or its peak (VmHWM), in bytes."""
    with open("/proc/self/status") as f:
        return int(next(x for x in f if x.startswith(key)).split()[1]) * 1024


class _CpuClock:
    """``time`` as ``printing.Clock`` reads it, its perf_counter this process's CPU time."""

    perf_counter = staticmethod(time.process_time)


def measure(stl: str) -> dict:
    """One piece, in this process."""
    from blender_manifold_addon.core import printing
    from blender_manifold_addon.core.io import read_stl

    mesh = read_stl(stl)
    v, t = mesh.vertices, mesh.triangles()
    printing.time = _CpuClock  # the report's parts in CPU seconds
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")  # the high-water mark starts again from here
    base = memory("VmRSS")
    cpu = time.process_time()
    posed, report = printing.check_print(v, t, pose="auto")
    cpu = time.process_time() - cpu
    peak = memory("VmHWM") - base
    arrays = {}
    for name, c in (("gaps", report.gaps), ("bores", report.bores)):
        arrays[name] = {"width": digest(c.width), "other_face": digest(c.other_face),
                        "measured": digest(c.measured, c.far_points),
                        "samples": digest(c.samples.points, c.samples.face)}
    return {"triangles": len(t), "cpu": cpu, "parts": report.timings, "peak_mb": peak / 1e6,
            "maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3,
            "posed": digest(posed), "arrays": arrays,
            "print": json.loads(json.dumps(report.as_dict()))}


def dump(out: Path, stls: list[str]) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for stl in stls:
        name = Path(stl).stem
        run = subprocess.run([sys.executable, __file__, "measure", stl], cwd=ROOT,
                             capture_output=True, text=True)
        if run.returncode:
            raise SystemExit(f"{name}: the checks failed:\n{run.stderr}")
        row = json.loads(run.stdout.strip().splitlines()[-1])
        (out / f"{name}.json").write_text(json.dumps(row, indent=1))
        parts = " / ".join(f"{x:.1f}" for x in row["parts"].values())
        print(f"{name}: {row['cpu']:.2f} CPU s ({parts}), {row['peak_mb']:.0f} MB", flush=True)


def _close(a, b) -> bool:
    return (a is None) == (b is None) and (a is None or abs(a - b) <= TOLERANCE_MM)


def same_verdict(a: dict, b: dict) -> bool:
    """The same checks fail or warn, on the same faces, in the same pose, and
    the narrowest gap and bore within ``TOLERANCE_MM``."""
    def said(row):  # findings without the numbers they quote (widths move within the tolerance)
        return sorted((f["check"], f["severity"], f["element"], f["indices"])
                      for f in row["print"]["findings"])
    return (said(a) == said(b) and a["print"]["pose"] == b["print"]["pose"]
            and all(_close(a["print"][k], b["print"][k]) for k in ("min_gap_mm", "min_bore_mm")))


def compare(before: Path, after: Path) -> int:
    differ = 0
    total = [0.0, 0.0]
    print("| example | CPU s before | CPU s after | peak MB before / after | same |")
    print("|---|---|---|---|---|")
    for fa in sorted(before.glob("*.json")):
        fb = after / fa.name
        if not fb.exists():
            continue
        a, b = json.loads(fa.read_text()), json.loads(fb.read_text())
        exact = all(a[k] == b[k] for k in ("posed", "arrays", "print"))
        same = "bit for bit" if exact else ("verdicts" if same_verdict(a, b) else "**NO**")
        differ += same == "**NO**"
        total[0] += a["cpu"]
        total[1] += b["cpu"]
        print(f"| {fa.stem} | {a['cpu']:.2f} | {b['cpu']:.2f} | {a['peak_mb']:.0f} / "
              f"{b['peak_mb']:.0f} | {same} |")
    print(f"| all | {total[0]:.1f} | {total[1]:.1f} | | {differ} differ |")
    return 1 if differ else 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="what", required=True)
    d = sub.add_parser("dump")
    d.add_argument("out", type=Path)
    d.add_argument("stls", nargs="+")
    c = sub.add_parser("compare")
    c.add_argument("before", type=Path)
    c.add_argument("after", type=Path)
    m = sub.add_parser("measure")
    m.add_argument("stl")
    args = p.parse_args(argv)
    if args.what == "measure":
        print(json.dumps(measure(args.stl)))
    elif args.what == "dump":
        dump(args.out, args.stls)
    else:
        return compare(args.before, args.after)


if __name__ == "__main__":
    sys.exit(main())
