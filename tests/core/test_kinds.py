"""Every feature kind, evaluated with numpy (the same formulas Blender runs):
right topology, valid mesh over the whole parameter range, shape parameters
move vertices only, ports in order, printable on its own."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.core.validate import validate
from blender_manifold_addon.generators import KINDS
from blender_manifold_addon.generators.feature import reference_mesh

from .kind_tools import param_values

KIND_NAMES = list(KINDS)


def topology(mesh):
    he, _ = validate(mesh)
    return classify(he).summary()


@pytest.mark.parametrize("name", KIND_NAMES)
def test_default_topology_is_as_declared(name):
    kind = KINDS[name]
    s = topology(reference_mesh(kind).mesh)
    assert s["components"] == 1
    for key, want in kind.expected_topology(kind.values()).items():
        assert s[key] == want, key


@pytest.mark.parametrize("name", KIND_NAMES)
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_valid_manifold_over_the_whole_range(name, data):
    kind = KINDS[name]
    values = data.draw(param_values(kind))
    s = topology(reference_mesh(kind, values).mesh)
    for key, want in kind.expected_topology(kind.values(values)).items():
        assert s[key] == want, (key, values)


@pytest.mark.parametrize("name", KIND_NAMES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_shape_parameters_move_vertices_only(name, data):
    kind = KINDS[name]
    base = reference_mesh(kind)
    moved = reference_mesh(kind, data.draw(param_values(kind, shape_only=True)))
    assert moved.mesh.n_vertices == base.mesh.n_vertices
    assert np.array_equal(moved.mesh.corner_verts, base.mesh.corner_verts)
    assert np.array_equal(moved.port, base.port)
    assert np.array_equal(moved.port_index, base.port_index)


@pytest.mark.parametrize("name", KIND_NAMES)
@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_ports_are_border_loops_in_order(name, data):
    """Each port numbers one whole border loop 0..n-1, consecutive numbers
    on consecutive border vertices, whatever the resolution. A sweep carries
    the ports its path and profile give it (see ``test_sweep``)."""
    kind = KINDS[name]
    fm = reference_mesh(kind, data.draw(param_values(kind)))
    he, _ = validate(fm.mesh)
    loops = classify(he).components[0].border_loops
    numbers = range(1, len(kind.ports) + 1)
    if kind.evaluate is not None:
        numbers = sorted(set(fm.port.tolist()) - {0})
    for number in numbers:
        verts = np.flatnonzero(fm.port == number)
        order = verts[np.argsort(fm.port_index[verts])]
        assert fm.port_index[order].tolist() == list(range(len(order)))
        loop = next(lp for lp in loops if order[0] in lp)
        assert sorted(loop) == sorted(order.tolist())
        k = loop.index(order[0])
        walk = loop[k:] + loop[:k]
        assert walk == order.tolist() or [walk[0]] + walk[:0:-1] == order.tolist()


@pytest.mark.parametrize("name", KIND_NAMES)
def test_prints_alone_as_a_test_piece(name):
    kind = KINDS[name]
    values = kind.values()
    thickness = kind.test_thickness(values)
    result = build(reference_mesh(kind).mesh, 2, thickness)
    assert result.report.valid, result.report.problems
