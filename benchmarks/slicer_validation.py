"""Our support estimate against a real slicer's: PrusaSlicer's support filament.

    .venv/bin/python benchmarks/slicer_validation.py [NAME ...] [--all] [--update]

For each gallery example (default: a handful of the smaller ones; ``--all``:
every one, about an hour), the batch writes its 3MF twice, as modelled and
in the automatic pose, with the print checks' JSON; PrusaSlicer's command
line slices each with support on, told what our printer settings assume
(``MATCHED``: overhangs from 45°, 0.2 mm layers; its defaults otherwise), and
the G-code's extrusion is summed per feature type (``;TYPE:Support material``
and ``;TYPE:Support material interface``). Recorded beside this script
(slicer_validation.md):

- the rank correlation (Spearman's ρ) of our ``support_filament_mm3`` (and,
  for comparison, the columns' volume and the support area) with
  PrusaSlicer's support filament, over every sliced piece and pose;
- for how many of the pieces whose modelled pose is stable the automatic
  pose needs no more support filament than the modelled one.

Each piece's numbers are kept in slicer_validation.json as it is sliced, so
``--update NAME ...`` rebuilds only those pieces (after a change to them) and
records them with the others kept; and PrusaSlicer's answer is kept per 3MF
(by its SHA-256), so a 3MF the batch writes again byte for byte (a change to
our estimate that leaves the pose alone) is not sliced again.

Not a test: it needs PrusaSlicer (Debian: ``apt-get install prusa-slicer``)
and takes minutes; where ``prusa-slicer`` is not on the PATH it says so and
stops without writing anything.
"""

import argparse
import hashlib
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DEFAULT = ["saddle_chain", "wholly_partial_toroids", "sudanese_band", "moebius_rim_sculpture",
           "dyck_disk_loop", "wholly"]
RECORD = HERE / "slicer_validation.json"
SUPPORT = ("Support material", "Support material interface")
#: PrusaSlicer's options for what our printer settings assume (``core/printer.py``:
#: overhangs from 45° need support; ``core/support.py``: layers of 0.2 mm)
MATCHED = ("--support-material-threshold", "45", "--layer-height", "0.2",
           "--first-layer-height", "0.2")


def slicer() -> str | None:
    return shutil.which("prusa-slicer") or shutil.which("prusa-slicer-console")


def batch(name: str, pose: str, out: Path) -> dict:
    """The example's 3MF in ``pose`` at ``out``, and its JSON report."""
    run = subprocess.run([sys.executable, "-m", "blender_manifold_addon.batch", name,
                          "--pose", pose, "--3mf", str(out), "--json", "--quiet",
                          "--allow-invalid"], cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True,
                         text=True)
    if run.returncode != 0 or not out.exists():
        raise SystemExit(f"{name} ({pose}): the batch failed:\n{run.stderr}")
    return json.loads(run.stdout)


def slice_3mf(tool: str, model: Path) -> Path:
    gcode = model.with_suffix(".gcode")
    run = subprocess.run([tool, "--export-gcode", "--support-material", "--dont-arrange",
                          *MATCHED, "--output", str(gcode), str(model)],
                         capture_output=True, text=True)
    if run.returncode != 0 or not gcode.exists():
        raise SystemExit(f"{model.name}: PrusaSlicer failed:\n{run.stdout}\n{run.stderr}")
    return gcode


def extrusion_by_type(gcode: Path) -> dict[str, float]:
    """Millimetres of filament pushed per ``;TYPE:`` of the G-code (relative or
    absolute E, with G92 resets)."""
    relative, e, kind, out = False, 0.0, None, {}
    move = re.compile(r"^G[01]\b.*?\bE(-?[\d.]+)")
    for line in gcode.read_text(errors="replace").splitlines():
        if line.startswith(";TYPE:"):
            kind = line[6:].strip()
        elif line.startswith("M83"):
            relative = True
        elif line.startswith("M82"):
            relative = False
        elif line.startswith("G92"):
            m = re.search(r"\bE(-?[\d.]+)", line)
            if m:
                e = float(m.group(1))
        else:
            m = move.match(line)
            if m:
                value = float(m.group(1))
                step = value if relative else value - e
                e = e + step if relative else value
                if step > 0 and kind:
                    out[kind] = out.get(kind, 0.0) + step
    return out


def ranks(values: list[float]) -> list[float]:
    order = sorted(range(len(values)), key=lambda i: values[i])
    out = [0.0] * len(values)
    i = 0
    while i < len(order):  # ties share their mean rank
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            out[order[k]] = (i + j) / 2
        i = j + 1
    return out


def spearman(a: list[float], b: list[float]) -> float:
    ra, rb = ranks(a), ranks(b)
    n = len(a)
    ma, mb = sum(ra) / n, sum(rb) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    sa = sum((x - ma) ** 2 for x in ra) ** 0.5
    sb = sum((y - mb) ** 2 for y in rb) ** 0.5
    return cov / (sa * sb) if sa and sb else float("nan")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("names", nargs="*", default=DEFAULT)
    p.add_argument("--all", action="store_true", help="every gallery example")
    p.add_argument("--update", action="store_true",
                   help="keep the other pieces' recorded numbers (slicer_validation.json)")
    args = p.parse_args(argv)
    if args.all:
        sys.path.insert(0, str(ROOT))
        from blender_manifold_addon import examples
        args.names = examples.available()
    tool = slicer()
    if tool is None:
        print("skipped: PrusaSlicer's command line (prusa-slicer) is not installed "
              "(Debian: apt-get install prusa-slicer); nothing written")
        return 0
    said = subprocess.run([tool, "--help"], capture_output=True, text=True).stdout.splitlines()
    version = next((x.split()[0] for x in said if x.startswith("PrusaSlicer")), "PrusaSlicer")
    record = json.loads(RECORD.read_text()) if RECORD.exists() else {}
    record = record if isinstance(record, dict) else {}
    slices = record.get("slices", {})
    kept = record.get("rows", []) if args.update else []
    rows = [r for r in kept if r["name"] not in args.names]
    with tempfile.TemporaryDirectory() as folder:
        for name in args.names:
            row = {"name": name}
            for pose in ("model", "auto"):
                model = Path(folder) / f"{name}-{pose}.3mf"
                printed = batch(name, pose, model)["print"]
                key = f"{version} {hashlib.sha256(model.read_bytes()).hexdigest()}"
                if key not in slices:
                    used = extrusion_by_type(slice_3mf(tool, model))
                    slices[key] = {k: used.get(k, 0.0) for k in SUPPORT}
                row[pose] = {"stable": printed["stable"],
                             "estimate": printed["support_filament_mm3"],
                             "volume": printed["support_volume_mm3"],
                             "area": printed["support_area_mm2"],
                             "outline": printed["support_outline_mm"],
                             "filament": sum(slices[key].values()),
                             "interface": slices[key][SUPPORT[1]]}
                print(name, pose, row[pose], flush=True)
            rows.append(row)
            RECORD.write_text(json.dumps({"rows": rows, "slices": slices}, indent=1) + "\n")
    write(rows, version)
    return 0


def write(rows, version):
    pairs = [r[pose] for r in rows for pose in ("model", "auto")]
    filament = [x["filament"] for x in pairs]
    rho = spearman([x["estimate"] for x in pairs], filament)
    rho_volume = spearman([x["volume"] for x in pairs], filament)
    rho_area = spearman([x["area"] for x in pairs], filament)
    stable = [r for r in rows if r["model"]["stable"]]
    better = [r for r in stable if r["auto"]["filament"] <= r["model"]["filament"] * 1.001]
    lines = ["# Our support against PrusaSlicer's", "",
             f"Measured {time.strftime('%Y-%m-%d %H:%M', time.gmtime())} UTC on "
             f"{platform.machine()}, {os.cpu_count()} cores, with {version} (support on, "
             f"`{' '.join(MATCHED)}`, its defaults otherwise). Rerun: "
             f"`.venv/bin/python benchmarks/slicer_validation.py`.", "",
             f"Spearman's ρ of our support filament estimate with PrusaSlicer's support "
             f"filament, over {len(pairs)} slices ({len(rows)} pieces, two poses each): "
             f"**{rho:.2f}** (goal 0.95; the columns' volume alone: {rho_volume:.2f}, the "
             f"support area: {rho_area:.2f}). Of the {len(stable)} pieces "
             f"whose modelled pose is stable, the automatic pose needs no more filament on "
             f"**{len(better)}** (goal: all).", "",
             "| example | pose | stable | our estimate mm³ | our volume mm³ | our area mm² "
             "| PrusaSlicer support filament mm |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        for pose in ("model", "auto"):
            x = r[pose]
            lines.append(f"| {r['name']} | {pose} | {'yes' if x['stable'] else 'no'} "
                         f"| {x['estimate']:.0f} | {x['volume']:.0f} | {x['area']:.0f} "
                         f"| {x['filament']:.0f} |")
    (HERE / "slicer_validation.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
