"""Our pipeline against Blender's Subdivision Surface + Solidify, side by side.

    .venv/bin/python benchmarks/pipeline_vs_blender.py [--levels 1 2 3 4] [--repeat 5]
        [--cluster-repeat 3] [--no-cluster]

For each control mesh (a torus of 1,500 quads, a Möbius band of 800 quads) and level,
it times, in the same run:
  - ours: control mesh → validated, subdivided, thickened solid written into a Blender
    mesh ("build": positions only when the faces are those already there, as a live
    rebuild writes them), and our whole proof on it, as Build runs it before it returns
    (watertightness, shells/genus, volumes, float32, folds, walls, self-intersections);
    then, apart, manifold3d's verdict as Build has the helper process give it after
    (the referee: it blocks nothing, but is timed too);
  - Blender: the same control mesh with a Subdivision Surface modifier (limit surface
    off) and a Solidify modifier, evaluated through the depsgraph: in Complex mode (the
    mode that handles single-sided input) on both, and in Simple mode (fast, but wrong
    on single-sided input) on the orientable torus; and, once per level up to 3, the
    fair peer of a checked build: Complex's result checked as the 3D-Print Toolbox
    checks a mesh (non-manifold edges, self-intersections by a BVH overlap, degenerate
    faces, thickness by a ray cast per face).
Last, the largest gallery piece, the rhombic dodecahedral Dyck cluster of 24 disks
(``examples/dyck_rhombic_dodecahedron.py``, at its gallery levels), built with every
check against Subdivision Surface + Solidify Complex on the same control mesh.
Each run first moves every control vertex (a scale by a factor new to the run), as a
live edit does, so neither side can reuse a result: both keep only what the faces alone
decide (Blender's Subdivision Surface its OpenSubdiv topology, ours the arrays in
``core/memo.py``). The cold columns time the first build of faces new to each side (a
fresh Blender object; our cache emptied). Each figure is the median of --repeat runs,
the sides taking turns run by run.
Peak memory is measured per case in a fresh subprocess (peak RSS during the build minus
RSS just before it; manifold3d runs in the helper process, not counted: Blender's own
process is what the artist's machine must hold). The core count and load average at the start are recorded: the
machine may be shared, and the ratios, measured in one run, see the same load on both
sides. Results are printed and written to pipeline_vs_blender.md beside this script.
"""

import argparse
import json
import platform
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from machine import load_text, state  # noqa: E402  (beside this script)

#: of the torus and the band; the cluster sets its own
CASE_THICKNESS = THICKNESS = 0.05
#: the Toolbox-style checks (a ray cast per face, in Python) run up to this level
TOOLBOX_LEVELS = 3


def control_mesh(case):
    from tests.core import surfaces
    if case == "torus":
        return surfaces.torus(50, 30).mesh            # 1,500 quads
    return surfaces.twisted_ring(1, around=200, across=4).mesh   # 800 quads


def rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() / 2 ** 20


def peak_mb():
    """This process's peak RSS (VmHWM; unlike ru_maxrss it starts afresh at exec,
    so a subprocess does not inherit this run's peak)."""
    with open("/proc/self/status") as f:
        line = next(x for x in f if x.startswith("VmHWM:"))
    return int(line.split()[1]) / 1024


def scale(run):
    """The control vertices' scale in run number ``run``."""
    return 1.0 + 1e-3 * run


class Ours:
    def __init__(self, case, mesh=None, check=True):
        from blender_manifold_addon.core import memo, pipeline, referee
        self.pipeline, self.referee, self.runs = pipeline, referee, 0
        self.mesh = control_mesh(case) if mesh is None else mesh
        self.plan = memo.Recent(2)  # this case's build plan, as a sculpture keeps one
        self.data = None  # the Blender mesh the result goes into
        self.check = check  # with every print check, or the build alone

    def write(self, solid, cold):
        """The solid into Blender, as ``sculpture`` writes a result."""
        import bpy
        from blender_manifold_addon.bl import mesh as blender_mesh
        if not cold and self.data is not None and blender_mesh.same_faces(self.data, solid):
            blender_mesh.write_positions(self.data, solid)
            return
        if self.data is not None:
            bpy.data.meshes.remove(self.data)
        self.data = blender_mesh.write_polymesh(solid, "ours")

    def run(self, levels, check=None, cold=False):
        from blender_manifold_addon.core.mesh import PolyMesh
        check = self.check if check is None else check
        self.runs += 1
        mesh = PolyMesh(self.mesh.vertices * scale(self.runs), self.mesh.corner_verts,
                        self.mesh.face_offsets)
        if cold:
            self.plan.clear()
        # as Build: our proof here, manifold3d's verdict asked after, of the helper
        result = self.pipeline.build(mesh, levels, THICKNESS, check=check, plan=self.plan,
                                     referee=None)
        start = time.perf_counter()
        self.write(result.solid.mesh, cold)
        t = result.timings
        out = {"build": t["validate"] + t["subdivide"] + t["thicken"]
               + time.perf_counter() - start,
               "check": t.get("check", 0.0) + t.get("check_slow", 0.0),
               "referee": 0.0, "faces": result.solid.mesh.n_faces,
               "valid": None if result.report is None else result.report.valid}
        if result.question is not None:
            start = time.perf_counter()
            status = result.question.answer(self.referee.ask)
            out["referee"] = time.perf_counter() - start
            out["valid"] = out["valid"] and status == "NoError"
        return out


class Blender:
    #: Solidify's Complex mode (handles single-sided input) and Simple mode
    MODES = {"complex": "NON_MANIFOLD", "simple": "EXTRUDE"}

    def __init__(self, case, mode="complex", mesh=None):
        import bpy
        from blender_manifold_addon.core.topology import orientation_flips
        from blender_manifold_addon.core.validate import validate
        mesh = control_mesh(case) if mesh is None else mesh
        he, _ = validate(mesh)
        self.mesh = mesh.flipped(orientation_flips(he))  # as an artist's mesh would be
        self.case, self.bpy, self.runs, self.obj = case, bpy, 0, None
        self.mode = self.MODES[mode]

    def new_object(self):
        """A fresh object with the modifiers: nothing of it evaluated yet."""
        bpy = self.bpy
        if self.obj is not None:
            data = self.obj.data
            bpy.data.objects.remove(self.obj)
            bpy.data.meshes.remove(data)
        data = bpy.data.meshes.new(self.case)
        data.from_pydata(self.mesh.vertices.tolist(), [], self.mesh.faces())
        self.obj = bpy.data.objects.new(self.case, data)
        bpy.context.scene.collection.objects.link(self.obj)
        self.sub = self.obj.modifiers.new("subdivision", "SUBSURF")
        self.sub.use_limit_surface = False
        solid = self.obj.modifiers.new("solidify", "SOLIDIFY")
        solid.solidify_mode = self.mode
        solid.thickness = THICKNESS
        solid.offset = 0.0
        solid.use_even_offset = True

    def run(self, levels, check=False, cold=False):
        if cold or self.obj is None:
            self.new_object()
        self.runs += 1
        data = self.obj.data
        data.vertices.foreach_set("co", (self.mesh.vertices * scale(self.runs)).ravel())
        data.update()
        self.sub.levels = levels
        self.obj.update_tag()
        start = time.perf_counter()
        depsgraph = self.bpy.context.evaluated_depsgraph_get()
        evaluated = self.obj.evaluated_get(depsgraph)
        faces = len(evaluated.data.polygons)
        out = {"build": time.perf_counter() - start, "check": 0.0, "referee": 0.0,
               "faces": faces, "valid": None}
        if check:
            out["valid"] = manifold_accepts(evaluated.data)
        return out

    def toolbox_checked(self, levels):
        """Seconds to evaluate Complex's result and check it as the 3D-Print
        Toolbox does, and what the checks found."""
        start = time.perf_counter()
        self.run(levels)
        evaluated = self.obj.evaluated_get(self.bpy.context.evaluated_depsgraph_get())
        found = toolbox_checks(evaluated.data, THICKNESS)
        return time.perf_counter() - start, found


def toolbox_checks(mesh, thickness):
    """The 3D-Print Toolbox's checks, with Blender's own bmesh and BVH tree
    (written here from its documented behaviour): edges not manifold, pairs
    of faces that intersect, faces of no area, and faces whose wall, by a ray
    cast inwards from the centre, is thinner than ``thickness``."""
    import bmesh
    from mathutils.bvhtree import BVHTree
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bm.faces.ensure_lookup_table()
    non_manifold = sum(1 for e in bm.edges if not e.is_manifold)
    tree = BVHTree.FromBMesh(bm)
    intersections = len(tree.overlap(tree))
    degenerate = sum(1 for f in bm.faces if f.calc_area() <= 1e-12)
    thin, start = 0, 1e-3 * thickness  # off the face, so the ray does not hit it
    for f in bm.faces:
        inward = -f.normal
        hit = tree.ray_cast(f.calc_center_median() + inward * start, inward,
                            0.99 * thickness - start)
        if hit[0] is not None and hit[2] != f.index:
            thin += 1
    bm.free()
    return {"non_manifold": non_manifold, "intersections": intersections,
            "degenerate": degenerate, "thin": thin}


def manifold_accepts(mesh):
    """Does manifold3d take Blender's result as a closed solid?"""
    import manifold3d
    import numpy as np
    mesh.calc_loop_triangles()
    tris = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tris)
    pos = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", pos)
    solid = manifold3d.Manifold(manifold3d.Mesh(vert_properties=pos.reshape(-1, 3),
                                                tri_verts=tris.reshape(-1, 3).astype(np.uint32)))
    return solid.status().name == "NoError"


def one(tool, case, levels):
    """Memory of one build in this (fresh) process: peak RSS growth in MB.
    ``ours`` builds without the print checks, ``ours+checks`` with them."""
    import bpy  # noqa: F401 (both sides write into or evaluate in Blender: not counted)
    runner = Blender(case) if tool == "blender" else Ours(case)
    before = rss_mb()
    runner.run(levels, check=tool == "ours+checks")
    print(json.dumps({"peak_mb": peak_mb() - before}))


def memory(tool, case, levels):
    out = subprocess.run([sys.executable, __file__, "--one", tool, case, str(levels)],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["peak_mb"]


def median_runs(runners, levels, repeat, cold=False):
    """Each runner's medians over ``repeat`` runs, the runners taking turns: a
    change in the host's speed (it moved 2× within minutes on 2026-12-24)
    then falls on every side alike, where back-to-back blocks of runs let it
    fall on one."""
    runs = [[] for _ in runners]
    for _ in range(repeat):
        for runner, mine in zip(runners, runs):
            mine.append(runner.run(levels, cold=cold))
    return [{k: statistics.median(r[k] for r in mine) for k in ("build", "check", "referee")} | {
        "faces": mine[0]["faces"], "valid": mine[0]["valid"]} for mine in runs]


def cluster_mesh():
    """The control mesh of the 24-disk Dyck cluster, as its sculpture gathers it."""
    import bpy
    import blender_manifold_addon as addon
    addon.register()
    from blender_manifold_addon import examples
    from blender_manifold_addon.model import sculpture
    from blender_manifold_addon.services import build
    bpy.ops.wm.read_homefile(use_empty=True)
    example = examples.module("dyck_rhombic_dodecahedron")
    coll = example.build()
    mesh = build.gather(coll, bpy.context.evaluated_depsgraph_get()).mesh
    return example, mesh, sculpture.settings(coll)


def cluster_row(repeat):
    """Ours with every check against Blender's Complex mode on the cluster, at its
    gallery levels; warm (the faces built once before) and cold (faces new to each
    side, after one such build of each)."""
    global THICKNESS
    example, mesh, s = cluster_mesh()
    THICKNESS = s.thickness_mm / s.mm_per_unit
    ours, blender = Ours("cluster", mesh), Blender("cluster", "complex", mesh)
    levels = example.LEVELS
    # one build of each first, as the torus and band rows have had: the process's
    # own first costs (imports, its heap's first growth) are on neither side
    ours.run(levels, cold=True), blender.run(levels, cold=True)
    oc, bc = median_runs((ours, blender), levels, repeat, cold=True)
    o, b = median_runs((ours, blender), levels, repeat)
    return {"levels": levels, "control_faces": mesh.n_faces, "our_faces": o["faces"],
            "blender_faces": b["faces"], "ours_valid": o["valid"],
            "ours_ms": 1e3 * (o["build"] + o["check"]), "ours_build_ms": 1e3 * o["build"],
            "blender_ms": 1e3 * b["build"], "ratio": (o["build"] + o["check"]) / b["build"],
            "ours_cold_ms": 1e3 * (oc["build"] + oc["check"]),
            "referee_cold_ms": 1e3 * oc["referee"],
            "blender_cold_ms": 1e3 * bc["build"],
            "ratio_cold": (oc["build"] + oc["check"]) / bc["build"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--levels", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--cluster-repeat", type=int, default=3)
    ap.add_argument("--no-cluster", action="store_true")
    ap.add_argument("--one", nargs=3, metavar=("TOOL", "CASE", "LEVELS"))
    args = ap.parse_args()
    if args.one:
        one(args.one[0], args.one[1], int(args.one[2]))
        return
    start = state()
    rows = []
    for case in ("torus", "moebius"):
        ours, blender = Ours(case), Blender(case)
        # the build alone against Simple, on the orientable torus only
        alone, simple = (Ours(case, check=False), Blender(case, "simple")) \
            if case == "torus" else (None, None)
        runners = [r for r in (ours, blender, alone, simple) if r is not None]
        for runner in runners:
            runner.run(1)  # warm up imports and caches
        for levels in args.levels:
            repeat = max(1, args.repeat if levels < 4 else args.repeat // 2)
            for runner in runners:  # the faces of this level seen once
                runner.run(levels)
            # each ratio from its own two sides taking turns
            o, b = median_runs((ours, blender), levels, repeat)
            row = {"case": case, "levels": levels, "our_faces": o["faces"],
                   "blender_faces": b["faces"], "ours_build_ms": 1e3 * o["build"],
                   "ours_check_ms": 1e3 * o["check"], "blender_ms": 1e3 * b["build"],
                   "ratio_checked": (o["build"] + o["check"]) / b["build"]}
            if simple is not None:
                a, sm = median_runs((alone, simple), levels, repeat)
                row |= {"alone_ms": 1e3 * a["build"], "simple_ms": 1e3 * sm["build"],
                        "ratio_build_simple": a["build"] / sm["build"]}
            b_valid = blender.run(levels, check=True)["valid"]
            oc, bc = median_runs((ours, blender), levels, repeat, cold=True)
            if levels <= TOOLBOX_LEVELS:
                seconds, found = blender.toolbox_checked(levels)
                row |= {"toolbox_ms": 1e3 * seconds, "toolbox_found": found}
            row |= {"ours_cold_ms": 1e3 * (oc["build"] + oc["check"]),
                    "referee_cold_ms": 1e3 * oc["referee"],
                    "blender_cold_ms": 1e3 * bc["build"],
                    "ratio_cold": (oc["build"] + oc["check"]) / bc["build"],
                    "ours_valid": o["valid"], "blender_manifold_ok": b_valid,
                    "ours_mb": memory("ours", case, levels),
                    "ours_checked_mb": memory("ours+checks", case, levels),
                    "blender_mb": memory("blender", case, levels)}
            rows.append(row)
            print(json.dumps({k: round(v, 2) if isinstance(v, float) else v
                              for k, v in row.items()}), flush=True)
    cluster = None if args.no_cluster else cluster_row(args.cluster_repeat)
    if cluster:
        print(json.dumps({k: round(v, 2) if isinstance(v, float) else v
                          for k, v in cluster.items()}), flush=True)
    write_results(rows, cluster, args, start, state())


def toolbox(row):
    """The Toolbox-style cell: milliseconds and what it found."""
    if "toolbox_ms" not in row:
        return "–"
    found = ", ".join(f"{v} {k.replace('_', ' ')}" for k, v in row["toolbox_found"].items() if v)
    return f"{row['toolbox_ms']:.0f}" + (f" ({found})" if found else "")


def write_results(rows, cluster, args, start, end):
    lines = [
        "# Pipeline vs Blender (Subdivision Surface + Solidify)",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M')} on {platform.machine()}, "
        f"{start['cores']} cores, {platform.python_implementation()} "
        f"{platform.python_version()}, median of {args.repeat} runs (half that at level 4), "
        "the sides taking turns run by run; "
        f"thickness {CASE_THICKNESS} (the cluster: its own, 2 mm at 14 mm per unit).",
        load_text(start, end, "each ratio compares the two sides measured in the same run, "
                              "under the same load"),
        "Rerun: `.venv/bin/python benchmarks/pipeline_vs_blender.py`.",
        "",
        "*build* = validate + subdivide + thicken + the write into a Blender mesh (only the "
        "positions when the faces are those already there); *checks* = our proof, which "
        "decides (watertightness, shells and genus, volumes, float32, folds, walls, "
        "self-intersections), as Build runs it before it returns; *manifold3d* = the "
        "referee's verdict, which Build has the helper process give after it returns "
        "(it blocks nothing; the verdict of the same faces is kept, so only cold builds "
        "ask it). *Complex + Toolbox* = Complex's result checked as the 3D-Print Toolbox "
        "does (non-manifold edges, BVH overlap, degenerate faces, a thickness ray per "
        "face; one run): the fair peer of our checked build. "
        "*Complex* and *Simple* are Blender's Solidify modes after Subdivision Surface; "
        "Simple only on the orientable torus (it is wrong on single-sided input). Each ratio "
        "is measured with its two sides taking turns run by run: ours with every check "
        "against Complex, the *build alone* (no checks run) against Simple. Ratios are "
        "ours / Blender (below 1: we are faster). Every run moves all control vertices "
        "first, as a live edit does; both sides keep only what the faces decide (Blender "
        "its OpenSubdiv topology, ours the build plan, `core/memo.py`, which holds "
        "manifold3d's verdict too: on finite positions it depends on the faces alone). "
        "*Cold*: the first "
        "build of faces new to each side (ours with checks, against Complex). Memory is the "
        "peak RSS growth of one (cold) build in a fresh process, against Complex.",
        "",
        "| case | levels | solid faces (ours / Blender) | ours build ms | ours checks ms "
        "| Complex ms | build+checks / Complex | ours build alone ms | Simple ms "
        "| build alone / Simple | cold: ours ms "
        "| cold: Complex ms | cold ratio | cold: manifold3d ms (helper, after) "
        "| Complex + Toolbox ms | ours MB (build / +checks) | Complex MB "
        "| Complex result accepted by manifold3d |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        simple = (f"{r['alone_ms']:.1f} | {r['simple_ms']:.1f} | {r['ratio_build_simple']:.2f}"
                  if "simple_ms" in r else "– | – | –")
        lines.append(
            f"| {r['case']} | {r['levels']} | {r['our_faces']} / {r['blender_faces']} "
            f"| {r['ours_build_ms']:.1f} | {r['ours_check_ms']:.1f} | {r['blender_ms']:.1f} "
            f"| {r['ratio_checked']:.2f} | {simple} "
            f"| {r['ours_cold_ms']:.1f} | {r['blender_cold_ms']:.1f} | {r['ratio_cold']:.2f} "
            f"| {r['referee_cold_ms']:.0f} "
            f"| {toolbox(r)} "
            f"| {r['ours_mb']:.0f} / {r['ours_checked_mb']:.0f} "
            f"| {r['blender_mb']:.0f} | {'yes' if r['blender_manifold_ok'] else 'no'} |")
    if cluster:
        c = cluster
        lines += [
            "",
            f"The rhombic dodecahedral Dyck cluster (24 disks, {c['control_faces']:,} control "
            f"faces) at its gallery level {c['levels']}, ours with every check (printable: "
            f"{'yes' if c['ours_valid'] else 'no'}) against Subdivision Surface + Solidify "
            f"Complex on the same control mesh; warm: median of {args.cluster_repeat} runs "
            "after one; cold: median of as many builds of faces new to each side, after one "
            "such build of each.",
            "",
            "| solid faces (ours / Blender) | ours ms (build) | Complex ms | ratio "
            "| cold: ours ms | cold: Complex ms | cold ratio | cold: manifold3d ms |",
            "|---|---|---|---|---|---|---|---|",
            f"| {c['our_faces']:,} / {c['blender_faces']:,} | {c['ours_ms']:.0f} "
            f"({c['ours_build_ms']:.0f}) | {c['blender_ms']:.0f} | {c['ratio']:.2f} "
            f"| {c['ours_cold_ms']:.0f} | {c['blender_cold_ms']:.0f} | {c['ratio_cold']:.2f} "
            f"| {c['referee_cold_ms']:.0f} |",
        ]
    (HERE / "pipeline_vs_blender.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
