"""The two-sided → single-sided moves and the topology explorer on plain data
(assembly.moves, assembly.explore; no bpy): their predicted topology against
an independent count, over generated sculptures of Dyck disks and tubes.

The count: tubes are annuli glued along two circles, so χ is the disks'
sum and each tube closes two borders. A tube leaving the upper side of one
disk (an ``_up`` stub, side +1) and entering another's lower side (side −1)
turns the surface over: with each disk given an orientation n = ±1, a tube
from side σ₁ of disk i to side σ₂ of disk j asks n_j = n_i σ₁σ₂. A piece is
two-sided exactly when every tube's ask can be met (Fig. 20a, 20b; section
8: an odd ring is single-sided).
"""

import math
import random

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.assembly import explore, moves, preview
from blender_manifold_addon.assembly.connection import (BAND, TUBE, Connection, End, Piece,
                                                        band_options, tube_options)
from blender_manifold_addon.assembly.moebius_hang import matching_slots
from blender_manifold_addon.assembly.rewire import Edit, bare, connected, feature_from_kind
from blender_manifold_addon.core.mesh import HalfEdges
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.examples.dyck_ring_parts import disk_frame, disk_shape
from blender_manifold_addon.generators import KINDS

DISK4_PORTS = ("stub_1_up", "stub_2_down", "stub_3_down", "stub_4_up")


def disks4(count):
    """``count`` 4-stub Dyck disks lying flat in a row (stubs up along +z)."""
    out = []
    for k in range(count):
        m = np.eye(4)
        m[0, 3] = 4.0 * k
        out.append(feature_from_kind(k + 1, f"Disk {k + 1}", "dyck_disk4", {}, m))
    return out


def tube(cid, a, pa, b, pb):
    return Connection(cid, TUBE, End(a, pa), End(b, pb), tube_options(row_length=1.5))


def expected(scene):
    """(components, b, s, χ, genus) from the count in the module's docstring."""
    disks = [f.uid for f in scene.features]
    kind = {f.uid: KINDS[f.kind].topology for f in scene.features}
    parent = {u: u for u in disks}
    orient = {u: 1 for u in disks}  # orientation relative to the root

    def root(u):
        while parent[u] != u:
            u = parent[u]
        return u

    def sign(u):
        s = 1
        while parent[u] != u:
            s *= orient[u]
            u = parent[u]
        return s

    single = set()
    for c in scene.connections:
        ask = moves.side(c.a.port) * moves.side(c.b.port)
        ra, rb = root(c.a.uid), root(c.b.uid)
        if ra == rb:
            if sign(c.a.uid) * ask != sign(c.b.uid):
                single.add(ra)
        else:
            parent[rb], orient[rb] = ra, sign(c.a.uid) * ask * sign(c.b.uid)
            if rb in single:
                single.add(ra)
    roots = {root(u) for u in disks}
    single = {root(u) for u in single}
    tubes_of = {r: sum(1 for c in scene.connections if root(c.a.uid) == r) for r in roots}
    total = {"components": len(roots), "borders": 0, "euler": 0, "genus": 0,
             "sides": 1 if single else 2}
    for r in roots:
        members = [u for u in disks if root(u) == r]
        b = sum(kind[u]["borders"] for u in members) - 2 * tubes_of[r]
        chi = sum(kind[u]["euler"] for u in members)
        s = 1 if r in single else 2
        total["borders"] += b
        total["euler"] += chi
        total["genus"] += (2 - chi - b) // s
    return total


FIGURES = ("components", "borders", "euler", "genus", "sides")


def figures(shape):
    return {k: getattr(shape, k) for k in FIGURES}


def classified(scene):
    """The figures of the scene's combined control mesh, classified by the core
    itself (not through the preview)."""
    summary = classify(HalfEdges.build(scene.combined().mesh)).summary()
    return {k: summary[k] for k in FIGURES}


def assert_built_as_predicted(scene, edit):
    """The move's predicted before/after are the control meshes' topology, and
    the sculpture after it thickens (level 1) to one valid shell of genus 1 − χ."""
    change = moves.predict(scene, edit)
    after = scene.edited(edit)
    assert figures(change.before) == classified(scene)
    assert figures(change.after) == classified(after)
    solid = build(after.combined().mesh, levels=1, thickness=0.02).as_dict()["solid"]
    assert [len(s["genus"]) for s in solid["shells"]] == [1], solid["shells"]
    assert solid["genus"] == 1 - change.after.euler
    assert change.after.solid == (1, 1 - change.after.euler)
    assert solid["valid"], solid["problems"]
    return change, after


@st.composite
def disk_sculptures(draw, most=3, tubes=6):
    """1 to ``most`` flat 4-stub disks, some of their stubs paired by (at most
    ``tubes``) tubes."""
    count = draw(st.integers(1, most))
    ports = [(k + 1, p) for k in range(count) for p in DISK4_PORTS]
    order = draw(st.permutations(ports))
    pairs = draw(st.integers(1, min(tubes, len(ports) // 2)))
    conns = [tube(i + 1, *order[2 * i], *order[2 * i + 1]) for i in range(pairs)]
    return connected(bare(disks4(count)), conns)


@settings(max_examples=12, deadline=None)
@given(disk_sculptures())
def test_the_control_mesh_has_the_counted_topology(scene):
    assert figures(preview.shape(scene.combined().mesh)) == expected(scene)


@settings(max_examples=6, deadline=None)
@given(disk_sculptures(most=2, tubes=3))
def test_every_variant_of_the_explorer_has_the_topology_it_is_listed_with(scene):
    found, groups = explore.explore(scene)
    assert found[0].changed == [] and sum(len(v) for v in groups.values()) == len(found)
    made = {}
    for v in found:
        after = scene.edited(explore.edit_of(scene, v, made))
        assert figures(v.shape) == expected(after) == figures(preview.shape(
            after.combined().mesh))
        assert v.key() in groups and v.number in groups[v.key()]
    # the same variants, whatever order the connections are listed in
    shuffled = scene.edited(explore.edit_of(scene, found[0]))
    random.Random(len(found)).shuffle(shuffled.connections)
    _, again = explore.explore(shuffled)
    assert sorted(map(len, again.values())) == sorted(map(len, groups.values()))
    assert set(again) == set(groups)


@settings(max_examples=10, deadline=None)
@given(disk_sculptures(), st.data())
def test_flip_end_predicts_the_topology_it_makes(scene, data):
    ends = [(c.id, w) for c in scene.connections for w in "ab"]
    cid, which = data.draw(st.sampled_from(ends))
    end = getattr(scene.connection(cid), which)
    target = data.draw(st.sampled_from(moves.other_side(scene, end)))
    try:
        edit = moves.flip_end(scene, cid, which, target)
    except moves.MoveError as err:
        assert "already has its other end" in str(err)
        return
    change = moves.predict(scene, edit)
    after = scene.edited(edit)
    assert figures(change.before) == expected(scene)
    assert figures(change.after) == expected(after)
    moved = after.connection(cid)
    assert getattr(moved, which) == End(end.uid, target)
    # and the thickened solid has the shells and genus foreseen (a tube may pass through
    # a sheet here, which the print checks would refuse: that is no matter of topology)
    solid = build(after.combined().mesh, levels=1, thickness=0.02,
                  intersections=False).as_dict()["solid"]
    assert (sum(len(s["genus"]) for s in solid["shells"]),
            sum(sum(s["genus"]) for s in solid["shells"])) == change.after.solid


def ring(count, gap=0, radius=2.35):
    """``count`` Dyck disks on the circle (of ``radius``) of a ring of
    ``count + gap``, each one's up stub joined by a tube to the next one's
    down stub."""
    places = count + gap
    feats = [feature_from_kind(k + 1, f"Disk {k + 1}", "dyck_disk", disk_shape(1.0), disk_frame(
        (radius * math.cos(a), radius * math.sin(a), 0.0), (-math.sin(a), math.cos(a), 0.0)))
        for k, a in enumerate(2 * math.pi * i / places for i in range(count))]
    return connected(bare(feats), [tube(k + 1, k + 1, "stub_1_up", (k + 1) % count + 1,
                                        "stub_2_down") for k in range(count)])


@pytest.mark.parametrize("count", [3, 4])
def test_a_dyck_disk_into_a_ring_turns_it_over_once_more(count):
    scene = ring(count, gap=1)
    before = preview.shape(scene.combined().mesh)
    assert (before.sides, before.borders, before.euler) == (1 if count % 2 else 2, count, -count)
    for c in scene.connections:
        edit = moves.insert_dyck_disk(scene, c.id)
        after = scene.edited(edit)
        change = moves.predict(scene, edit)
        assert figures(change.after) == expected(after) == {
            "components": 1, "borders": count + 1, "euler": -count - 1,
            "sides": 1 if (count + 1) % 2 else 2,
            "genus": 2 if (count + 1) % 2 else 1}
        disk = after.features[-1]
        assert disk.kind == "dyck_disk" and len(after.connections) == count + 1
        # the new disk sits on the tube, its down stub towards the tube's first end
        first, second = after.connection(c.id), after.connections[-1]
        assert first.b == End(disk.uid, "stub_2_down") and second.a == End(disk.uid, "stub_1_up")


@st.composite
def rings_with_room(draw):
    """Rings of 2 to 5 disks, up to 2 places empty, the circle wide enough that
    a disk more fits between any two neighbours (about 3.5 apart)."""
    count, gap = draw(st.integers(2, 5)), draw(st.integers(0, 2))
    return ring(count, gap, radius=max(2.35, 1.75 / math.sin(math.pi / (count + gap))))


@settings(max_examples=15, deadline=None)
@given(rings_with_room(), st.data())
def test_insert_dyck_disk_predicts_the_topology_it_builds(scene, data):
    cid = data.draw(st.sampled_from([c.id for c in scene.connections]), label="link")
    scale = data.draw(st.floats(0.6, 1.2), label="disk scale")
    edit = moves.insert_dyck_disk(scene, cid, scale=scale)
    change, after = assert_built_as_predicted(scene, edit)
    assert figures(change.after) == expected(after)
    # one disk more in the loop: one border more, χ one less, the sides turn over
    count = len(scene.features)
    assert (change.after.borders, change.after.euler) == (count + 1, -count - 1)
    assert change.after.sides == (1 if (count + 1) % 2 else 2)
    assert after.features[-1].params["disk_radius"] == pytest.approx(
        scene.features[0].params["disk_radius"] * scale)


def rim_on_a_funnel(segments=16, radius=1.4, height=3.0, width=0.3):
    """A funnel and a rim ``height`` above it joined by a wall of free rings:
    b = 2, s = 2, χ = 0."""
    funnel = feature_from_kind(1, "Foot", "funnel", {"segments": segments}, np.eye(4))
    m = np.eye(4)
    m[2, 3] = height
    rim = feature_from_kind(2, "Rim", "rim", {"segments": segments, "radius": radius,
                                              "width": width}, m)
    low = funnel.port_end("top").loop
    high = rim.port_end("edge_a").loop
    high_slots = matching_slots(low, high)
    rings = [low + t * (high[high_slots] - low) for t in (0.25, 0.5, 0.75)]
    n = len(low)
    points = np.vstack([low, *rings, high[high_slots]])
    faces = [[r * n + j, r * n + (j + 1) % n, (r + 1) * n + (j + 1) % n, (r + 1) * n + j]
             for r in range(4) for j in range(n)]
    uid = np.r_[np.full(n, 1), np.zeros(3 * n, np.int64), np.full(n, 2)]
    port = np.r_[np.full(n, funnel.port_number("top")), np.zeros(3 * n, np.int64),
                 np.full(n, rim.port_number("edge_a"))]
    slots = np.r_[np.arange(n), np.zeros(3 * n), high_slots]
    scene = bare([funnel, rim])
    return scene.edited(Edit("wall", pieces=[(Piece(points, uid, port, slots / n, faces), 0)],
                             connections=[]))


@pytest.mark.parametrize("rows_back", [0, 1, 2])
def test_a_moebius_rim_for_a_rim_makes_it_single_sided_and_takes_one_from_chi(rows_back):
    scene = rim_on_a_funnel()
    before = preview.shape(scene.combined().mesh)
    assert (before.borders, before.sides, before.euler, before.genus) == (2, 2, 0, 0)
    edit = moves.swap_rim(scene, 2, moves.RimShape(rows_back=rows_back, rows=3))
    change = moves.predict(scene, edit)
    a = change.after
    assert (a.components, a.borders, a.sides, a.euler, a.genus) == (1, 2, 1, -1, 1)
    assert change.words()[0] == "makes the surface single-sided"
    after = scene.edited(edit)
    assert [f.kind for f in after.features] == ["funnel", "moebius_rim"]
    # the rows taken back were taken: fewer wall faces, the same new rows
    assert after.connector.mesh.n_faces < scene.connector.mesh.n_faces + 3 * 16


@st.composite
def walls_and_moebius_rims(draw):
    """A generated funnel-and-rim wall (``rim_on_a_funnel``'s arguments) and the
    shape of the Möbius rim that replaces its rim, in ranges where the thickened
    wall stays clear of itself (with no row taken back, 2 rows hung, 12 segments
    round or a rim under 2.8 high, the hang can crowd the wall into walls thinner
    than asked: still one shell of the predicted genus, but no valid print)."""
    wall = {"segments": draw(st.sampled_from([16, 20, 24])), "radius": draw(st.floats(1.2, 1.6)),
            "height": draw(st.floats(2.8, 3.5)), "width": draw(st.floats(0.2, 0.4))}
    shape = moves.RimShape(size=draw(st.one_of(st.none(), st.floats(1.5, 1.8))),
                           stretch=draw(st.floats(3.0, 4.0)),
                           undulation=draw(st.floats(0.3, 0.5)),
                           notch_depth=draw(st.floats(0.05, 0.15)),
                           rows=draw(st.integers(3, 5)), rows_back=draw(st.integers(1, 2)))
    return wall, shape


@settings(max_examples=15, deadline=None)
@given(walls_and_moebius_rims())
def test_swap_rim_predicts_the_topology_it_builds(wall_and_shape):
    wall, shape = wall_and_shape
    scene = rim_on_a_funnel(**wall)
    change, after = assert_built_as_predicted(scene, moves.swap_rim(scene, 2, shape))
    a = change.after
    assert (a.components, a.borders, a.sides, a.euler, a.genus) == (1, 2, 1, -1, 1)
    assert [f.kind for f in after.features] == ["funnel", "moebius_rim"]


def test_a_moebius_rim_for_a_rim_cannot_go_further_down_than_the_wall():
    with pytest.raises(moves.MoveError, match="one ring of free wall vertices that many rows"):
        moves.swap_rim(rim_on_a_funnel(), 2, moves.RimShape(rows_back=5))


def test_moves_refuse_with_the_reason():
    scene = rim_on_a_funnel()
    with pytest.raises(moves.MoveError, match="Foot is a Funnel, not a rim"):
        moves.swap_rim(scene, 1)
    with pytest.raises(moves.MoveError, match="no recorded connections"):
        explore.variants(scene)
    d = disks4(2)
    band = Connection(1, BAND, End(1, "rim"), End(2, "rim"), band_options())
    s = connected(bare(d), [band])
    with pytest.raises(moves.MoveError, match="is a band: Insert Dyck Disk goes into a tube"):
        moves.insert_dyck_disk(s, 1)
    with pytest.raises(moves.MoveError, match="no port on the other side of rim"):
        moves.flip_end(s, 1, "a")
    with pytest.raises(moves.MoveError, match="single-sided already"):
        moves.single_sided_moves(ring(3))


def test_a_band_can_be_reversed_by_the_explorer():
    """Two funnels' facing loops bridged by a band: the explorer offers it reversed
    (walking the second loop the other way round), which changes no count."""
    top = np.eye(4)
    top[2, 3] = 3.0
    f = [feature_from_kind(1, "Low", "funnel", {}, np.eye(4)),
         feature_from_kind(2, "High", "funnel", {}, top)]
    s = connected(bare(f), [Connection(1, BAND, End(1, "top"), End(2, "bottom"),
                                       band_options(rows=2))])
    found, groups = explore.explore(s)
    assert len(found) == 2 and found[1].changed[0].reverse
    assert list(groups) == [(2, 2, 0, 0)]
    assert explore.changes(s, found[1].changed) == ["band 1 reversed"]


def test_the_explorer_refuses_beyond_its_limit_with_the_numbers():
    d = disks4(4)
    conns = []
    for k in range(4):
        conns += [tube(2 * k + 1, k + 1, "stub_1_up", k + 1, "stub_4_up"),
                  tube(2 * k + 2, k + 1, "stub_2_down", k + 1, "stub_3_down")]
    scene = connected(bare(d), conns)
    assert explore.LIMIT == 2 ** 12  # 7 ** 8 variants are beyond it: counted to 80 here
    with pytest.raises(moves.MoveError, match="more than 80 variants \\(8 connections, up to "
                                              "7 ways each\\): the explorer lists at most 80"):
        explore.variants(scene, limit=80)
    assert len(explore.variants(connected(bare(d[:1]), conns[:2]))) == 9


def test_single_sided_moves_put_the_one_at_the_back_first():
    scene = ring(4, gap=1)
    view = np.array([0.0, 1.0, 0.0])
    found = moves.single_sided_moves(scene, view)
    assert [c.kind for c in found] == ["insert_dyck_disk"] * 4
    depths = [c.depth for c in found]
    assert depths == sorted(depths, reverse=True)
    middle = scene.combined().mesh.vertices.mean(axis=0)
    assert depths[0] == pytest.approx((found[0].edit.where - middle) @ view)
    for c in found:
        assert c.change.after.sides == 1 and c.as_dict()["sides"] == 1


@given(st.integers(1, 10 ** 6), st.booleans(), st.integers(0, 5))
def test_a_connection_record_reads_back_as_written(cid, reverse, twist):
    c = Connection(cid, BAND, End(3, "top"), End(4, "bottom"),
                   band_options(twist=twist, reverse=reverse, arc_a=(1, 3)))
    assert Connection.from_dict(c.as_dict()) == c
    t = tube(cid, 1, "stub_1_up", 2, "stub_2_down")
    assert Connection.from_dict(t.as_dict()) == t


def test_a_scene_with_faces_gone_drops_the_vertices_only_they_used():
    scene = ring(3)
    gone = scene.edited(Edit("drop", remove_faces=scene.tags == 1))
    assert gone.connector.mesh.n_faces == int((scene.tags != 1).sum())
    used = np.zeros(gone.connector.mesh.n_vertices, bool)
    used[gone.connector.mesh.corner_verts] = True
    assert used.all() and len(gone.anchors.feature) == gone.connector.mesh.n_vertices
    assert (gone.tags != 1).all()


def test_a_tube_between_the_two_sides_of_a_disk_goes_round_its_rim():
    """Fig. 20a → 20b: the flipped tubes join an up stub to a down stub of one disk;
    they cross the disk's plane only beyond its rim, never through the disk."""
    scene = connected(bare(disks4(1)), [tube(1, 1, "stub_1_up", 1, "stub_4_up"),
                                        tube(2, 1, "stub_2_down", 1, "stub_3_down")])
    edit = moves.flip_end(scene, 1, "b")
    after = scene.edited(edit)
    radius = after.features[0].params["disk_radius"]
    for c in after.connections:
        assert moves.side(c.a.port) * moves.side(c.b.port) == -1 and c.options["via"]
    for p, _ in edit.pieces:
        free = p.points[p.uid == 0]
        # between consecutive rows the tube's vertices change side of the plane z = 0
        # only outside the disk
        near_plane = np.abs(free[:, 2]) < 0.1 * radius
        assert near_plane.any()
        assert (np.hypot(free[near_plane, 0], free[near_plane, 1]) > radius).all()
    # and flipping back makes them straight again
    back = moves.flip_end(after, 1, "b", "stub_4_up")
    assert all(c.options.get("via") is None for c in back.connections)
