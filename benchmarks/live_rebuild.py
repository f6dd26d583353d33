"""Live rebuild: a feature parameter change until the printable mesh is back in the
scene, against Blender's own Subdivision Surface + Solidify (Complex) on the same
control mesh after the same kind of change.

    .venv/bin/python benchmarks/live_rebuild.py [--levels 2 3] [--repeat 7]

The sculpture is a ring of funnels, each one's top bridged to the next one's
bottom (a closed two-sided surface of genus 1, a few hundred control faces). A
run changes one funnel's top radius and
  - ours: rebuilds as live rebuild does (``build.build`` with the slow
    checks deferred): evaluate the features, gather them with the anchored
    connector, validate, subdivide, thicken, run the quick print checks and
    write the result mesh and its report into the scene, until then the clock
    runs; then, timed apart, the slow checks (manifold3d, self-intersections)
    that live rebuild runs on a worker thread;
  - Blender: writes the changed control mesh (the gathered mesh after the same
    change) into a mesh object carrying Subdivision Surface (limit surface off)
    and Solidify (Complex mode, the one that handles single-sided input), and
    has the depsgraph evaluate it.
Each figure is the median of --repeat runs. A second pass runs the stages of a
build one by one to show where the time goes. The core count and load average
at the start and end are recorded (the machine may be shared; the ratios see
the same load on both sides). Results are printed and written to
live_rebuild.md beside this script.
"""

import argparse
import concurrent.futures
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import bpy
import numpy as np
from mathutils import Matrix, Vector

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import blender_manifold_addon as addon  # noqa: E402

addon.register()

from blender_manifold_addon.model import features, sculpture  # noqa: E402
from blender_manifold_addon.services import build, connect  # noqa: E402
from blender_manifold_addon.bl.mesh import write_polymesh  # noqa: E402
from blender_manifold_addon.core import referee  # noqa: E402
from blender_manifold_addon.core.checks import finish  # noqa: E402
from blender_manifold_addon.core.intersect import self_intersections  # noqa: E402
from blender_manifold_addon.core.refereeing import manifold_status  # noqa: E402
from blender_manifold_addon.core.slow_checks import patch_block  # noqa: E402
from blender_manifold_addon.core.pipeline import build as core_build  # noqa: E402
from blender_manifold_addon.core.patch_layout import patches  # noqa: E402
from blender_manifold_addon.core.topology import orientation_flips  # noqa: E402
from blender_manifold_addon.core.validate import validate  # noqa: E402
from blender_manifold_addon.generators import KINDS  # noqa: E402
from machine import load_text, state  # noqa: E402  (beside this script)

# this script runs the checks a build leaves itself, timed: not also live rebuild's threads
build.on_deferred.clear()

FUNNELS = 8
RING_RADIUS = 3.0
FUNNEL = {"bottom_radius": 0.6, "top_radius": 0.9, "height": 1.0, "flare": 1.5,
          "segments": 16, "rings": 2}
#: the change a run makes: the first funnel's top radius, back and forth
TOP_RADII = (0.85, 0.95)
STAGES = ("evaluate", "gather", "validate", "subdivide", "thicken", "check", "write")
#: the two largest parts of the check stage, timed on their own
CHECK_PARTS = ("manifold3d", "self_intersections")
#: seconds between the main thread's wake-ups while the slow checks run, as an
#: interface's redraws and timers would wake it
TICK = 0.01
#: where the stall is measured with manifold3d run: as live rebuild runs it, and here
ASKS = {"helper": referee.ask, "here": referee.in_process}


def ring_sculpture():
    coll = sculpture.new("Ring")
    s = sculpture.settings(coll)
    s.thickness_mm, s.mm_per_unit = 2.0, 25.0
    funnels = []
    for k in range(FUNNELS):
        a = 2 * math.pi * k / FUNNELS
        radial, up = Vector((math.cos(a), math.sin(a), 0.0)), Vector((0.0, 0.0, 1.0))
        tangent = up.cross(radial)
        # local z (the funnel's axis) along the ring, centred on the ring's circle
        start = RING_RADIUS * radial - 0.5 * FUNNEL["height"] * tangent
        obj = features.create(KINDS["funnel"], FUNNEL, collection=coll)
        obj.matrix_world = Matrix((
            (up.x, radial.x, tangent.x, start.x), (up.y, radial.y, tangent.y, start.y),
            (up.z, radial.z, tangent.z, start.z), (0.0, 0.0, 0.0, 1.0)))
        funnels.append(obj)
    bpy.context.view_layer.update()
    for k, obj in enumerate(funnels):
        connect.add_band(coll, obj, "top", funnels[(k + 1) % FUNNELS], "bottom")
    return coll, funnels[0]


class Ours:
    def __init__(self, coll, changed):
        self.coll, self.changed, self.turn = coll, changed, 0

    def change(self):
        self.turn += 1
        features.set_params(self.changed, {"top_radius": TOP_RADII[self.turn % 2]})

    def run(self):
        """(seconds until the result and its quick checks are in the scene, seconds of
        the slow checks after, the checked report)."""
        self.change()
        start = time.perf_counter()
        outcome = build.build(self.coll, levels=sculpture.settings(self.coll).live_levels,
                                  defer_checks=True)
        live = time.perf_counter() - start
        verdict = outcome.deferred.pending.run()
        status = outcome.deferred.question.answer()
        slow = time.perf_counter() - start - live
        build.finish_checks(self.coll, outcome, verdict, status)
        return live, slow, outcome.report

    def stall(self, ask):
        """For faces new to the plan (emptied first): (seconds of the build on the
        main thread, the worst lateness of a ``TICK`` on the main thread while the
        slow checks run on a worker thread, manifold3d's status given by ``ask``)."""
        build.plan_of(self.coll).clear()
        self.change()
        start = time.perf_counter()
        outcome = build.build(self.coll, levels=sculpture.settings(self.coll).live_levels,
                                  defer_checks=True)
        built = time.perf_counter() - start
        late = 0.0
        # as live rebuild runs them: our slow checks on one thread, manifold3d's
        # question on another
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            verdict = pool.submit(outcome.deferred.pending.run)
            status = pool.submit(outcome.deferred.question.answer, ask)
            while not (verdict.done() and status.done()):
                tick = time.perf_counter()
                time.sleep(TICK)
                late = max(late, time.perf_counter() - tick - TICK)
        build.finish_checks(self.coll, outcome, verdict.result(), status.result())
        return built, late

    def stages(self):
        """The steps of ``build.build``, one by one (seconds per stage)."""
        s = sculpture.settings(self.coll)
        self.change()
        clock = [time.perf_counter()]

        def lap():
            clock.append(time.perf_counter())
            return clock[-1] - clock[-2]

        depsgraph = bpy.context.evaluated_depsgraph_get()
        out = {"evaluate": lap()}
        assembly = build.gather(self.coll, depsgraph)
        out["gather"] = lap()
        result = core_build(assembly.mesh, s.levels, s.thickness_mm / s.mm_per_unit,
                            even=s.even, keep_corners=s.keep_corners,
                            plan=build.plan_of(self.coll), defer_checks=True)
        lap()
        out.update({k: result.timings[k] for k in ("validate", "subdivide", "thicken", "check")})
        mesh = write_polymesh(result.solid.mesh, "stage timing")
        out["write"] = lap()
        bpy.data.meshes.remove(mesh)
        solid = result.solid.mesh
        triangles = result.pending.triangles
        lap()
        manifold_status(solid.vertices, triangles)
        out["manifold3d"] = lap()
        # as the build runs it: patches certified free of crossings skipped
        groups = patches(result.solid, result.surface.he, result.surface.sides,
                         patch_block(result.surface, s.levels))
        self_intersections(solid.vertices, triangles, patches=groups)
        out["self_intersections"] = lap()
        finish(result.report, result.pending.run())  # as the worker would, untimed
        return out


class Blender:
    """Subdivision Surface + Solidify (Complex) on the gathered control mesh."""

    def __init__(self, coll, ours):
        positions = []
        for _ in TOP_RADII:
            ours.change()
            assembly = build.gather(coll, bpy.context.evaluated_depsgraph_get())
            positions.append(assembly.mesh.vertices.astype(np.float32).ravel())
        he, _ = validate(assembly.mesh)
        control = assembly.mesh.flipped(orientation_flips(he))  # as an artist's mesh would be
        self.positions, self.turn = positions, 0
        self.faces = control.n_faces
        data = bpy.data.meshes.new("peer")
        data.from_pydata(control.vertices.tolist(), [], control.faces())
        self.obj = bpy.data.objects.new("peer", data)
        bpy.context.scene.collection.objects.link(self.obj)
        self.sub = self.obj.modifiers.new("subdivision", "SUBSURF")
        self.sub.use_limit_surface = False
        solid = self.obj.modifiers.new("solidify", "SOLIDIFY")
        solid.solidify_mode = "NON_MANIFOLD"
        s = sculpture.settings(coll)
        solid.thickness = s.thickness_mm / s.mm_per_unit
        solid.offset = 0.0
        solid.use_even_offset = True

    def set_levels(self, levels):
        self.sub.levels = levels
        self.run()

    def run(self):
        self.turn += 1
        start = time.perf_counter()
        self.obj.data.vertices.foreach_set("co", self.positions[self.turn % 2])
        self.obj.data.update()
        depsgraph = bpy.context.evaluated_depsgraph_get()
        faces = len(self.obj.evaluated_get(depsgraph).data.polygons)
        return time.perf_counter() - start, faces


def median(values):
    return statistics.median(values)


def measure(levels, repeat, ours, blender, coll):
    s = sculpture.settings(coll)
    s.levels = s.live_levels = levels
    blender.set_levels(levels)
    ours.run()  # warm up at this level
    # interleaved, so a change in the machine's load falls on both sides
    ours_runs, blender_runs = [], []
    for _ in range(repeat):
        ours_runs.append(ours.run())
        blender_runs.append(blender.run())
    stage_runs = [ours.stages() for _ in range(repeat)]
    stalls = {name: [ours.stall(ask) for _ in range(repeat)] for name, ask in ASKS.items()}
    report = ours_runs[-1][2]
    row = {"levels": levels, "control_faces": report.faces,
           "our_faces": report.solid.faces, "blender_faces": blender_runs[-1][1],
           "valid": report.solid.valid,
           "ours_ms": 1e3 * median(t for t, _, _ in ours_runs),
           "full_ms": 1e3 * median(t + slow for t, slow, _ in ours_runs),
           "blender_ms": 1e3 * median(t for t, _ in blender_runs)}
    row |= {f"{k}_ms": 1e3 * median(r[k] for r in stage_runs) for k in STAGES + CHECK_PARTS}
    row["cold_build_ms"] = 1e3 * median(b for b, _ in stalls["helper"])
    row |= {f"late_{name}_ms": 1e3 * median(late for _, late in runs)
            for name, runs in stalls.items()}
    row["ratio"] = row["ours_ms"] / row["blender_ms"]
    row["ratio_full"] = row["full_ms"] / row["blender_ms"]
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--levels", type=int, nargs="+", default=[2, 3])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    start = state()
    bpy.ops.wm.read_homefile(use_empty=True)
    coll, changed = ring_sculpture()
    ours = Ours(coll, changed)
    blender = Blender(coll, ours)
    rows = []
    for levels in args.levels:
        row = measure(levels, args.repeat, ours, blender, coll)
        rows.append(row)
        print(" ".join(f"{k}={v:.1f}" if isinstance(v, float) else f"{k}={v}"
                       for k, v in row.items()), flush=True)
    write_results(rows, args, start, state())


def write_results(rows, args, start, end):
    lines = [
        "# Live rebuild: a parameter change until the printable mesh is back",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M')} on {platform.machine()}, "
        f"{start['cores']} cores, {platform.python_implementation()} "
        f"{platform.python_version()}, bpy {bpy.app.version_string}, median of "
        f"{args.repeat} runs.",
        load_text(start, end, "each ratio compares the two sides measured in the same run, "
                              "interleaved, under the same load"),
        "Rerun: `.venv/bin/python benchmarks/live_rebuild.py`.",
        "",
        f"A ring of {FUNNELS} funnels ({FUNNEL['segments']} × {FUNNEL['rings']} quads each), "
        "each one's top bridged to the next one's bottom; a run changes one funnel's top "
        "radius. *ours* = `features.set_params` then what live rebuild runs "
        "(`build.build` with the slow checks deferred), until the new result mesh and "
        "its quick checks (watertightness proof, shells, volume, folds, walls) are in the "
        "scene; *full* adds the slow checks (manifold3d, self-intersections), which live "
        "rebuild runs on a worker thread while the artist goes on (manifold3d's verdict "
        "depends on the faces alone while the positions are finite, so the build plan "
        "keeps it: a change that moves vertices only, as here, does not ask it again; "
        "`refereeing.manifold_status`); *Blender* = the same "
        "change written into the control mesh, then Subdivision Surface (limit surface "
        "off) + Solidify (Complex) evaluated. Ratios are ours / Blender (below 1: we are "
        "faster).",
        "",
        "| levels | control faces | solid faces (ours / Blender) | printable | ours ms "
        "| full ms | Blender ms | ratio | ratio full |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['levels']} | {r['control_faces']} | {r['our_faces']} / {r['blender_faces']} "
            f"| {'yes' if r['valid'] else 'no'} | {r['ours_ms']:.1f} | {r['full_ms']:.1f} "
            f"| {r['blender_ms']:.1f} | {r['ratio']:.2f} | {r['ratio_full']:.2f} |")
    lines += [
        "",
        "Where our time goes (ms, medians of the stages run one by one: *evaluate* = "
        "the depsgraph re-evaluating the changed feature's Geometry Nodes, *gather* = "
        "reading the features and the connector into one control mesh, *check* = the quick "
        "checks, *write* = the result mesh into Blender (a new mesh here; a live rebuild "
        "of the same faces writes positions only), and the slow checks' two parts on their "
        "own, manifold3d as it runs on new faces):",
        "",
        "| levels | " + " | ".join(STAGES + CHECK_PARTS).replace("_", "-") + " |",
        "|---|" + "---|" * len(STAGES + CHECK_PARTS),
    ]
    for r in rows:
        lines.append(f"| {r['levels']} | " + " | ".join(f"{r[f'{k}_ms']:.1f}"
                                                         for k in STAGES + CHECK_PARTS) + " |")
    lines += [
        "",
        "What stops the interface after a change of faces (ms, medians; the build plan "
        "emptied first, so manifold3d runs): *build* = the live rebuild on the main thread "
        "until the result and its quick checks are in the scene; then, while the slow "
        f"checks run on the worker thread, the worst lateness of a {1e3 * TICK:.0f} ms "
        "timer on the main thread (an interface's redraws and timers wait as long), with "
        "manifold3d run in the helper process as live rebuild runs it (`core.referee`), and "
        "for contrast in this process, where it holds the GIL throughout; *Blender* stops "
        "the interface for its whole evaluation, on every change (the table's first):",
        "",
        "| levels | build | worst lateness, helper | worst lateness, manifold3d here "
        "| Blender |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['levels']} | {r['cold_build_ms']:.1f} | {r['late_helper_ms']:.1f} "
                     f"| {r['late_here_ms']:.1f} | {r['blender_ms']:.1f} |")
    (HERE / "live_rebuild.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
