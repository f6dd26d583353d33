"""The ribbon family (rim, twisted_rim, gabo, moebius_rim): what each shape
promises beyond the checks every kind gets in test_kinds.py."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core.intersect import has_self_intersections
from blender_manifold_addon.generators import KINDS, gabo, rim
from blender_manifold_addon.generators.expr import NumpyMath
from blender_manifold_addon.generators.feature import reference_mesh

from .kind_tools import param_values

RIBBONS = ["rim", "twisted_rim", "gabo", "moebius_rim"]
#: fine enough to stand for the smooth ribbon the control mesh is subdivided into
FINE = {"segments": 96, "segments_across": 2}


def frame(name, u, values):
    """Centre and reach of a ribbon kind at u, read off its two edges."""
    kind = KINDS[name]
    p = kind.values(values)
    lo, hi = (np.stack(kind.patches[0].position(NumpyMath(), u, v, p), axis=-1)
              for v in (0.0, 1.0))
    return (lo + hi) / 2, (hi - lo) / 2


@pytest.mark.parametrize("name", RIBBONS)
@settings(max_examples=12, deadline=None)
@given(data=st.data())
def test_ribbon_stays_clear_of_itself_over_the_whole_range(name, data):
    """The width caps and the ranges of the shape parameters hold: whatever
    the values, the ribbon never runs into itself (the figure-8's passes, the
    Gabo curve's waves, the rim's sharpest control-point corners)."""
    kind = KINDS[name]
    values = {**data.draw(param_values(kind)), **FINE}
    fm = reference_mesh(kind, values)
    assert not has_self_intersections(fm.mesh.vertices, fm.mesh.triangles()), values


@pytest.mark.parametrize("name", RIBBONS)
@settings(max_examples=10, deadline=None)
@given(data=st.data())
def test_ribbon_stands_across_its_centre_curve(name, data):
    """The hand-derived tangents are right: the ribbon's across direction is
    at right angles to the centre curve (a numeric derivative)."""
    values = data.draw(param_values(KINDS[name], shape_only=True))
    u = np.linspace(0.0, 1.0, 401)
    h = 1e-6
    centre, reach = frame(name, u, values)
    tangent = (frame(name, u + h, values)[0] - frame(name, u - h, values)[0]) / (2 * h)
    cosine = np.sum(tangent * reach, axis=1) / np.linalg.norm(tangent, axis=1) \
        / np.linalg.norm(reach, axis=1)
    assert np.abs(cosine).max() < 1e-5, values


@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_gabo_curve_lies_on_its_sphere_with_n_fold_symmetry(data):
    values = KINDS["gabo"].values(data.draw(param_values(KINDS["gabo"])))
    n = values["periods"]
    t = np.linspace(0.0, 2 * np.pi, 241)
    point = np.stack(gabo.curve(NumpyMath(), t, values)[0], axis=1)
    assert np.allclose(np.linalg.norm(point, axis=1), 1.0)
    # a turn by 1/n of the loop is a turn by 2π/n about the z axis
    later = np.stack(gabo.curve(NumpyMath(), t + 2 * np.pi / n, values)[0], axis=1)
    c, s = np.cos(2 * np.pi / n), np.sin(2 * np.pi / n)
    turned = point @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    assert np.allclose(later, turned)


@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_rim_is_the_uniform_periodic_cubic_b_spline_of_its_control_points(data):
    """At its knots a uniform cubic B-spline passes through
    (P[k-1] + 4 P[k] + P[k+1]) / 6 with tangent (P[k+1] - P[k-1]) / 2 per knot
    span: the curve Blender draws for a cyclic order-4 NURBS spline."""
    values = KINDS["rim"].values(data.draw(param_values(KINDS["rim"], shape_only=True)))
    P = np.array(rim.control_points(NumpyMath(), values))
    knots = np.arange(rim.POINTS) / rim.POINTS
    point, tangent = (np.stack(a, axis=1) for a in rim.spline(NumpyMath(), knots, P))
    before, after = np.roll(P, 1, axis=0), np.roll(P, -1, axis=0)
    assert np.allclose(point, (before + 4 * P + after) / 6)
    assert np.allclose(tangent, rim.POINTS * (after - before) / 2)


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_rim_control_points_come_back_from_their_positions(data):
    """``point_values`` undoes ``control_points``: what a rim's curve drivers
    compute from the curve's points are the parameters that put them there."""
    values = KINDS["rim"].values(data.draw(param_values(KINDS["rim"], shape_only=True)))
    P = np.array(rim.control_points(NumpyMath(), values))
    back = rim.point_values(P, values["radius"])
    assert back.keys() == {p.name for p in rim.POINT_PARAMS}
    assert all(back[name] == pytest.approx(values[name], abs=1e-12) for name in back)
    assert rim.curve_problems(P, values["radius"]) == []


def default_rim_points():
    values = KINDS["rim"].values()
    return np.array(rim.control_points(NumpyMath(), values)), values["radius"]


def test_rim_curve_problems_name_the_point_and_what_is_out_of_range():
    P, radius = default_rim_points()
    far, turned, high = P.copy(), P.copy(), P.copy()
    far[2] *= [2.0, 2.0, 1.0]                      # point 3 at 1.6 radii
    c, s = np.cos(np.radians(20)), np.sin(np.radians(20))
    turned[4, :2] = turned[4, :2] @ np.array([[c, s], [-s, c]])  # point 5 turned 20°
    high[6, 2] = radius                            # point 7 one radius high
    assert rim.curve_problems(far, radius) == [
        "point 3 is 1.60× the radius from the axis (the rim takes 0.6× to 1.4×)"]
    assert rim.curve_problems(turned, radius) == [
        "point 5 is turned +20° from its place at 180° (the rim takes ±15°)"]
    assert rim.curve_problems(high, radius) == [
        "point 7 is +1.00× the radius high (the rim takes -0.6× to 0.6×)"]


def test_a_self_crossing_rim_curve_is_named_where_it_doubles_back():
    P, radius = default_rim_points()
    crossed = P.copy()
    crossed[[3, 4]] = crossed[[4, 3]]              # points 4 and 5 swapped
    found = rim.curve_problems(crossed, radius)
    assert found[0].startswith("the curve doubles back near point 4")
    assert any("point 4 is turned" in text for text in found[1:])
    # a curve run clockwise doubles back everywhere
    assert rim.curve_problems(P[::-1], radius)[0].startswith("the curve doubles back")


@pytest.mark.parametrize("name", ["rim", "twisted_rim"])
@settings(max_examples=12, deadline=None)
@given(data=st.data())
def test_rim_with_every_point_turned_to_its_limit_stays_clear_of_itself(name, data):
    """The width cap shrinks with the turns: the measured worst cases have
    every point at a corner of the box, turned to the limit, the width wide
    open, the ribbon upright or flat."""
    kind = KINDS[name]
    corners = st.sampled_from
    values = {"width": kind.param("width").max, "radius": 1.0, **FINE,
              "tilt": data.draw(corners([-np.pi / 2, 0.0, np.pi / 2]))}
    for k in range(rim.POINTS):
        out, turn, up = rim.point_params(k)
        values[out.name] = data.draw(corners([out.min, out.max]))
        values[turn.name] = data.draw(corners([turn.min, turn.max]))
        values[up.name] = data.draw(corners([up.min, up.max]))
    fm = reference_mesh(kind, values)
    assert not has_self_intersections(fm.mesh.vertices, fm.mesh.triangles()), values


# -- freer rims: more control points, wider ranges, and the exact check of the curve


def sampled_rate(points, per_span=256):
    """The rate x·y' − y·x' at which the curve turns round the axis, sampled
    densely, with the 0-based span (``rim.turning_back``'s numbering) of each sample."""
    n = len(points)
    u = (np.arange(n * per_span) + 0.5) / (n * per_span)
    (x, y, _), (tx, ty, _) = rim.spline(NumpyMath(), u, [tuple(p) for p in points])
    span = (np.floor(n * u).astype(int) - 1) % n
    return x * ty - y * tx, span


def named_points(text):
    """The 1-based control points a message names."""
    listed = text.split("control points ")[1].split(" pull")[0]
    return {int(k) for k in listed.split(", ")}


@st.composite
def curve_points(draw):
    """Control points of any count, in ranges wider than the free rim's."""
    n = draw(st.integers(4, 32))
    floats = st.floats(-1.0, 1.0)
    out = np.array(draw(st.lists(st.floats(0.2, 2.5), min_size=n, max_size=n)))
    turn = np.array(draw(st.lists(floats, min_size=n, max_size=n))) * 1.5 * np.pi / n
    up = np.array(draw(st.lists(floats, min_size=n, max_size=n)))
    angle = 2 * np.pi * np.arange(n) / n + turn
    return np.stack([out * np.cos(angle), out * np.sin(angle), up], axis=1)


@settings(max_examples=100, deadline=None)
@given(points=curve_points())
def test_a_curve_that_passes_never_turns_back_and_one_that_fails_is_named_where(points):
    """Whatever the count and the values: a curve ``crossings`` passes turns
    round the axis at a positive rate everywhere (so, seen from above, it
    runs once round and never crosses itself), and one it refuses turns back
    in the spans it names, which it names by their control points."""
    rate, span = sampled_rate(points)
    spans = rim.turning_back(points)
    found = rim.crossings(points)
    if not spans:
        assert found == [] and (rate > 0).all()
        x, y, _ = rim.spline(NumpyMath(), np.arange(4096) / 4096, [tuple(p) for p in points])[0]
        assert np.angle(np.roll(x + 1j * y, -1) / (x + 1j * y)).sum() == pytest.approx(2 * np.pi)
        return
    assert found and all("control points" in text or "all round" in text for text in found)
    if len(spans) < len(points):
        scale = np.abs(rate).max()
        assert rate[np.isin(span, spans)].min() < 1e-3 * scale
        # every span that turns back is pulled on by a named point
        named = {k - 1 for text in found for k in named_points(text)}
        assert all(any((s + i) % len(points) in named for i in range(4)) for s in spans)


def test_the_free_rim_has_more_control_points_in_wider_ranges_than_the_rim():
    free, eight = KINDS["free_rim"], KINDS["rim"]
    count = sum(p.name.startswith("out_") for p in free.params)
    assert count == 16 > sum(p.name.startswith("out_") for p in eight.params) == 8
    for name in ("out_1", "turn_1", "up_1"):
        assert free.param(name).min < eight.param(name).min
        assert free.param(name).max > eight.param(name).max
    assert np.degrees(free.param("turn_1").max) == pytest.approx(30.0)


@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_a_free_rim_is_clear_of_itself_or_names_its_control_points(data):
    """Over the free rim's whole range: its check passes and its ribbon runs
    into nothing and its curve never turns back, or the check names the
    control points where it fails."""
    kind = KINDS["free_rim"]
    values = kind.values(data.draw(param_values(kind, count_span=40)))
    errors = kind.errors(values)
    if errors:
        assert all("control point" in text or "all round" in text for text in errors)
        return
    fm = reference_mesh(kind, values)
    assert np.isfinite(fm.mesh.vertices).all()
    assert not has_self_intersections(fm.mesh.vertices, fm.mesh.triangles()), values
    points = rim.control_points(NumpyMath(), values, rim_points("free_rim"))
    assert (sampled_rate(np.array(points))[0] > 0).all()


def rim_points(name):
    from blender_manifold_addon.generators import free_rim
    return {"rim": rim.EIGHT, "free_rim": free_rim.POINTS}[name]


def test_the_free_rims_check_names_swapped_points():
    kind = KINDS["free_rim"]
    assert kind.errors(kind.values()) == []
    swapped = kind.values({"turn_9": 0.45, "turn_10": -0.45})
    (text,) = kind.errors(swapped)
    assert text.startswith("the curve doubles back where control points ")
    assert {9, 10} <= named_points(text)
