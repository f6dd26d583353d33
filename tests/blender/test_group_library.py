"""Issue 27: a kind's node group, built once, is kept in a library file and
appended in later files (and processes) instead of built again; the appended
group makes the very mesh the built one makes; a damaged library is ignored."""

import importlib

import bpy
import numpy as np
import pytest

from addon_state import MODULE


def load(name):
    return importlib.import_module(f"{MODULE}.{name}")


def feature_points(kind, values):
    """A new file with one feature of ``kind``: its group's name, and the
    positions of its evaluated mesh."""
    features, mesh = load("model.features"), load("bl.mesh")
    bpy.ops.wm.read_homefile(use_empty=True)
    obj = features.create(kind, values)
    return obj.modifiers[0].node_group, mesh.evaluated_feature(obj).mesh.vertices


@pytest.mark.parametrize("name", ["rim", "dyck_disk"])
def test_an_appended_group_makes_the_mesh_the_built_one_makes(addon, name):
    library = load("generators.group_library")
    nodes = load("generators.nodes")
    kind = load("generators").KINDS[name]
    values = {p.name: p.default for p in kind.params}
    path = library.path(kind)
    path.unlink(missing_ok=True)
    built, points = feature_points(kind, values)
    assert path.is_file()
    kept = path.stat().st_mtime_ns
    sizes = [(len(g.nodes), len(g.links)) for g in library.nested(built)]
    appended, again = feature_points(kind, values)
    assert path.stat().st_mtime_ns == kept  # read, not built and written again
    assert [(len(g.nodes), len(g.links)) for g in library.nested(appended)] == sizes
    assert appended.get(nodes.TAG) == name and appended["bma_version"] == nodes.GROUP_VERSION
    assert np.array_equal(points, again)


def test_a_damaged_library_is_ignored_and_written_anew(addon):
    library = load("generators.group_library")
    kind = load("generators").KINDS["rim"]
    values = {p.name: p.default for p in kind.params}
    _, points = feature_points(kind, values)
    library.path(kind).write_bytes(b"not a blend file")
    group, again = feature_points(kind, values)
    assert np.array_equal(points, again)
    assert len(bpy.data.node_groups) == len(library.nested(group))  # nothing else came in
    assert library.path(kind).read_bytes()[:7] == b"BLENDER"
