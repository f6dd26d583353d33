"""Sculptures through the bpy module: build, rubber-sheet anchors, symmetry,
save/reload, and bad assemblies that stop with a message and keep the
previous result."""

import importlib
import json
import math

import bpy
import numpy as np
import pytest
from scipy.spatial import cKDTree

from addon_state import MODULE, building, refereed


def load(name):
    return importlib.import_module(f"{MODULE}.{name}")


@pytest.fixture
def mods(empty_scene):
    return load("model.sculpture"), load("services.connect"), load("model.features"), load("generators").KINDS


def funnel(features, kinds, coll, z=0.0, angle=0.0, **values):
    obj = features.create(kinds["funnel"], values, location=(0.0, 0.0, z), collection=coll)
    obj.rotation_euler = (0.0, 0.0, angle)
    return obj


def result_points(sculpture, coll):
    mesh = sculpture.settings(coll).result.data
    co = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def tube(mods):
    """Two funnels, one above the other, joined top to bottom by a band."""
    sculpture, connect, features, kinds = mods
    coll = sculpture.new("Tube")
    s = sculpture.settings(coll)
    s.levels, s.thickness_mm, s.mm_per_unit = 2, 2.0, 20.0
    low = funnel(features, kinds, coll, 0.0, segments=12, rings=2)
    high = funnel(features, kinds, coll, 2.5, segments=12, rings=2, bottom_radius=1.5,
                  top_radius=0.6)
    connect.add_band(coll, low, "top", high, "bottom")
    return coll, low, high


def test_build_gives_a_printable_solid_and_a_topology_readout(mods):
    sculpture = mods[0]
    coll, _, _ = tube(mods)
    outcome = building().build(coll)
    r = outcome.report.data
    assert (r["borders"], r["sides"], r["genus"], r["components"]) == (2, 2, 0, 1)
    # our proof decides at once; manifold3d's confirmation comes after
    assert r["solid"]["valid"] and r["solid"]["manifold"] == "checking"
    assert refereed(coll).solid.manifold == "NoError"
    assert sculpture.settings(coll).result.name in coll.objects
    assert sculpture.settings(coll).last_build_ms > 0


def test_connector_follows_a_changed_feature(mods):
    sculpture, _, features, _ = mods
    coll, low, _ = tube(mods)
    first = building().build(coll).report.data
    before = result_points(sculpture, coll).copy()
    features.set_params(low, {"top_radius": 1.2})
    low.location.z -= 0.5
    second = building().build(coll).report.data
    for key in ("borders", "sides", "euler", "genus", "faces"):
        assert first[key] == second[key]
    assert second["solid"]["valid"]
    after = result_points(sculpture, coll)
    assert len(after) == len(before) and np.abs(after - before).max() > 0.1
    # the connector's anchored vertices sit on the funnel's (moved, resized) top loop
    conn = sculpture.settings(coll).connector
    co = np.array([conn.matrix_world @ v.co for v in conn.data.vertices])
    top = low.matrix_world.translation.z + 1.5
    ring = co[np.abs(co[:, 2] - top) < 1e-4]
    assert len(ring) == 12
    assert np.allclose(np.linalg.norm(ring[:, :2], axis=1), 1.2, atol=1e-5)


def test_lost_anchor_stops_the_build_and_keeps_the_result(mods):
    sculpture = mods[0]
    coll, _, high = tube(mods)
    building().build(coll)
    result = sculpture.settings(coll).result
    data, points = result.data, result_points(sculpture, coll).copy()
    bpy.data.objects.remove(high)
    with pytest.raises(building().BuildError, match="no longer exists") as info:
        building().build(coll)
    assert info.value.object_name == sculpture.settings(coll).connector.name
    assert len(info.value.indices) == 12
    assert result.data is data
    assert np.array_equal(result_points(sculpture, coll), points)
    assert "no longer exists" in sculpture.settings(coll).last_error


@pytest.mark.parametrize("second_band,message", [("same", "DuplicateFace"),
                                                  ("third funnel", "NonManifoldEdge")])
def test_bad_assembly_names_the_problem_and_keeps_the_result(mods, second_band, message):
    sculpture, connect, features, kinds = mods
    coll, low, high = tube(mods)
    building().build(coll)
    data = sculpture.settings(coll).result.data
    # a second band on the same loops repeats faces; one from the same loop to
    # another funnel puts three faces on the port's edges
    other = high if second_band == "same" else funnel(features, kinds, coll, 5.0,
                                                      segments=12, rings=2)
    connect.add_band(coll, low, "top", other, "bottom")
    with pytest.raises(building().BuildError, match=message) as info:
        building().build(coll)
    assert info.value.indices and info.value.object_name
    assert sculpture.settings(coll).result.data is data
    assert message in sculpture.settings(coll).last_error
    assert sculpture.settings(coll).last_problem


def test_save_reload_rebuild_gives_the_same_result(mods, tmp_path):
    sculpture = mods[0]
    coll, _, _ = tube(mods)
    building().build(coll)
    before = result_points(sculpture, coll).copy()
    path = str(tmp_path / "tube.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    sculpture = load("model.sculpture")
    coll = bpy.data.collections["Tube"]
    assert sculpture.is_sculpture(coll)
    building().build(coll)
    assert np.allclose(result_points(sculpture, coll), before, atol=1e-6)


def test_one_third_with_c3_symmetry_equals_the_full_model(mods):
    sculpture, connect, features, kinds = mods
    turn = 2 * math.pi / 3

    def ring_of(coll, count):
        objs = [funnel(features, kinds, coll, 0.0, k * turn, segments=8, rings=1)
                for k in range(count)]
        for obj in objs:
            obj.location = (3.0 * math.cos(obj.rotation_euler.z),
                            3.0 * math.sin(obj.rotation_euler.z), 0.0)
        return objs

    full = sculpture.new("Full")
    objs = ring_of(full, 3)
    bpy.context.view_layer.update()
    for k in range(3):
        connect.add_band(full, objs[k], "top", objs[(k + 1) % 3], "bottom")
    third = sculpture.new("Third")
    s = sculpture.settings(third)
    s.symmetry, s.symmetry_order = "CYCLIC", 3
    mine, neighbour = ring_of(third, 2)
    bpy.context.view_layer.update()
    new = connect.add_band(third, mine, "top", neighbour, "bottom")
    # the far end stays free, on the seam where the next copy's funnel will be
    conn = s.connector.data
    far = [i for i in new if conn.attributes["bma_anchor_feature"].data[i].value ==
           neighbour["bma_uid"]]
    sculpture.write_anchors(conn, far, 0, 0, 0.0)
    bpy.data.objects.remove(neighbour)
    for coll in (full, third):
        sculpture.settings(coll).levels = 1
    a = building().build(full).report.data
    b = building().build(third).report.data
    for key in ("components", "vertices", "faces", "euler", "borders", "sides", "genus"):
        assert a[key] == b[key], key
    pa, pb = result_points(sculpture, full), result_points(sculpture, third)
    dist, _ = cKDTree(pa).query(pb)
    assert len(pa) == len(pb) and dist.max() < 1e-4


def test_old_symmetry_modes_keep_their_stored_numbers_and_new_ones_are_schoenflies(mods):
    """A .blend stores an enum's number: the modes of earlier versions keep
    theirs (so old files open with their symmetry), every mode is labelled
    with its group's Schönflies name."""
    sculpture = mods[0]
    s = sculpture.settings(sculpture.new("Modes"))
    old = ("NONE", "CYCLIC", "MIRROR", "DIHEDRAL", "CYCLIC_MIRROR", "TETRAHEDRAL", "OCTAHEDRAL",
           "ICOSAHEDRAL")
    for number, mode in enumerate(old):
        s.symmetry = mode
        assert s["symmetry"] == number, mode
    labels = {k: name for k, name, *_ in sculpture.SYMMETRY_ITEMS}
    assert labels["CYCLIC_MIRROR"] == "Cnv" and labels["ROTOREFLECTION"] == "S2n"
    assert labels["ICOSAHEDRAL_FULL"] == "Ih" and labels["INVERSION"] == "Ci"


def test_the_lower_half_with_a_horizontal_mirror_equals_the_full_model(mods):
    """C1h: a funnel and a band up to the plane z = 0, mirrored, is the model
    of both funnels with the band between them; the mirror's copy welds to
    the piece along the seam."""
    Sculpt = load("modeling").Sculpt
    k = 8

    def model(name, symmetry):
        s = Sculpt(name, levels=1, symmetry=symmetry, order=1)
        low = s.feature("funnel", name=f"{name} Low", location=(0, 0, -2.0), segments=k, rings=1)
        top = s.port_points(low, "top")
        seam = top * (1.0, 1.0, 0.0)
        ring = [Sculpt.on_port(low, "top", i) for i in range(k)] + list(seam)
        faces = [[i, (i + 1) % k, k + (i + 1) % k, k + i] for i in range(k)]
        if symmetry == "NONE":
            high = s.feature("funnel", name=f"{name} High", location=(0, 0, 2.0),
                             rotation=(180, 0, 0), segments=k, rings=1)
            up = s.port_points(high, "top")
            slot = cKDTree(up).query(top * (1.0, 1.0, -1.0))[1]
            ring += [Sculpt.on_port(high, "top", int(j)) for j in slot]
            faces += [[k + i, k + (i + 1) % k, 2 * k + (i + 1) % k, 2 * k + i] for i in range(k)]
        s.patch(ring, faces)
        return s.collection

    full, half = model("Full", "NONE"), model("Half", "CYCLIC_HORIZONTAL")
    a, b = (building().build(coll).report.data for coll in (full, half))
    for key in ("components", "vertices", "faces", "euler", "borders", "sides", "genus"):
        assert a[key] == b[key], key
    assert (b["borders"], b["euler"], b["sides"]) == (2, 0, 2) and b["solid"]["valid"]
    pa, pb = result_points(mods[0], full), result_points(mods[0], half)
    assert len(pa) == len(pb) and cKDTree(pa).query(pb)[0].max() < 1e-4


def test_merge_coinciding_borders_joins_modules_into_one_surface(mods):
    sculpture, _, features, kinds = mods
    coll = sculpture.new("Stack")
    low = funnel(features, kinds, coll, 0.0, segments=10, rings=2)
    funnel(features, kinds, coll, 1.5, segments=10, rings=2, bottom_radius=1.5,
           top_radius=0.7)
    bpy.context.view_layer.objects.active = low
    sculpture.settings(coll).levels = 1
    apart = building().build(coll).report.data
    assert apart["components"] == 2
    assert bpy.ops.object.manifold_count_coinciding() == {"FINISHED"}
    assert not sculpture.settings(coll).weld_features  # counting changes nothing
    sculpture.settings(coll).weld_features = True
    merged = building().build(coll).report.data
    assert (merged["components"], merged["borders"], merged["euler"]) == (1, 2, 0)
    assert merged["vertices"] == apart["vertices"] - 10


def test_two_saddles_and_a_twisted_bridge_make_a_printable_moebius_band(mods):
    sculpture, connect, features, kinds = mods
    nx = ny = 4

    def build_ring(reverse_second):
        coll = sculpture.new("Ring")
        s = sculpture.settings(coll)
        s.levels, s.mm_per_unit, s.thickness_mm = 2, 20.0, 1.0
        # a saddle below and one above, their ±x ends (running along y) joined
        # by two upright bands: a loop like a picture frame stood on edge
        a, b = (features.create(kinds["saddle"], {"segments_x": nx, "segments_y": ny,
                                                  "curvature_1": 0.3, "curvature_2": -0.3},
                                location=(0.0, 0.0, z), collection=coll) for z in (0.0, 3.0))
        bpy.context.view_layer.update()
        plus_x, minus_x = (nx, ny + 1), (2 * nx + ny, ny + 1)
        connect.add_band(coll, a, "border", b, "border", arc_a=plus_x, arc_b=plus_x, rows=4)
        connect.add_band(coll, a, "border", b, "border", arc_a=minus_x, arc_b=minus_x,
                         reverse=reverse_second, rows=4)
        building().build(coll)
        return refereed(coll).data

    outcomes = {flag: build_ring(flag) for flag in (False, True)}
    kinds_seen = {(r["borders"], r["sides"]) for r in outcomes.values()}
    assert kinds_seen == {(2, 2), (1, 1)}
    moebius = next(r for r in outcomes.values() if r["sides"] == 1)
    assert (moebius["borders"], moebius["euler"], moebius["genus"]) == (1, 0, 1)
    assert moebius["solid"]["manifold"] == "NoError"
    assert moebius["solid"]["valid"], moebius["solid"]["problems"]
    assert moebius["solid"]["genus"] == 1


def test_renamed_feature_keeps_its_anchors(mods):
    coll, low, high = tube(mods)
    first = building().build(coll).report.data
    low.name, high.name = "Base Funnel", "Top Funnel"
    assert building().build(coll).report.data["faces"] == first["faces"]


def test_make_facet_anchors_picked_vertices_on_feature_ports(mods):
    """Snap connector vertices onto two funnels' port vertices, pick them in
    order and make a facet: it is anchored, so the facet follows the funnels."""
    import bmesh
    sculpture, connect, features, kinds = mods
    coll = sculpture.new("Facet")
    low = funnel(features, kinds, coll, 0.0, segments=8, rings=1)
    high = funnel(features, kinds, coll, 2.5, segments=8, rings=1, bottom_radius=1.5)
    bpy.context.view_layer.update()
    top = connect.port_loop(low, connect.port_number(low, "top"), bpy.context.evaluated_depsgraph_get())
    bottom = connect.port_loop(high, connect.port_number(high, "bottom"),
                               bpy.context.evaluated_depsgraph_get())
    conn = sculpture.settings(coll).connector
    bpy.context.view_layer.objects.active = conn
    conn.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    bm = bmesh.from_edit_mesh(conn.data)
    for p in (top[0], top[1], bottom[1], bottom[0]):
        bm.select_history.add(bm.verts.new(p))
    bmesh.update_edit_mesh(conn.data)
    assert bpy.ops.object.manifold_make_facet() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    anchors = sculpture.read_anchors(conn.data)
    assert len(conn.data.polygons) == 1
    assert set(anchors.feature.tolist()) == {low["bma_uid"], high["bma_uid"]}
    # moving a funnel moves the facet's corners with it at the next build
    high.location.z += 1.0
    sculpture.settings(coll).levels = 1
    building().build(coll)
    zs = sorted(round((conn.matrix_world @ v.co).z, 4) for v in conn.data.vertices)
    assert zs == [1.5, 1.5, 3.5, 3.5]


def test_anchor_selected_attaches_only_the_vertices_near_a_port(mods):
    """A quad drawn by hand: two corners near the funnel's top loop get
    anchored to it, the two far ones stay free."""
    sculpture, connect, features, kinds = mods
    coll = sculpture.new("Anchor")
    low = funnel(features, kinds, coll, 0.0, segments=8, rings=1)
    bpy.context.view_layer.update()
    top = connect.port_loop(low, connect.port_number(low, "top"),
                            bpy.context.evaluated_depsgraph_get())
    conn = sculpture.settings(coll).connector
    near = top[:2] + [0.0, 0.0, 0.01]
    far = top[1::-1] + [0.0, 0.0, 1.0]
    conn.data.from_pydata(np.vstack([near, far]).tolist(), [], [[0, 1, 2, 3]])
    bpy.context.view_layer.objects.active = conn
    conn.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    assert bpy.ops.object.manifold_anchor_selected(max_distance=0.05) == {"FINISHED"}
    assert conn.mode == "EDIT"
    bpy.ops.object.mode_set(mode="OBJECT")
    anchors = sculpture.read_anchors(conn.data)
    assert anchors.feature.tolist() == [low["bma_uid"]] * 2 + [0, 0]
    assert anchors.port.tolist()[:2] == [connect.port_number(low, "top")] * 2


def test_bow_tie_in_the_connector_is_named_and_keeps_the_result(mods):
    """Two connector triangles meeting at one vertex only: a bow-tie."""
    sculpture, connect, _, _ = mods
    coll, _, _ = tube(mods)
    building().build(coll)
    data = sculpture.settings(coll).result.data
    conn = sculpture.settings(coll).connector
    pts = [(5.0, 0.0, 0.0), (6.0, 0.0, 0.0), (5.0, 1.0, 0.0), (4.0, 0.0, 0.0), (5.0, -1.0, 0.0)]
    connect.append_faces(conn, np.array(pts), [[0, 1, 2], [0, 3, 4]],
                    (np.zeros(5, np.int64), np.zeros(5, np.int64), np.zeros(5)))
    with pytest.raises(building().BuildError, match="NonManifoldVertex") as info:
        building().build(coll)
    assert info.value.object_name == conn.name
    first_new = len(conn.data.vertices) - 5
    assert info.value.indices == [first_new]
    assert sculpture.settings(coll).result.data is data


def test_failed_print_check_points_select_problem_at_the_faces(mods):
    sculpture = mods[0]
    coll, low, _ = tube(mods)
    sculpture.settings(coll).thickness_mm = 40.0  # 2 units: far thicker than the bends allow
    report = building().build(coll).report.data
    assert not report["solid"]["valid"]
    problem = json.loads(sculpture.settings(coll).last_problem)
    assert problem["element"] == "face" and problem["indices"]
    obj = bpy.data.objects[problem["object"]]
    bpy.context.view_layer.objects.active = low
    assert bpy.ops.object.manifold_select_problem() == {"FINISHED"}
    assert obj.name in coll.objects
    parts = {p.name: p for p in building().gather(coll, bpy.context.evaluated_depsgraph_get()).parts}
    assert max(problem["indices"]) < parts[obj.name].mesh.n_faces
    assert bpy.context.active_object == obj
    # on the connector (a mesh of the artist's) the faces themselves get selected
    conn = sculpture.settings(coll).connector
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    sculpture.select_elements(conn, "face", [1, 3])
    assert [p.index for p in conn.data.polygons if p.select] == [1, 3]


def test_select_problem_selects_on_a_mesh_made_by_from_pydata(mods):
    """An artist's mesh from a script (``from_pydata``): Blender 5.0.1 types its
    edge selection layer INT32_2D, and writing edge selection crashed it."""
    sculpture = mods[0]
    mesh = bpy.data.meshes.new("Scripted")
    mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 1)], [], [(0, 1, 2), (1, 3, 2)])
    mesh.update()
    obj = bpy.data.objects.new("Scripted", mesh)
    bpy.context.scene.collection.objects.link(obj)
    sculpture.select_elements(obj, "face", [1])
    assert [p.select for p in mesh.polygons] == [False, True]
    assert not any(v.select for v in mesh.vertices) and not any(e.select for e in mesh.edges)


def test_curved_bridge_makes_a_handle_between_two_upward_ports(mods):
    """Two funnels side by side, tops up: a straight band would lie flat
    between the tops; the curved tube rises out of one and into the other."""
    sculpture, _, features, kinds = mods
    coll = sculpture.new("Handle")
    s = sculpture.settings(coll)
    s.levels, s.thickness_mm, s.mm_per_unit = 2, 1.0, 20.0
    left, right = (funnel(features, kinds, coll, 0.0, segments=8, rings=2, bottom_radius=0.3,
                          top_radius=0.5, height=1.0) for _ in range(2))
    left.location.x, right.location.x = -1.5, 1.5
    bpy.context.view_layer.update()
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in (left, right))
    bpy.context.view_layer.objects.active = right
    assert bpy.ops.object.manifold_bridge(port_a="top", port_b="top", curved=True) == {"FINISHED"}
    r = building().build(coll).report.data
    assert (r["components"], r["borders"], r["sides"], r["euler"]) == (1, 2, 2, 0)
    assert r["solid"]["valid"], r["solid"]["problems"]
    # the handle rises above both tops
    assert r["solid"]["bbox"][1][2] > 1.0 + 1.0
