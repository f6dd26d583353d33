"""Print checks on constructed solids whose answers follow from their shape."""

import json
import re

import manifold3d
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from blender_manifold_addon.core import clearance
from blender_manifold_addon.core.budget import BudgetError
from blender_manifold_addon.core.clearance import squarest_corner, surface_samples
from blender_manifold_addon.core.overhang import face_frames, overhang
from blender_manifold_addon.core.pose import KEEP_MODEL, choose, rotation_down
from blender_manifold_addon.core.printer import PrinterSettings
from blender_manifold_addon.core.printing import check_print
from blender_manifold_addon.core.pose import _margins, candidate_bases
from blender_manifold_addon.core.stability import footprint_margin, margin_bound, mass_properties
from blender_manifold_addon.core.support import INTERFACE_MM, MARGIN_MM, SHEATH_MM, SPARSE, support

from .print_shapes import box, join, mushroom, polygon_area, spike, tube

S = 20.0  # the cube's side, mm


def cube():
    return box((0, 0, 0), (S, S, S))


def on_corner():
    """The cube turned so that a body diagonal is vertical."""
    v, t = cube()
    return v @ rotation_down(np.ones(3) / np.sqrt(3)).T, t


def checks(report):
    return sorted({f.check for f in report.findings})


def test_cube_on_a_face_has_no_overhang_and_stands_with_half_its_side():
    posed, report = check_print(*cube())
    assert report.overhang.area_mm2 == 0 and report.overhang.support_area_mm2 == 0
    assert report.stability.stable
    assert report.stability.margin_mm == pytest.approx(S / 2)
    assert posed[:, 2].min() == 0
    assert posed.mean(axis=0)[:2] == pytest.approx(np.array(report.settings.bed_size[:2]) / 2)
    assert checks(report) == []


# the three lower faces of a cube on its corner lean arcsin(1/√3) = 35.26° from the vertical
CORNER_LEAN = np.degrees(np.arcsin(1 / np.sqrt(3)))


def test_cube_on_a_corner_overhangs_on_three_faces_below_their_lean():
    _, report = check_print(*on_corner(), PrinterSettings(overhang_angle=CORNER_LEAN - 1))
    assert len(report.overhang.faces) == 6  # three squares, two triangles each
    # the message counts what its indices are: triangles
    finding = next(f for f in report.findings if f.check == "overhang")
    assert finding.message.startswith("6 triangles (") and len(finding.indices) == 6
    assert report.overhang.area_mm2 == pytest.approx(3 * S * S)
    # seen from above the lower half projects to the regular hexagon of area √3 s²
    assert report.overhang.support_area_mm2 == pytest.approx(np.sqrt(3) * S * S)
    assert not report.stability.stable  # balanced on a point
    assert checks(report) == ["overhang", "stability"]


def test_cube_on_a_corner_needs_no_support_above_their_lean():
    _, report = check_print(*on_corner(), PrinterSettings(overhang_angle=CORNER_LEAN + 1))
    assert report.overhang.area_mm2 == 0


def test_mushroom_cap_overhangs_by_its_underside_ring():
    v, t = mushroom(stem=3, cap=12, n=32)
    _, report = check_print(v, t)
    ring = polygon_area(12, 32) - polygon_area(3, 32)
    assert report.overhang.area_mm2 == pytest.approx(ring)
    assert report.overhang.support_area_mm2 == pytest.approx(ring)
    # nothing under the cap: columns 20 mm tall, down to the bed
    columns = report.overhang.columns
    assert columns.volume_mm3 == pytest.approx(ring * 20)
    assert columns.contact_mm2 == pytest.approx(ring)
    # the sheath runs round the ring's outer and inner polygons, 20 mm tall
    outline = 2 * 32 * (12 + 3) * np.sin(np.pi / 32)
    assert columns.sheath_mm2 == pytest.approx(outline * 20)
    assert columns.outline_mm == pytest.approx(outline)
    # the slicer's margin widens the ring by MARGIN_MM each side, all 20 mm down
    assert columns.filament_mm3 == pytest.approx(
        SPARSE * (ring + MARGIN_MM * outline) * 20 + SHEATH_MM * outline * 20
        + INTERFACE_MM * (ring + MARGIN_MM * outline))
    assert report.stability.stable


def test_support_under_a_shelf_stands_on_the_floor_below_it():
    """A C of two plates, 4 mm apart: the columns under the upper plate stand on
    the lower one (4 mm tall, touching the part at both ends), not on the bed."""
    from .test_clearance import slot

    v, t = slot(4.0)  # the upper plate's underside: x from 2 to 8, 6 long, at z = 6
    _, report = check_print(v, t, pose="model")
    block = report.as_dict()
    assert block["support_area_mm2"] == pytest.approx(36, rel=1e-6)
    assert block["support_volume_mm3"] == pytest.approx(36 * 4, rel=1e-6)
    assert block["support_contact_mm2"] == pytest.approx(72, rel=1e-6)
    # round the 6 × 6 underside, 4 mm tall; touching the part above and below
    assert block["support_sheath_mm2"] == pytest.approx(24 * 4, rel=1e-6)
    assert block["support_outline_mm"] == pytest.approx(2 * 24, rel=1e-6)


@settings(deadline=None, max_examples=20)
@given(st.floats(0.5, 30), st.floats(0.5, 30), st.floats(0.5, 30))
def test_the_sheath_under_a_floating_box_is_its_perimeter_times_its_height(w, d, h):
    # a post beside it stands on the bed (z = 0), its own underside no column
    v, t = join(box((0, 0, h), (w, d, h + 2)), box((w + 5, 0, 0), (w + 6, 1, h + 2)))
    normals, areas = face_frames(v, t)
    # the box's underside (the post's stands on the bed: no overhang)
    under = (normals[:, 2] < -0.99) & (v[t][:, :, 2].min(axis=1) > 0)
    columns = support(v, t, normals, areas, np.flatnonzero(under))
    assert columns.sheath_mm2 == pytest.approx(2 * (w + d) * h, rel=1e-9)
    assert columns.outline_mm == pytest.approx(2 * (w + d), rel=1e-9)
    assert columns.volume_mm3 == pytest.approx(w * d * h, rel=1e-9)


@settings(deadline=None, max_examples=25)
@given(st.floats(0, 2 * np.pi), st.integers(0, 2 ** 32 - 1), st.floats(0.5, 50))
def test_overhang_area_ignores_numbering_turns_about_z_and_units(angle, seed, unit):
    v, t = mushroom(n=24)
    rng = np.random.default_rng(seed)
    new = rng.permutation(len(v))  # vertex i becomes new[i]
    v2 = np.empty_like(v)
    v2[new] = v
    c, s = np.cos(angle), np.sin(angle)
    v2 = v2 @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T
    t2 = new[t][rng.permutation(len(t))]
    a = overhang(v, t, PrinterSettings())
    b = overhang(v2 / unit * unit, t2, PrinterSettings())
    assert b.area_mm2 == pytest.approx(a.area_mm2, rel=1e-9)
    assert b.support_area_mm2 == pytest.approx(a.support_area_mm2, rel=1e-9)


@pytest.mark.parametrize("gap", [0.05, 0.2, 0.45, 0.499, 0.501, 0.55, 0.8, 3.0])
def test_two_walls_fuse_exactly_when_closer_than_the_setting(gap):
    # two plates offset sideways, so no samples face each other exactly
    v, t = join(box((0, 0, 0), (10, 10, 2)), box((3.3, 1.7, 2 + gap), (13, 11, 4 + gap)))
    _, report = check_print(v, t, PrinterSettings(min_gap=0.5))
    fused = [f for f in report.findings if f.check == "gap"]
    assert bool(fused) == (gap < 0.5)
    if gap < 1.0:  # within reach of the search (twice the setting)
        assert report.gaps.narrowest == pytest.approx(gap, abs=1e-9)
    if fused:
        (f,) = fused  # the two facing sides are one place
        assert f.value == pytest.approx(gap, abs=1e-9) and f.severity == "error"
        assert f.location[2] == pytest.approx(2 + gap / 2)
        # the top of the lower plate (z = 2) and the bottom of the upper (z = 2 + gap)
        faces = np.unique(np.round(v[t[f.indices]][:, :, 2].mean(axis=1), 9))
        assert faces.tolist() == pytest.approx([2.0, 2 + gap])


def test_a_wall_is_no_gap():
    """Both sides of one thin wall face away from each other: no gap."""
    _, report = check_print(*box((0, 0, 0), (20, 20, 0.3)), PrinterSettings(min_gap=0.5))
    assert report.gaps.narrowest is None


@pytest.mark.parametrize("n", [8, 16, 24])
def test_tube_bore_is_twice_the_inner_apothem(n):
    v, t = tube(inner=4, outer=6, n=n)
    bore = 2 * 4 * np.cos(np.pi / n)
    for limit, found in ((bore + 0.1, True), (bore - 0.1, False)):
        _, report = check_print(v, t, PrinterSettings(min_bore=limit))
        # measured up to the minimum bore
        assert report.bores.narrowest == (pytest.approx(bore, abs=1e-9) if found else None)
        bores = [f for f in report.findings if f.check == "bore"]
        assert bool(bores) == found
        if found:
            (f,) = bores
            # midway across, within half a side of the axis (the bed's centre)
            off_axis = np.array(f.location[:2]) - np.array(report.settings.bed_size[:2]) / 2
            assert np.linalg.norm(off_axis) <= 4 * np.sin(np.pi / n) + 1e-9


@pytest.mark.parametrize("fraction", [0.2, 0.25, 0.27, 0.3, 0.5])
def test_an_opening_under_a_share_of_the_piece_reads_as_a_pinhole(fraction):
    """The tube's bore (7.8 mm) against a share of its length (30 mm): one
    warning, at the narrowest passage, exactly where the bore is under it."""
    v, t = tube(inner=4, outer=6, n=16)
    bore = 2 * 4 * np.cos(np.pi / 16)
    _, report = check_print(v, t, PrinterSettings(min_bore=12, open_fraction=fraction))
    longest = max(report.size_mm)
    found = [f for f in report.findings if f.check == "opening"]
    assert len(found) == (bore < fraction * longest)
    if found:
        assert found[0].severity == "warning" and found[0].value == pytest.approx(bore)
        assert f"{longest:.0f} mm" in found[0].message and len(found[0].indices)


def test_a_wall_leaning_over_a_floor_is_no_bore():
    """A wall leaning 10° over a floor, finely meshed: rays from the floor by the
    wall graze it (its samples look back at them only by cos 100°). Once those
    ended a ray at its first step, a false passage two sample spacings across."""
    lean = np.radians(80)
    top = (5 + 20 * np.cos(lean), 3 + 20 * np.sin(lean))
    section = [(0, 0), (40, 0), (40, 3), (5, 3), top, (top[0] - 3, top[1]), (2, 3), (0, 3)]
    mesh = manifold3d.Manifold.extrude(manifold3d.CrossSection([np.array(section, float)]),
                                       20.0).refine_to_length(1.0).to_mesh()
    v = np.asarray(mesh.vert_properties)[:, [0, 2, 1]].astype(float)  # the section in xz
    t = np.asarray(mesh.tri_verts)[:, [0, 2, 1]].astype(np.int64)
    _, report = check_print(v, t, PrinterSettings(min_bore=5.0), pose="model")
    assert report.bores.narrowest is None
    assert "bore" not in checks(report)


def test_spike_is_unstable_on_its_point_and_stable_on_its_side():
    v, t = spike(base=10, height=60)
    _, model = check_print(v, t, pose="model")
    assert not model.stability.stable
    assert len(model.stability.contact) == 1
    assert "stability" in checks(model)
    posed, stand = check_print(v, t, pose="stand")
    assert stand.stability.stable
    # it lies on a side: a triangle of the hull whose plane holds the apex
    normals, _ = face_frames(v, t)
    side = normals[np.argmax(normals @ stand.pose.down)]
    assert side @ stand.pose.down == pytest.approx(1)
    assert side[2] < 0 and abs(side[2]) < 0.2
    assert (np.abs(posed[:, 2]) < 1e-9).sum() == 3


@settings(deadline=None, max_examples=60)
@given(st.integers(0, 2 ** 32 - 1), st.integers(1, 40), st.floats(0, 3))
def test_margin_bound_bounds_the_margin_over_the_footprint(seed, n, off):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(n, 2)) * rng.uniform(0.1, 10, 2)
    centre = points.mean(axis=0) + off * rng.normal(size=2)
    margin = footprint_margin(points, centre)[0]
    if margin >= 0:
        assert margin_bound(points, centre) >= margin - 1e-9
    # a square's margin, about its centre, is half its side: the bound is exact there
    square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    assert margin_bound(square, np.array([1.0, 1.0])) == pytest.approx(1.0)
    assert margin_bound(square, np.array([1.5, 1.0])) == pytest.approx(0.5)


@pytest.mark.parametrize("shape", [mushroom, spike, tube])
def test_margins_bounded_find_the_same_stable_candidates(shape):
    """The candidates a bound shows unstable keep it (below the need); the
    others their exact margin."""
    v, t = shape()
    _, centre, covariance = mass_properties(v, t)
    downs, _, hull = candidate_bases(v, covariance)
    bounded, needed = _margins(downs, v[hull], centre, PrinterSettings())
    exact, _ = _margins(downs, v[hull], centre, PrinterSettings(), exact=True)
    assert ((bounded >= needed) == (exact >= needed)).all()
    stable = exact >= needed
    assert (bounded[stable] == exact[stable]).all()
    assert (bounded != exact).any()  # the bound did spare some hulls


@pytest.mark.parametrize("size", [(10, 20, 40), (30, 12, 5), (8, 8, 8)])
def test_box_stands_with_half_its_narrower_side(size):
    _, report = check_print(*box((0, 0, 0), size))
    assert report.stability.margin_mm == pytest.approx(min(size[:2]) / 2)


@pytest.mark.parametrize("shape", [mushroom, spike, cube, tube])
def test_auto_never_needs_more_support_than_stand_or_the_model(shape):
    v, t = shape()
    _, stand = check_print(v, t, pose="stand")
    _, auto = check_print(v, t, pose="auto")
    _, model = check_print(v, t, pose="model")
    assert auto.stability.stable
    assert auto.overhang.columns.filament_mm3 <= (
        stand.overhang.columns.filament_mm3 / (1 - KEEP_MODEL) + 1e-6)
    if model.stability.stable:
        assert auto.overhang.columns.filament_mm3 <= model.overhang.columns.filament_mm3 + 1e-6


@pytest.mark.parametrize("turn", [0.0, 0.3, 1.1])
def test_auto_keeps_a_stable_piece_as_modelled_unless_another_pose_saves_filament(turn):
    """A cube needs no support on any face: every pose ties, and auto leaves
    it as it was modelled (the tie used to go to the least down direction,
    turning it onto a side); a mushroom on its stem needs support under its
    cap, and auto turns it onto the cap. Turned about z first, so that the
    tie cannot be broken by the axes."""
    c, s = np.cos(turn), np.sin(turn)
    r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    for shape, kept in ((cube, True), (mushroom, False)):
        v, t = shape()
        pose = choose("auto", v @ r.T, t, PrinterSettings())
        assert np.allclose(pose.rotation, np.eye(3)) == kept, (shape.__name__, pose.rotation)


def test_auto_puts_the_mushroom_on_its_cap():
    v, t = mushroom()
    posed, auto = check_print(v, t, pose="auto")
    assert auto.pose.down == pytest.approx([0, 0, 1])
    assert auto.overhang.area_mm2 == 0


@settings(deadline=None, max_examples=20)
@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1))
# pointing nearly straight up, where the smallest rotation's formula lost precision
@example(0.0, 1.192092896e-07, 1.0)
@example(0.0, 0.001953125, 1.0)
def test_pose_is_a_rotation_onto_the_bed_centre(x, y, z):
    d = np.array([x, y, z])
    if np.linalg.norm(d) < 1e-3:
        d = np.array([0.0, 0.0, 1.0])
    r = rotation_down(d)
    assert r @ r.T == pytest.approx(np.eye(3), abs=1e-12)
    assert np.linalg.det(r) == pytest.approx(1)
    assert r @ (d / np.linalg.norm(d)) == pytest.approx([0, 0, -1], abs=1e-12)
    v, t = mushroom(n=12)
    pose = choose("model", v @ r.T, t, PrinterSettings(bed_size=(200, 150, 100)))
    placed = pose.apply(v @ r.T)
    assert placed[:, 2].min() == pytest.approx(0, abs=1e-12)
    assert (placed.min(0) + placed.max(0))[:2] / 2 == pytest.approx([100, 75])


def test_mass_properties_of_a_box_are_its_volume_centre_and_thirds():
    a, b, c = 2.0, 3.0, 5.0
    v, t = box((1, 1, 1), (1 + a, 1 + b, 1 + c))
    volume, centre, cov = mass_properties(v, t)
    assert volume == pytest.approx(a * b * c)
    assert centre == pytest.approx([1 + a / 2, 1 + b / 2, 1 + c / 2])
    assert cov == pytest.approx(np.diag([a * a, b * b, c * c]) / 12)


def test_mass_properties_refuse_an_inside_out_solid():
    v, t = cube()
    with pytest.raises(ValueError, match="outward"):
        mass_properties(v, t[:, ::-1])


def test_fit_scales_the_longest_side_and_the_units_follow():
    v, t = mushroom()  # 24 units across the cap, 24 tall
    posed, report = check_print(v, t, mm_per_unit=10, fit_mm=60)
    assert max(report.size_mm) == pytest.approx(60)
    assert report.mm_per_unit == pytest.approx(60 / 24)


def test_a_piece_larger_than_the_bed_is_an_error():
    _, report = check_print(*box((0, 0, 0), (1, 1, 1)), mm_per_unit=300)
    (f,) = [f for f in report.findings if f.check == "bed"]
    assert f.severity == "error" and "300.0 × 300.0 × 300.0 mm" in f.message


def test_sampling_beyond_the_budget_gets_coarser_and_says_so():
    v, t = box((0, 0, 0), (40, 40, 40))
    fine = surface_samples(v, t, 0.5)
    budget = len(fine.points) // 10
    coarse = surface_samples(v, t, 0.5, max_samples=budget)
    # the budget spent: the samples kept are counted, not the cells of each grid
    assert 0.8 * budget <= len(coarse.points) <= budget and coarse.spacing > 0.5
    _, report = check_print(v, t, max_samples=5000)
    coarse = {f.check: f for f in report.findings if "sampled every" in f.message}
    assert set(coarse) == {"gap", "bore"}
    for check, samples in (("gap", report.gaps.samples), ("bore", report.bores.samples)):
        assert f"sampled every {samples.spacing:.3g} mm" in coarse[check].message
        assert f"({len(samples.points):,} samples;" in coarse[check].message
        assert 0.8 * 5000 <= len(samples.points) <= 5000


def test_a_mesh_of_more_triangles_than_the_budget_gets_two_samples_a_triangle():
    """(The spacing used to grow without end: at one sample per triangle the
    count no longer falls below a budget smaller than that.)"""
    v, t = box((0, 0, 0), (40, 40, 40))
    s = surface_samples(v, t, 0.5, max_samples=len(t) // 2)
    assert set(s.face) == set(range(len(t))) and len(s.points) <= 2 * len(t)
    assert s.spacing > 0.5
    _, report = check_print(v, t, max_samples=len(t) // 2)
    assert {f.check for f in report.findings if "sampled every" in f.message} == {"gap", "bore"}


def test_print_checks_beyond_the_memory_budget_are_refused_with_the_numbers():
    v, t = box((0, 0, 0), (40, 40, 40))
    n = len(surface_samples(v, t, 0.25).points)  # the gap check's, at half the 0.5 mm gap
    limit = n * clearance.BYTES_PER_SAMPLE + clearance.BYTES_GRIDS - 1  # one byte short
    with pytest.raises(BudgetError, match="more than the limit given") as refused:
        check_print(v, t, memory=limit)
    stated = re.search(r"up to ([\d,]+) points every 0.25 mm and need about ([\d.]+) GB",
                       str(refused.value))
    count = int(stated[1].replace(",", ""))
    assert count == n  # counted before sampling, exactly
    assert float(stated[2]) == pytest.approx(
        (count * clearance.BYTES_PER_SAMPLE + clearance.BYTES_GRIDS) / 1e9, rel=1e-2)
    check_print(v, t, memory=limit * 3)


def test_samples_cover_each_triangle_within_the_spacing():
    v, t = box((0, 0, 0), (7, 3, 11))
    s = surface_samples(v, t, 0.4)
    rng = np.random.default_rng(1)
    uv = rng.random((2000, 2))
    uv[uv.sum(1) > 1] = 1 - uv[uv.sum(1) > 1]
    p = v[t]
    face = rng.integers(0, len(t), 2000)
    x = p[face, 0] + uv[:, :1] * (p[face, 1] - p[face, 0]) + uv[:, 1:] * (p[face, 2] - p[face, 0])
    assert cKDTree(s.points).query(x)[0].max() <= 0.4


def test_report_is_json_with_the_print_block():
    _, report = check_print(*on_corner(), PrinterSettings(overhang_angle=30), pose="model")
    block = json.loads(json.dumps(report.as_dict()))
    assert {"pose", "bed_size_mm", "overhang_area_mm2", "support_area_mm2", "stable",
            "min_gap_mm", "min_bore_mm", "findings"} <= block.keys()
    assert np.array(block["pose"]).shape == (3, 3)
    assert {f["check"] for f in block["findings"]} == {"overhang", "stability"}
    assert all({"check", "severity", "message", "indices"} <= f.keys() for f in block["findings"])


@pytest.mark.parametrize("bad", [dict(min_gap=0), dict(overhang_angle=90),
                                 dict(bed_size=(100, 100)), dict(stability_margin=-1)])
def test_bad_printer_settings_are_refused(bad):
    with pytest.raises(ValueError, match="bad printer settings"):
        PrinterSettings(**bad)


def test_unknown_pose_is_refused():
    with pytest.raises(ValueError, match="unknown pose"):
        check_print(*cube(), pose="sideways")


@settings(max_examples=30, deadline=None)
@given(st.floats(-300, 300), st.booleans())
@example(-30.0, False)
@example(300.0, True)
def test_every_positive_scale_is_checked_or_refused_as_a_scale(exponent, fit):
    """mm per unit, or a fit, of 10^exponent: the print checks run (a piece too
    large for the bed fails its bed check) or refuse the scale, nothing else."""
    from blender_manifold_addon.core.printer import PRINT_SIZE_MM
    from blender_manifold_addon.core.printing import ScaleError

    scale = 10.0 ** exponent
    v, t = box((0, 0, 0), (2, 3, 1))
    try:
        _, report = check_print(v, t, mm_per_unit=1.0 if fit else scale,
                                fit_mm=scale if fit else None)
    except ScaleError as err:
        assert "the print checks take" in str(err)
        assert not PRINT_SIZE_MM[0] <= (scale if fit else 3 * scale) <= PRINT_SIZE_MM[1]
        return
    assert max(report.size_mm) == pytest.approx(scale if fit else 3 * scale)
    assert ("bed" in checks(report)) == (max(report.size_mm) > 250)


CROWDED = """
import sys
import manifold3d, numpy as np
sys.path.insert(0, {root!r})
from blender_manifold_addon.core import clearance
from blender_manifold_addon.core.printing import check_print
# a bead 0.6 mm across of 3,000-odd triangles: one sample each, all in a few cells
mesh = manifold3d.Manifold.sphere(0.3, 84).to_mesh()
v, t = np.asarray(mesh.vert_properties, float), np.asarray(mesh.tri_verts, np.int64)
def status(key):  # this process's, not the parent's as getrusage's peak after a fork
    line = [x for x in open("/proc/self/status") if x.startswith(key)][0]
    return int(line.split()[1]) * 1024
before = status("VmRSS")
_, report = check_print(v, t)
peak = status("VmHWM")
n = max(len(report.gaps.samples.points), len(report.bores.samples.points))
print(len(t), n, peak - before, clearance.memory_need(n))
"""


def test_a_crowded_tiny_piece_stays_within_its_memory_estimate():
    """Every triangle keeps a sample, so on a tiny piece of many triangles the
    samples crowd a few cells of the neighbour grid: its candidate pairs, the
    square of the samples, are gathered a bounded batch at a time. (All at once
    they took 900 MB here, over three times the estimate of the time.)"""
    import subprocess
    import sys
    from pathlib import Path

    root = str(Path(__file__).resolve().parents[2])
    run = subprocess.run([sys.executable, "-c", CROWDED.format(root=root)], capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stderr
    triangles, samples, used, estimate = map(int, run.stdout.split())
    assert samples >= triangles > 3000
    assert used <= estimate, run.stdout


def test_a_tall_piece_needs_a_wider_margin():
    """A column 2 × 2 × 60 mm stands 1 mm inside its footprint, enough for the
    1 mm margin but not for a bed tilted 3°: 30 mm × tan 3° = 1.57 mm."""
    _, report = check_print(*box((0, 0, 0), (2, 2, 60)), pose="model")
    assert report.stability.margin_mm == pytest.approx(1.0)
    assert report.stability.needed_mm == pytest.approx(30 * np.tan(np.radians(3)))
    assert not report.stability.stable
    assert any("needs 1.57 mm inside" in f.message for f in report.findings)
    _, flat = check_print(*box((0, 0, 0), (2, 2, 10)), pose="model")
    assert flat.stability.stable and flat.stability.needed_mm == 1.0


@settings(deadline=None, max_examples=30)
@given(st.integers(0, 2 ** 32 - 1))
def test_samples_start_from_the_squarest_corner_however_found(seed):
    """The corner whose angle is nearest a right angle, and the same samples
    from it whether found beforehand (as the print checks share it) or not."""
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(30, 3)) * rng.uniform(0.5, 5, 3)
    t = np.array([rng.choice(30, 3, replace=False) for _ in range(20)])
    first = squarest_corner(v, t)
    p = v[t]
    sine = [np.linalg.norm(np.cross(p[:, (k + 1) % 3] - p[:, k], p[:, (k + 2) % 3] - p[:, k]),
                           axis=1) / (np.linalg.norm(p[:, (k + 1) % 3] - p[:, k], axis=1)
                                      * np.linalg.norm(p[:, (k + 2) % 3] - p[:, k], axis=1))
            for k in range(3)]
    sine = np.array(sine).T
    assert (sine[np.arange(len(t)), first] >= sine.max(axis=1) - 1e-12).all()
    right = np.array([[0.0, 0, 0], [3, 0, 0], [0, 4, 0]])
    assert squarest_corner(right, np.array([[1, 2, 0]])).tolist() == [2]
    a, b = surface_samples(v, t, 0.3), surface_samples(v, t, 0.3, squarest=first)
    assert a.points.tobytes() == b.points.tobytes() and a.face.tolist() == b.face.tolist()
