"""The sweep, evaluated with numpy (the formulas Blender runs): over random
paths and profiles its topology (b, s, χ) is what the path and the twist
imply, its ports are whole border loops in order, the minimal-rotation frame
never flips, and a path it cannot follow is refused, naming where."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.core.validate import validate
from blender_manifold_addon.generators import moebius_rim, sweep
from blender_manifold_addon.generators.expr import NumpyMath
from blender_manifold_addon.generators.feature import reference_mesh

KIND = sweep.KIND


def summary(fm):
    return classify(validate(fm.mesh)[0]).summary()


@st.composite
def paths(draw, cyclic=None):
    """A wavy loop round the z axis (star-shaped seen from above, so it never
    crosses itself), or a stretch of one, through unevenly spaced points."""
    cyclic = draw(st.booleans()) if cyclic is None else cyclic
    n = draw(st.integers(3 if cyclic else 2, 30))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    span = 2.0 * math.pi if cyclic else draw(st.floats(0.3, 5.0))
    t = np.sort(rng.uniform(0.0, span, n)) if n > 3 else np.linspace(0.0, span, n,
                                                                      endpoint=not cyclic)
    if cyclic:
        t = np.linspace(0.0, span, n, endpoint=False) + rng.uniform(-0.3, 0.3, n) * span / n
    waves = rng.integers(1, 4, 2)
    r = 2.0 * (1.0 + 0.15 * np.cos(waves[0] * t + rng.uniform(0, 6)))
    z = 0.5 * np.sin(waves[1] * t + rng.uniform(0, 6))
    tilt = rng.uniform(-1.0, 1.0, n) if draw(st.booleans()) else None
    radius = rng.uniform(0.6, 1.2, n) if draw(st.booleans()) else None
    return sweep.Path(np.c_[r * np.cos(t), r * np.sin(t), z], cyclic, tilt, radius)


@st.composite
def settings_for(draw, cyclic):
    """Parameter values that a path like ``paths`` takes: a thin profile,
    and on a closed path a twist of whole half-turns (whole turns for an
    arched ribbon; an even count across for a tube)."""
    tube = draw(st.booleans())
    across = draw(st.integers(2, 5)) * 2 if tube else draw(st.integers(3, 8))
    arch = draw(st.sampled_from([0.0, 0.0, 0.3, -0.5])) if not tube else 0.0
    half_turns = draw(st.integers(-5, 5))
    if cyclic and arch:
        half_turns *= 2
    twist = half_turns * math.pi if cyclic else draw(st.floats(-20.0, 20.0))
    return KIND.values({
        "profile": sweep.TUBE if tube else sweep.RIBBON,
        "width": draw(st.floats(0.02, 0.15)), "width_end": draw(st.floats(0.02, 0.15)),
        "arch": arch, "aspect": draw(st.floats(0.5, 1.5)),
        "squareness": draw(st.floats(0.0, 0.9)), "twist": twist,
        "roll": draw(st.floats(-3.0, 3.0)), "frame": draw(st.sampled_from([0, 1, 2])),
        "segments": draw(st.integers(4, 40)), "segments_across": across})


@st.composite
def sweeps(draw):
    """(path, values, the sweep's FeatureMesh) of a sweep that can be built."""
    path = draw(paths())
    values = draw(settings_for(path.cyclic))
    assume(not sweep.path_problems(values, path))
    return path, values, sweep.reference_mesh(values, path)


@settings(max_examples=80, deadline=None)
@given(swept=sweeps())
def test_topology_is_what_path_profile_and_twist_imply(swept):
    path, values, fm = swept
    s = summary(fm)
    assert s["components"] == 1
    assert {k: s[k] for k in ("borders", "sides", "euler")} == sweep.topology(values, path.cyclic)
    # genus (2 − χ − b) / s: 0 for the disks and annuli, 1 for the Möbius band
    # (one cross-cap) and the torus (one handle)
    assert s["genus"] == (1 if (s["sides"], s["borders"]) in ((1, 1), (2, 0)) else 0)


def test_every_row_of_the_table_occurs():
    """Open/closed path × ribbon/tube × even/odd half-turns, one each."""
    loop = sweep.Path([(2 * math.cos(a), 2 * math.sin(a), 0.0)
                       for a in np.linspace(0, 2 * math.pi, 24, endpoint=False)], True)
    arc = sweep.Path(loop.points[:10])
    seen = set()
    for path in (loop, arc):
        for profile in (sweep.RIBBON, sweep.TUBE):
            for half_turns in (0, 1, 2, 3):
                values = KIND.values({"profile": profile, "twist": half_turns * math.pi,
                                      "segments_across": 4, "segments": 16})
                assert not sweep.path_problems(values, path)
                s = summary(sweep.reference_mesh(values, path))
                got = (s["borders"], s["sides"], s["euler"])
                assert got == tuple(sweep.topology(values, path.cyclic).values())
                seen.add(got)
    assert seen == {(1, 2, 1), (2, 2, 0), (1, 1, 0), (0, 2, 0)}


@settings(max_examples=40, deadline=None)
@given(swept=sweeps())
def test_ports_are_the_border_loops_in_order(swept):
    path, values, fm = swept
    loops = classify(validate(fm.mesh)[0]).components[0].border_loops
    names = sweep.port_names(values, path.cyclic)
    assert sorted(set(fm.port.tolist()) - {0}) == sorted(sweep.PORT_NAMES.index(n) + 1
                                                        for n in names)
    assert len(names) == len(loops)
    for name in names:
        verts = np.flatnonzero(fm.port == sweep.PORT_NAMES.index(name) + 1)
        order = verts[np.argsort(fm.port_index[verts])]
        assert fm.port_index[order].tolist() == list(range(len(order)))
        loop = next(lp for lp in loops if order[0] in lp)
        k = loop.index(order[0])
        walk = loop[k:] + loop[:k]
        assert walk == order.tolist() or [walk[0]] + walk[:0:-1] == order.tolist()


@settings(max_examples=30, deadline=None)
@given(path=paths(), flip=st.booleans(), start=st.integers(0, 29))
def test_topology_does_not_depend_on_the_way_round_or_the_start(path, flip, start):
    values = KIND.values({"twist": math.pi, "segments": 24})
    assume(not sweep.path_problems(values, path))
    points = path.points[::-1] if flip else path.points
    if path.cyclic:
        points = np.roll(points, start % len(points), axis=0)
    other = sweep.Path(points, path.cyclic)
    assert summary(sweep.reference_mesh(values, other))["euler"] == \
        summary(sweep.reference_mesh(values, path))["euler"]
    assert {k: summary(sweep.reference_mesh(values, other))[k] for k in ("borders", "sides")} \
        == {k: v for k, v in sweep.topology(values, path.cyclic).items() if k != "euler"}


def _frame(values, path):
    samples = sweep.resample(path, sweep.sample_count(values["segments"], path.cyclic))
    centre, side, normal = sweep.path_frame(NumpyMath(), sweep._NumpyPath(samples), values)
    return np.stack(centre, 1), np.stack(side, 1), np.stack(normal, 1)


@settings(max_examples=40, deadline=None)
@given(path=paths(), segments=st.integers(8, 60))
def test_minimal_rotation_turns_the_normal_no_more_than_the_tangent(path, segments):
    """Parallel transport: from sample to sample the frame turns by the least
    rotation taking one tangent to the next (plus, on a closed path, an even
    share of its holonomy), never about the tangent by more."""
    values = KIND.values({"segments": segments})
    centre, side, normal = _frame(values, sweep.Path(path.points, path.cyclic))
    tangent = np.cross(side, normal)
    step = len(centre) if path.cyclic else len(centre) - 1
    for k in range(step):
        a, b = k, (k + 1) % len(centre)
        bend = math.acos(np.clip(tangent[a] @ tangent[b], -1, 1))
        turn = math.acos(np.clip(normal[a] @ normal[b], -1, 1))
        assert turn <= bend + (math.pi / len(centre) if path.cyclic else 0) + 1e-6


def test_a_sharp_turn_does_not_flip_the_frame():
    """A hairpin of 160°: the minimal-rotation normal keeps its side."""
    a = np.radians(160)
    pts = [(-3, 0, 0), (-1, 0, 0), (0, 0, 0), (math.cos(a), math.sin(a), 0.0),
           (3 * math.cos(a), 3 * math.sin(a), 0.0)]
    path = sweep.Path(np.array(pts) + [0, 0, 0.0])
    _, side, normal = _frame(KIND.values({"segments": 40}), path)
    assert (np.einsum("ij,ij->i", normal[1:], normal[:-1]) > 0.9).all()
    assert (np.einsum("ij,ij->i", side[1:], side[:-1]) > -0.9).all()


def test_resample_spaces_samples_evenly_along_the_polyline():
    rng = np.random.default_rng(3)
    pts = np.cumsum(rng.normal(size=(9, 3)), axis=0)
    for cyclic in (False, True):
        s = sweep.resample(sweep.Path(pts, cyclic), 50)
        loop = np.vstack([pts, pts[:1]]) if cyclic else pts
        starts, ends = loop[:-1], loop[1:]
        lengths = np.linalg.norm(ends - starts, axis=1)
        before = np.concatenate([[0], np.cumsum(lengths)])[:-1]
        want = lengths.sum() * np.arange(50) / (50 if cyclic else 49)
        for point, length in zip(s.points, want):
            # the sample lies on the polyline, as far along it as its number says
            f = np.clip(((point - starts) * (ends - starts)).sum(1) / lengths ** 2, 0, 1)
            off = np.linalg.norm(starts + f[:, None] * (ends - starts) - point, axis=1)
            k = int(np.argmin(off))
            assert off[k] < 1e-9
            assert before[k] + f[k] * lengths[k] == pytest.approx(length, abs=1e-9)


def test_moebius_rim_rebuilt_as_a_sweep_has_its_topology():
    """The Möbius rim's figure-8 as a sweep's path, its level frame as the
    fixed up-vector, its half-twist as the sweep's twist."""
    rim = moebius_rim.KIND
    p = rim.values({"twists": 1})
    m = NumpyMath()
    u = np.arange(64) / 64
    centre, _ = moebius_rim.frame(m, u, p)
    path = sweep.Path(np.stack(centre, 1), cyclic=True)
    values = KIND.values({"frame": sweep.UP, "twist": moebius_rim.half_turns(p) * math.pi,
                          "width": 0.3, "width_end": 0.3, "segments": 64})
    assert sweep.path_problems(values, path) == []
    got, want = summary(sweep.reference_mesh(values, path)), summary(reference_mesh(rim, p))
    for key in ("borders", "sides", "euler", "genus", "components"):
        assert got[key] == want[key], key
    assert (got["borders"], got["sides"]) == (1, 1)


def _loop(n=40, r=2.0, wobble=0.0):
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return sweep.Path(np.c_[r * np.cos(t), r * np.sin(t), wobble * np.sin(3 * t)], True)


def test_a_twist_that_does_not_close_up_is_refused():
    problems = sweep.path_problems(KIND.values({"twist": math.pi / 2}), _loop())
    assert len(problems) == 1
    assert "does not close up" in problems[0] and "multiple of 180°" in problems[0]
    arched = sweep.path_problems(KIND.values({"twist": math.pi, "arch": 0.3}), _loop())
    assert "multiple of 360°" in arched[0]
    odd_tube = KIND.values({"profile": sweep.TUBE, "twist": math.pi, "aspect": 2.0,
                            "segments_across": 5})
    assert "does not close up" in sweep.path_problems(odd_tube, _loop())[0]
    circle = KIND.values({"profile": sweep.TUBE, "twist": 2 * math.pi / 5,
                          "segments_across": 5})
    assert sweep.path_problems(circle, _loop()) == []
    # an open path takes any twist
    assert sweep.path_problems(KIND.values({"twist": 1.0}), sweep.Path(_loop().points[:20])) == []


def test_a_profile_too_wide_for_the_bend_is_refused_naming_where():
    bent = sweep.Path([(0, 0, 0), (1, 0, 0), (2, 0, 0), (2.1, 0.3, 0), (2.0, 0.6, 0),
                       (1, 0.8, 0)])
    (problem,) = sweep.path_problems(KIND.values({"width": 0.5, "width_end": 0.5}), bent)
    assert "too wide for the bend" in problem and "% along the path, at (" in problem


def test_a_path_crossing_itself_within_the_width_is_refused_naming_where():
    t = np.linspace(0, 2 * math.pi, 60, endpoint=False)
    eight = sweep.Path(np.c_[2 * np.sin(t), np.sin(2 * t), 0.05 * np.cos(t)], True)
    problems = sweep.path_problems(KIND.values({"width": 0.3, "width_end": 0.3}), eight)
    assert len(problems) == 1 and "comes within" in problems[0]
    assert problems[0].count("% along the path") == 2
    # lifted clear of itself at the crossing, the same figure-8 is fine
    lifted = sweep.Path(eight.points * [1, 1, 0] + np.c_[0 * t, 0 * t, 0.6 * np.cos(t)], True)
    assert sweep.path_problems(KIND.values({"width": 0.3, "width_end": 0.3}), lifted) == []


def test_an_up_vector_along_the_path_is_refused():
    upright = sweep.Path([(0, 0, 0), (0, 0, 1), (0, 0, 2)])
    (problem,) = sweep.path_problems(KIND.values({"frame": sweep.UP}), upright)
    assert "up-vector" in problem
    assert sweep.path_problems(KIND.values({"frame": sweep.MINIMAL}), upright) == []


@pytest.mark.parametrize("points", [[(0, 0, 0)], [(1, 1, 1), (1, 1, 1)]])
def test_a_path_of_no_length_is_refused(points):
    assert sweep.path_problems(KIND.values(), sweep.Path(points))


def test_a_tilt_or_radius_for_other_points_is_refused():
    with pytest.raises(ValueError, match="3 points and 2 tilt values"):
        sweep.Path([(0, 0, 0), (1, 0, 0), (2, 0, 0)], tilt=[0.0, 1.0])
    with pytest.raises(ValueError, match=r"shape \(2, 2\)"):
        sweep.Path([(0, 0), (1, 0)])
