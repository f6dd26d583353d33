"""The skeleton's colour classes are a property of each feature kind, face
by face as the kind makes its faces: rims red (a Dyck disk's disk too),
funnels and bulbs blue, tunnels, stubs, collars and toroids green, saddles
connecting mesh."""

import pytest

from blender_manifold_addon.generators import KINDS
from blender_manifold_addon.generators.feature import COLOURS, reference_mesh

PAPER = {"rim": "rim", "twisted_rim": "rim", "free_rim": "rim", "gabo": "rim",
         "moebius_rim": "rim", "sweep": "rim", "funnel": "funnel", "bulb": "funnel",
         "tunnel": "tunnel",
         "branching_tunnel": "tunnel", "cross_tunnel": "tunnel", "tunnel_chain": "tunnel",
         "toroid_segment": "tunnel", "toroid_end": "tunnel", "saddle": "connecting",
         "dyck_disk": "rim", "dyck_disk4": "rim"}


@pytest.mark.parametrize("name", sorted(KINDS))
def test_every_face_of_a_kind_has_a_colour_class_in_the_order_it_is_made(name):
    kind = KINDS[name]
    colours = kind.face_colours({})
    # a sweep's mesh follows its curve, not patches: its faces take the kind's class
    assert len(colours) == (reference_mesh(kind).mesh.n_faces if kind.patches else 0)
    assert set(colours) <= set(COLOURS)
    assert kind.colour == PAPER[name]


@pytest.mark.parametrize("name, stubs", [("dyck_disk", 2), ("dyck_disk4", 4)])
def test_a_dyck_disk_is_a_rim_with_tunnel_stubs(name, stubs):
    kind = KINDS[name]
    for values in ({}, {"segments": 3, "rings": 5}):
        values = {k: v for k, v in values.items() if k in {p.name for p in kind.params}}
        colours = kind.face_colours(values)
        p = kind.values(values)
        stub = [int(c) for c in kind.patches[-1].counts(p)]
        assert colours.count("tunnel") == stubs * stub[0] * stub[1]
        assert colours.count("rim") == len(colours) - colours.count("tunnel") > 0
        # the stubs are the last patches: their faces come last
        assert set(colours[len(colours) - colours.count("tunnel"):]) == {"tunnel"}
