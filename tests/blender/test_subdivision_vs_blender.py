"""Our Catmull-Clark agrees with Blender's Subdivision Surface modifier (limit
surface off) on orientable meshes, vertex for vertex and face for face."""

import numpy as np
import pytest
import bpy
from scipy.spatial import cKDTree

from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.subdivide import subdivide
from blender_manifold_addon.core.topology import orientation_flips
from blender_manifold_addon.core.validate import validate

from tests.core import surfaces


def pyramid():
    """A pentagon and triangles: n-gons and odd valences."""
    ang = np.linspace(0, 2 * np.pi, 6)[:-1]
    pts = np.vstack([np.c_[np.cos(ang), np.sin(ang), np.zeros(5)], [[0.2, 0.1, 1.0]]])
    return PolyMesh.from_faces(pts, [[4, 3, 2, 1, 0]] + [[i, (i + 1) % 5, 5] for i in range(5)])


CASES = {
    "torus": lambda: surfaces.torus(12, 8).mesh,
    "punctured torus": lambda: surfaces.disk_with_bands(
        [surfaces.BandSpec(0, 2, False), surfaces.BandSpec(1, 3, False)], holes=[1]).mesh,
    "annulus": lambda: surfaces.twisted_ring(2, around=16, across=2).mesh,
    "pyramid": pyramid,
}


def blender_subdivide(mesh, levels, keep_corners):
    """Blender's result. Faces are wound consistently first: Blender (like
    OpenSubdiv) creases an edge whose faces disagree."""
    he, _ = validate(mesh)
    mesh = mesh.flipped(orientation_flips(he))
    data = bpy.data.meshes.new("control")
    data.from_pydata(mesh.vertices.tolist(), [], mesh.faces())
    obj = bpy.data.objects.new("control", data)
    bpy.context.scene.collection.objects.link(obj)
    mod = obj.modifiers.new("subsurf", "SUBSURF")
    mod.levels = levels
    mod.use_limit_surface = False
    mod.boundary_smooth = "PRESERVE_CORNERS" if keep_corners else "ALL"
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    out = evaluated.to_mesh()
    pos = np.empty(len(out.vertices) * 3)
    out.vertices.foreach_get("co", pos)
    faces = [tuple(p.vertices) for p in out.polygons]
    evaluated.to_mesh_clear()
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(data)
    return pos.reshape(-1, 3), faces


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("levels", [1, 2, 3])
@pytest.mark.parametrize("keep_corners", [False, True])
def test_matches_blender_subsurf(empty_scene, name, levels, keep_corners):
    mesh = CASES[name]()
    he, sides = validate(mesh)
    ours = subdivide(mesh, he, sides, levels, keep_corners=keep_corners)
    theirs, their_faces = blender_subdivide(mesh, levels, keep_corners)
    assert len(theirs) == len(ours.positions)
    scale = np.ptp(mesh.vertices, axis=0).max()
    # Blender computes in single precision
    dist, idx = cKDTree(theirs).query(ours.positions)
    assert dist.max() < 1e-5 * scale, f"largest difference {dist.max():g}"
    assert len(np.unique(idx)) == len(idx)
    ours_faces = {frozenset(idx[f].tolist()) for f in ours.mesh().faces()}
    assert ours_faces == {frozenset(f) for f in their_faces}
