"""The result mesh shows its topology to the artist and to scripts: the face attribute
``manifold_sheet`` (which sheet of the wall: 1 or 2, 0 on rims) and the point attribute
``manifold_border`` (0 off the border, k on the k-th border loop), as written into Blender."""

import importlib
import json

import bpy
import numpy as np
import pytest

from addon_state import MODULE
from blender_manifold_addon import names


def attribute(mesh, name, domain):
    attr = mesh.attributes[name]
    assert (attr.data_type, attr.domain) == ("INT", domain)
    values = np.empty(len(attr.data), dtype=np.int32)
    attr.data.foreach_get("value", values)
    return values


def faces_by_edge(mesh):
    corners = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.attributes[".corner_vert"].data.foreach_get("value", corners)
    starts = np.empty(len(mesh.polygons), dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    edges = {}
    for f, (a, b) in enumerate(zip(starts, [*starts[1:], len(corners)])):
        face = corners[a:b].tolist()
        for u, v in zip(face, face[1:] + face[:1]):
            edges.setdefault((min(u, v), max(u, v)), []).append(f)
    return edges


@pytest.mark.parametrize("example", ["dyck_ring_5", "interruption"])
def test_the_result_carries_its_sheets_and_border_loops(empty_scene, example):
    sculpture = importlib.import_module(f"{MODULE}.model.sculpture")
    assert bpy.ops.object.manifold_add_example(example=example) == {"FINISHED"}
    [coll] = [c for c in bpy.data.collections if sculpture.is_sculpture(c)]
    s = sculpture.settings(coll)
    report = json.loads(s.last_report)
    mesh = s.result.data
    sheet = attribute(mesh, names.SHEET_ATTRIBUTE, "FACE")
    border = attribute(mesh, names.BORDER_ATTRIBUTE, "POINT")
    assert set(np.unique(sheet)) == {0, 1, 2}  # both have borders, so rims
    assert set(np.unique(border)) - {0} == set(range(1, report["borders"] + 1))
    # a seam (faces of the two sheets meeting without a rim) exactly on a single-sided one
    seam = [fs for fs in faces_by_edge(mesh).values()
            if len(fs) == 2 and 0 not in sheet[fs] and sheet[fs[0]] != sheet[fs[1]]]
    assert bool(seam) == (report["sides"] == 1)
