"""manifold3d takes a solid's shells one at a time (issue 13: its memory is
that of the largest shell): the pieces are the whole, its verdict is the
whole's, and shells that touch go in whole."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.core.refereeing import manifold_status, shell_pieces
from blender_manifold_addon.core.referee import in_process
from blender_manifold_addon.core.pipeline import build

from . import surfaces
from .strategies import any_surfaces

#: surfaces of every kind, and one of three closed components: six shells
SOLIDS = st.one_of(any_surfaces(), st.just(surfaces.union(
    surfaces.torus(8, 5), surfaces.union(surfaces.torus(9, 4), surfaces.cube_sphere(),
                                         shift=(0.0, 0.0, 10.0)))))


def slow_checks(surface):
    return build(surface.mesh, 1, 0.05, defer_checks=True).pending


def renumbered(slow, seed):
    """The solid's points, triangles and their shells, with the vertices
    renumbered and the triangles shuffled."""
    rng = np.random.default_rng(seed)
    points = np.asarray(slow.solid.mesh.vertices, dtype=np.float32)
    shell = np.repeat(slow.shell, slow.solid.mesh.face_sizes - 2)
    new = rng.permutation(len(points))
    order = rng.permutation(len(slow.triangles))
    moved = np.empty_like(points)
    moved[new] = points
    return moved, new[slow.triangles][order].astype(np.int32), shell[order]


def rows(triangles):
    return sorted(map(tuple, np.asarray(triangles).tolist()))


@settings(max_examples=30, deadline=None)
@given(SOLIDS, st.integers(0, 2 ** 32 - 1))
def test_the_pieces_are_the_shells_and_together_the_whole(surface, seed):
    points, triangles, shell = renumbered(slow_checks(surface), seed)
    pieces = [(np.arange(len(points))[v], t)  # the whole's vertices are a slice
              for v, t in shell_pieces(len(points), triangles, shell)]
    assert len(pieces) == len(np.unique(shell))
    seen = np.concatenate([vertices for vertices, _ in pieces])
    assert len(seen) == len(np.unique(seen)) == len(np.unique(triangles))
    for vertices, local in pieces:
        # every vertex of a piece is on one of its triangles
        assert np.array_equal(np.unique(local), np.arange(len(vertices)))
    assert rows(np.concatenate([v[t] for v, t in pieces])) == rows(triangles)
    assert manifold_status(points, triangles, None, lambda: shell) == "NoError" \
        == in_process(points, triangles)


@settings(max_examples=30, deadline=None)
@given(SOLIDS, st.data())
def test_a_hole_in_any_shell_is_found(surface, data):
    points, triangles, shell = renumbered(slow_checks(surface), data.draw(st.integers(0, 99)))
    broken = data.draw(st.sampled_from(sorted(set(shell.tolist()))), label="shell")
    drop = data.draw(st.sampled_from(np.flatnonzero(shell == broken).tolist()), label="triangle")
    triangles, shell = np.delete(triangles, drop, axis=0), np.delete(shell, drop)
    status = manifold_status(points, triangles, None, lambda: shell)
    assert status != "NoError"
    assert status == in_process(points, triangles)


@settings(max_examples=30, deadline=None)
@given(SOLIDS, st.data())
def test_shells_that_share_a_vertex_go_to_manifold3d_whole(surface, data):
    points, triangles, shell = renumbered(slow_checks(surface), data.draw(st.integers(0, 99)))
    labels = sorted(set(shell.tolist()))
    if len(labels) < 2:
        return
    a, b = data.draw(st.permutations(labels), label="shells")[:2]
    into = data.draw(st.sampled_from(np.flatnonzero(shell == b).tolist()), label="triangle")
    corner = data.draw(st.integers(0, 2), label="corner")
    triangles = triangles.copy()
    triangles[into, corner] = triangles[np.flatnonzero(shell == a)[0], 0]
    (vertices, local), = shell_pieces(len(points), triangles, shell)
    assert np.array_equal(np.asarray(points[vertices])[local], points[triangles])
    assert manifold_status(points, triangles, None, lambda: shell) \
        == in_process(points, triangles)
