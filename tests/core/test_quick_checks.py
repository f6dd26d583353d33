"""The checks split in two (issue 13): the quick ones, with our own watertightness
proof, and the slow ones (float32 coincidence, self-intersections) that may run on another
thread; with manifold3d's verdict they are every check, the same as one synchronous build."""

import threading

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.core.checks import finish
from blender_manifold_addon.core.refereeing import judged
from blender_manifold_addon.core.shells import face_products, watertight_problem
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build

from .strategies import any_surfaces
from .surfaces import cube_sphere, fan_and_pentagon, torus, twisted_ring

SURFACES = {"torus": lambda: torus(12, 6), "cube": cube_sphere,
            "moebius": lambda: twisted_ring(1, 16, 2), "annulus": lambda: twisted_ring(2, 16, 2)}
#: those with a border thicken to one shell: turning or dropping whole shells
#: (of a closed surface's two) would leave consistent, closed ones
ONE_SHELL = ["annulus", "moebius"]


def solid_of(name, levels=1):
    return build(SURFACES[name]().mesh, levels, 0.05)


@given(st.sampled_from(sorted(SURFACES)))
@settings(max_examples=6, deadline=None)
def test_a_built_solid_is_proved_watertight_and_manifold3d_agrees(name):
    result = solid_of(name)
    assert watertight_problem(result.solid.mesh) is None
    assert result.report.manifold == "NoError"


@given(st.sampled_from(ONE_SHELL), st.data())
@settings(max_examples=20, deadline=None)
def test_turning_any_faces_over_breaks_the_proof(name, data):
    mesh = solid_of(name).solid.mesh
    turned = data.draw(st.sets(st.integers(0, mesh.n_faces - 1), min_size=1,
                               max_size=mesh.n_faces - 1))
    mask = np.zeros(mesh.n_faces, dtype=bool)
    mask[sorted(turned)] = True
    assert "not consistently oriented" in watertight_problem(mesh.flipped(mask))


@given(st.sampled_from(ONE_SHELL), st.data())
@settings(max_examples=20, deadline=None)
def test_leaving_any_faces_out_opens_the_solid(name, data):
    mesh = solid_of(name).solid.mesh
    gone = data.draw(st.sets(st.integers(0, mesh.n_faces - 1), min_size=1,
                             max_size=mesh.n_faces - 1))
    faces = [f for i, f in enumerate(mesh.faces()) if i not in gone]
    problem = watertight_problem(PolyMesh.from_faces(mesh.vertices, faces))
    assert "is not closed" in problem
    edges = {(f[k], f[(k + 1) % len(f)]) for f in faces for k in range(len(f))}
    alone = sum((b, a) not in edges for a, b in edges)
    assert problem.startswith(f"{alone} edges of the solid have one face only")


@given(st.sampled_from(sorted(SURFACES)), st.integers(0, 2))
@settings(max_examples=9, deadline=None)
def test_quick_and_slow_checks_on_a_thread_make_the_synchronous_report(name, levels):
    mesh = SURFACES[name]().mesh
    whole = build(mesh, levels, 0.05)
    deferred = build(mesh, levels, 0.05, defer_checks=True)
    assert whole.pending is None and deferred.report.pending and not deferred.report.valid
    assert deferred.report.self_intersections["count"] is None
    verdict = []
    worker = threading.Thread(target=lambda: verdict.append(deferred.pending.run()))
    worker.start()
    worker.join()
    done = judged(finish(deferred.report, verdict[0]), deferred.question.answer())
    assert done.as_dict() == whole.report.as_dict()
    assert np.array_equal(done.bad_surface_faces, whole.report.bad_surface_faces)


@given(st.one_of(any_surfaces().map(lambda s: s.mesh), st.just(fan_and_pentagon())),
       st.sampled_from([0, 1]), st.integers(1, 7))
@settings(max_examples=20, deadline=None)
def test_face_products_in_blocks_are_those_of_all_faces_at_once(control, levels, block):
    """Triangles and a pentagon at level 0 (a fan of three), quads after subdividing."""
    mesh = build(control, levels, 0.05, check=False).solid.mesh
    triangles = mesh.triangles(np.int32)
    whole = face_products(mesh, triangles, block=mesh.n_faces)
    blocks = face_products(mesh, triangles, block=block)
    for a, b in zip(whole[:3], blocks[:3]):
        assert np.array_equal(a, b)
    assert whole[3] == blocks[3]
    # twice the vector areas sum to the faces' own, and twice the areas are at least their length
    assert np.allclose(whole[0].T, 2 * mesh.vector_areas(), atol=1e-12)
    assert np.all(whole[2] >= np.linalg.norm(whole[0], axis=0) - 1e-12)
