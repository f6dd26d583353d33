"""Sweeps: many variants of one sculpture, each built by the batch, on a Dask
cluster, then compared in a table and a contact sheet.

    python -m blender_manifold_addon.sweep SCULPTURE [--jitter SEEDS] [--variants KS]
        [--set FEATURE.PARAM=START:STOP:COUNT | FEATURE.PARAM=VALUE ...]
        [--levels N] [--thickness MM] [--jitter-amount A] [--print-checks] [--pose MODE]
        [--png] [--out DIR] [--rank METRIC[:desc]] [--scheduler tcp://HOST:PORT] [--workers N]

A variant is one seed of ``--jitter`` (``1-200``, ``3,5,9-12``), one entry of
``--variants`` (the batch's ``--explore`` list: ``--variant K``) and one value
of every grid (``--set`` with START:STOP:COUNT: COUNT values evenly from START
to STOP; several grids multiply). Each variant is built by the batch itself,
``python -m blender_manifold_addon.batch SCULPTURE --set … --jitter … --json
--allow-invalid --stl … [--png …]`` in a process of its own (bpy is one per
process, and Dask runs a task on a worker's thread, where Blender is not
safe): its JSON and files are the batch's, bit for bit. ``--allow-invalid``
writes every variant's files, printable or not; the table says which is.

Results, in ``--out DIR`` (default ``sweep-SCULPTURE``): a folder per variant
(named by a hash of its batch arguments) holding ``report.json`` (the
batch's JSON), ``solid.stl``, ``render.png``, ``log.txt`` (the batch's
stderr) and ``result.json`` (its row); ``sweep.json`` and ``sweep.csv`` (one
row per variant, ranked by ``--rank``); ``contact.png`` with ``--png``.
A variant's folder is made under a temporary name and renamed into place when
the variant is done, so a folder with ``result.json`` is a done variant: a
sweep run again skips those (resumes), and an interrupted one loses only the
variants that were running. A variant the batch cannot build is a row with
its error; the sweep goes on. A worker that dies (its variant's batch process
dies with it) has its variant run again by Dask elsewhere.

The cluster: by default a Dask ``LocalCluster`` of one single-threaded worker
process per core (``--workers N`` to choose); ``--scheduler`` joins a
running one (``dask scheduler`` on one machine, ``dask worker tcp://HOST:8786
--nthreads 1`` on each; every worker needs this package importable and bpy
installed in its Python, and ``--out`` on a file system all of them share).
"""

import contextlib
import csv
import hashlib
import io
import itertools
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import numpy as np

from ..core.cli import Parser
from ..core.outputs import atomic_write
from ..core.pose import MODES

#: the folder the package sits in, for the batch processes' ``sys.path``, and
#: the package's name there (also where Blender imports it as ``bl_ext.…``)
PACKAGE_PARENT = Path(__file__).resolve().parents[2]
PACKAGE = Path(__file__).resolve().parents[1].name
RESULT = "result.json"
#: the most variants one sweep makes
MAX_VARIANTS = 100_000
#: the table's columns, in order
COLUMNS = ["variant", "label", "parameters", "printable", "borders", "sides", "euler", "genus",
           "volume_mm3", "support_mm2", "min_gap_mm", "min_bore_mm", "model_s", "build_s",
           "seconds", "error"]
NUMERIC = ["borders", "sides", "euler", "genus", "volume_mm3", "support_mm2", "min_gap_mm",
           "min_bore_mm", "model_s", "build_s", "seconds"]


class BadInput(ValueError):
    pass


def parser():
    p = Parser(prog="python -m blender_manifold_addon.sweep",
                                description="Build many variants of a sculpture on a Dask "
                                            "cluster and compare them.")
    p.add_argument("sculpture", help="example name, build script (.py) or .blend file")
    p.add_argument("--jitter", metavar="SEEDS",
                   help="one variant per seed: whole numbers and ranges, e.g. 1-200 or 3,5,9-12")
    p.add_argument("--jitter-amount", type=float, metavar="A", help="as the batch's")
    p.add_argument("--variants", metavar="KS",
                   help="one variant per entry of the batch's --explore list (its --variant K): "
                        "whole numbers and ranges, e.g. 0-7")
    p.add_argument("--set", action="append", default=[],
                   metavar="FEATURE.PARAM=START:STOP:COUNT",
                   help="a grid of COUNT values from START to STOP (grids multiply), or one "
                        "VALUE for every variant; repeatable")
    p.add_argument("--levels", type=int, help="subdivision levels (default: the sculpture's)")
    p.add_argument("--thickness", type=float, metavar="MM", help="the printed wall")
    p.add_argument("--print-checks", action="store_true",
                   help="run the print checks on every variant (support, gaps, bores)")
    p.add_argument("--pose", choices=MODES,
                   help="how each variant lies on the bed for its print checks, as the batch's "
                        "(implies --print-checks)")
    p.add_argument("--png", action="store_true",
                   help="render every variant and make a contact sheet of them")
    p.add_argument("--out", metavar="DIR", help="the results folder (default sweep-SCULPTURE)")
    p.add_argument("--rank", metavar="METRIC[:desc]",
                   help=f"order the table by a column ({', '.join(NUMERIC)}), "
                        f"ascending or :desc; default the variants' order")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="a running Dask scheduler (default: a local cluster)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="local worker processes (default one per core)")
    return p


# ------------------------------------------------------------------ the plan

def seeds(text, option="--jitter"):
    """``1-200`` or ``3,5,9-12`` as a list of whole numbers from 0 up."""
    out = []
    for part in text.split(","):
        lo, dash, hi = part.strip().partition("-")
        try:
            lo, hi = int(lo), int(hi if dash else lo)
        except ValueError:
            raise BadInput(f"{option} {text}: expected whole numbers and ranges such as 1-200 "
                           f"or 3,5,9-12") from None
        if lo < 0 or hi < lo:
            raise BadInput(f"{option} {text}: {part.strip()} is not a range of whole numbers "
                           f"from 0 up")
        if hi - lo >= MAX_VARIANTS:
            raise BadInput(f"{option} {text}: more than {MAX_VARIANTS:,}")
        out += range(lo, hi + 1)
    return list(dict.fromkeys(out))


def number(value):
    """A value as the batch reads it: 12 significant digits, 3 for 3.0."""
    return format(float(value), ".12g")


def grid_values(item):
    """(FEATURE.PARAM, its values as text) of one ``--set``."""
    target, eq, text = item.partition("=")
    if not eq or "." not in target:
        raise BadInput(f"--set {item!r}: expected FEATURE.PARAM=START:STOP:COUNT or "
                       f"FEATURE.PARAM=VALUE")
    if ":" not in text:
        return target, [text]
    parts = text.split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3 or not (np.isfinite(start) and np.isfinite(stop)):
            raise ValueError
    except (ValueError, IndexError):
        raise BadInput(f"--set {item}: expected START:STOP:COUNT, numbers and a whole "
                       f"count") from None
    if not 1 <= count <= MAX_VARIANTS:
        raise BadInput(f"--set {item}: COUNT must be from 1 to {MAX_VARIANTS:,}")
    return target, [number(v) for v in np.linspace(start, stop, count)]


def options(args):
    """The batch options every variant shares."""
    out = []
    if args.levels is not None:
        out += ["--levels", str(args.levels)]
    if args.thickness is not None:
        out += ["--thickness", number(args.thickness)]
    if args.jitter_amount is not None:
        out += ["--jitter-amount", number(args.jitter_amount)]
    if args.print_checks:
        out.append("--print-checks")
    if args.pose:
        out += ["--pose", args.pose]
    return out


def plan(args):
    """Every variant the arguments make: dicts of name, label, parameters and
    the batch's arguments (without its outputs)."""
    grids = [grid_values(item) for item in args.set]
    seed_list = seeds(args.jitter) if args.jitter is not None else [None]
    topologies = seeds(args.variants, "--variants") if args.variants is not None else [None]
    total = len(seed_list) * len(topologies) * int(np.prod([len(v) for _, v in grids]))
    if total > MAX_VARIANTS:
        raise BadInput(f"{total:,} variants: more than {MAX_VARIANTS:,}")
    shared = options(args)
    out = []
    for topology, values, seed in itertools.product(topologies,
                                                    itertools.product(*(v for _, v in grids)),
                                                    seed_list):
        params = {t: v for (t, _), v in zip(grids, values)}
        argv = [args.sculpture, *(a for t, v in params.items() for a in ("--set", f"{t}={v}"))]
        # what varies from variant to variant names it
        label = [f"{t}={v}" for t, v in params.items() if len(dict(grids)[t]) > 1]
        for option, value, name in (("--variant", topology, "variant"),
                                    ("--jitter", seed, "jitter")):
            if value is not None:
                argv += [option, str(value)]
                params[name] = value
                label.append(f"{name} {value}")
        argv += shared
        digest = hashlib.sha1(json.dumps(argv).encode()).hexdigest()[:12]
        out.append({"name": f"v-{digest}", "parameters": params, "argv": argv,
                    "label": ", ".join(label) or args.sculpture})
    return out


# ----------------------------------------------------------- one variant, on a worker

def _pdeathsig():
    """A call that makes this process end when its parent does (Linux's
    prctl), looked up here: the batch process runs it between fork and exec,
    where nothing may import or take a lock. None elsewhere."""
    try:
        import ctypes
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    return lambda: prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG


#: run in each batch process, so a killed worker leaves no build running
#: (where it cannot, the orphan only finishes in its own temporary folder)
_DIE_WITH_PARENT = _pdeathsig() if sys.platform.startswith("linux") else None


def batch_command(argv, folder, png):
    """The batch's command line for a variant writing into ``folder``."""
    outputs = ["--stl", str(folder / "solid.stl")]
    if png:
        outputs += ["--png", str(folder / "render.png")]
    return [sys.executable, "-m", f"{PACKAGE}.batch", *argv, "--json", "--allow-invalid",
            *outputs]


def summary(report):
    """A row's numbers from the batch's JSON report of one sculpture."""
    solid, printed = report.get("solid") or {}, report.get("print") or {}
    errors = [f for f in printed.get("findings", []) if f.get("severity") == "error"]
    timings = report.get("timings", {})
    return {"printable": bool(solid.get("valid")) and not errors,
            "borders": report.get("borders"), "sides": report.get("sides"),
            "euler": report.get("euler"), "genus": report.get("genus"),
            "volume_mm3": (solid.get("mm") or {}).get("volume"),
            "support_mm2": printed.get("support_area_mm2"),
            "min_gap_mm": printed.get("min_gap_mm"), "min_bore_mm": printed.get("min_bore_mm"),
            "model_s": timings.get("model"), "build_s": timings.get("build"),
            "problems": solid.get("problems", []) + [f["message"] for f in errors]}


def error_line(log_text, status):
    lines = [line for line in log_text.splitlines() if line.startswith("error: ")]
    if lines:
        return lines[-1][len("error: "):]
    return f"killed by {signal.Signals(-status).name}" if status < 0 else \
        f"the batch ended with exit status {status} and no report"


def build_variant(variant, out, png):
    """Build one variant with the batch into ``out``/its name; its row. Run
    again after it is done, it reads the row back (a task Dask retries)."""
    final = Path(out) / variant["name"]
    if (final / RESULT).is_file():
        return json.loads((final / RESULT).read_text())
    work = final.with_name(f".{final.name}.{uuid.uuid4().hex[:8]}.tmp")
    work.mkdir(parents=True)
    env = os.environ | {"PYTHONPATH": os.pathsep.join(
        [str(PACKAGE_PARENT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep)
                                 if p])}
    start = time.perf_counter()
    with open(work / "log.txt", "wb") as log:
        run = subprocess.run(batch_command(variant["argv"], work, png), stdout=subprocess.PIPE,
                             stderr=log, stdin=subprocess.DEVNULL, env=env,
                             preexec_fn=_DIE_WITH_PARENT)
    row = {"variant": variant["name"], "label": variant["label"],
           "parameters": variant["parameters"], "argv": variant["argv"],
           "seconds": round(time.perf_counter() - start, 3), "error": None}
    try:
        report = json.loads(run.stdout) if run.returncode in (0, 1) else None
    except ValueError:
        report = None
    if isinstance(report, list):
        row["error"] = f"{len(report)} sculptures: a sweep varies one"
    elif report is None:
        row["error"] = error_line((work / "log.txt").read_text(errors="replace"), run.returncode)
    else:
        (work / "report.json").write_bytes(run.stdout)
        row.update(summary(report))
    (work / RESULT).write_text(json.dumps(row, indent=1))
    try:
        os.rename(work, final)  # the variant is done as one step
    except OSError:  # another run of this variant finished first: keep its row
        shutil.rmtree(work, ignore_errors=True)
        return json.loads((final / RESULT).read_text())
    return row


# ---------------------------------------------------------------- the tables

def ranked(rows, rank):
    """The rows by ``rank`` (METRIC or METRIC:desc; missing values last), or as given."""
    if not rank:
        return rows
    metric, _, way = rank.partition(":")
    have = [r for r in rows if isinstance(r.get(metric), (int, float))]
    have.sort(key=lambda r: r[metric], reverse=way == "desc")
    return have + [r for r in rows if r not in have]


def rank_problem(rank):
    if rank is None:
        return None
    metric, _, way = rank.partition(":")
    if metric not in NUMERIC or way not in ("", "asc", "desc"):
        return f"--rank {rank}: expected one of {', '.join(NUMERIC)}, optionally :desc"
    return None


def write_tables(out, rows):
    """``sweep.json`` and ``sweep.csv`` of the rows, each all or nothing."""
    atomic_write(out / "sweep.json", lambda f: f.write(json.dumps(rows, indent=1).encode()))
    text = io.StringIO()
    table = csv.DictWriter(text, COLUMNS, extrasaction="ignore", lineterminator="\n")
    table.writeheader()
    for row in rows:
        table.writerow({**row, "parameters": json.dumps(row["parameters"])})
    atomic_write(out / "sweep.csv", lambda f: f.write(text.getvalue().encode()))


class Progress:
    """One line on stderr per finished variant: done, failed, running, ETA."""

    def __init__(self, total, earlier):
        self.total, self.earlier, self.done, self.failed = total, earlier, 0, 0
        self.start = time.perf_counter()
        print(f"sweep: {total} variants, {earlier} done earlier", file=sys.stderr, flush=True)

    def __call__(self, row):
        self.done += 1
        self.failed += row.get("error") is not None
        left = self.total - self.earlier - self.done
        elapsed = time.perf_counter() - self.start
        eta = elapsed / self.done * left
        print(f"sweep: [{self.earlier + self.done}/{self.total}] {self.failed} failed, "
              f"ETA {int(eta // 60)}m{int(eta % 60):02d}s  {row['label']}"
              f"{': ' + row['error'] if row.get('error') else ''}", file=sys.stderr, flush=True)


# ------------------------------------------------------------------ the sweep

@contextlib.contextmanager
def client_for(args):
    """A Dask client of the scheduler ``--scheduler`` names, or of a local
    cluster started here and closed, workers and all, when the sweep ends."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise BadInput("a sweep needs Dask: pip install dask distributed (pinned in "
                       "requirements-dev.txt)") from None
    if args.scheduler:
        with Client(args.scheduler) as client:
            yield client
        return
    # logging.CRITICAL: a worker killed, or one still beating as the cluster
    # closes, is not news (a variant it took is run again, or a row says why)
    with LocalCluster(n_workers=args.workers or os.cpu_count() or 1, threads_per_worker=1,
                      processes=True, dashboard_address=None, silence_logs=50) as cluster, \
            Client(cluster) as client:
        yield client


#: seconds between looks at the running variants
POLL = 0.1


@contextlib.contextmanager
def interrupt_flag():
    """An event that SIGINT (Ctrl-C) sets while the sweep waits for its variants."""
    flag = threading.Event()
    previous = signal.signal(signal.SIGINT, lambda *_: flag.set())
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)


def run(args):
    """The sweep the parsed ``args`` ask for; the exit status."""
    problem = rank_problem(args.rank)
    if problem:
        raise BadInput(problem)
    if args.workers is not None and args.workers < 1:
        raise BadInput(f"--workers must be 1 or more, got {args.workers}")
    variants = plan(args)
    out = Path(args.out or f"sweep-{Path(args.sculpture).stem}")
    out.mkdir(parents=True, exist_ok=True)
    rows = {v["name"]: json.loads((out / v["name"] / RESULT).read_text())
            for v in variants if (out / v["name"] / RESULT).is_file()}
    todo = [v for v in variants if v["name"] not in rows]
    progress = Progress(len(variants), len(rows))

    def tables():
        write_tables(out, ranked([rows[v["name"]] for v in variants if v["name"] in rows],
                                 args.rank))

    if todo:
        with client_for(args) as client, interrupt_flag() as interrupted:
            remaining = {client.submit(build_variant, v, str(out.resolve()), args.png,
                                       key=f"variant-{v['name']}", pure=False): v for v in todo}
            while remaining:
                if interrupted.is_set():
                    # said here, not inside Dask's waiting (where a KeyboardInterrupt
                    # leaves its event loop printing tracebacks as the cluster closes)
                    client.cancel(list(remaining))
                    raise KeyboardInterrupt
                finished = [f for f in remaining if f.done()]
                if not finished:
                    time.sleep(POLL)
                for future in finished:
                    v = remaining.pop(future)
                    try:
                        row = future.result()
                    except Exception as err:  # the task itself broke (a worker killed too often)
                        row = {"variant": v["name"], "label": v["label"],
                               "parameters": v["parameters"], "argv": v["argv"],
                               "error": f"{type(err).__name__}: {err}"}
                    rows[v["name"]] = row
                    progress(row)
                    tables()
        # the folders of builds whose worker died (each was run again)
        for left in out.glob(".v-*.tmp"):
            shutil.rmtree(left, ignore_errors=True)
    tables()
    if args.png:
        from .contact_sheet import contact_sheet
        contact_sheet(out, ranked([rows[v["name"]] for v in variants], args.rank),
                      out / "contact.png")
    failed = sum(rows[v["name"]].get("error") is not None for v in variants)
    print(f"sweep: {len(variants) - failed} of {len(variants)} variants built "
          f"({sum(bool(rows[v['name']].get('printable')) for v in variants)} printable); "
          f"results in {out}", file=sys.stderr)
    return 1 if failed else 0


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        return run(args)
    except BadInput as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except OSError as err:
        print(f"error: cannot write the results: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("error: interrupted: the variants done are kept; run the sweep again to go on",
              file=sys.stderr)
        return 130
