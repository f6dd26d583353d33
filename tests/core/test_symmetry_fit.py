"""Measuring a symmetry on a solid (``tests/core/symmetry_fit.py``): a shape
meshed differently keeps its symmetry, a misplaced part breaks it, and the
elements are said in words."""

import numpy as np

from blender_manifold_addon.assembly import symmetry
from tests.core import symmetry_fit as fit


def test_a_misplaced_part_breaks_a_symmetry_and_a_remeshed_one_does_not():
    """A mirror-symmetric pair of bumpy sheets: the mirror holds; meshing one
    half with its rows shifted along the surface keeps it; moving one bump
    breaks it, and the failure says which element and how far."""
    n = 40
    u, v = np.meshgrid(np.linspace(0.1, 1.0, n), np.linspace(-0.5, 0.5, n), indexing="ij")

    def sheet(u, v):
        return np.stack([u, v, 0.1 * np.sin(4 * u) * np.cos(3 * v + 0.4)], axis=-1).reshape(-1, 3)

    quads = np.array([[i * n + j, (i + 1) * n + j, (i + 1) * n + j + 1, i * n + j + 1]
                      for i in range(n - 1) for j in range(n - 1)])
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])

    def pair(other):
        mirrored = other * (-1, 1, 1)
        return fit.Solid(np.vstack([sheet(u, v), mirrored]), np.vstack([tris, tris + n * n]))

    mirror = symmetry.elements("Cs")[1]
    assert pair(sheet(u, v)).misfit(mirror).holds
    # the same surface with other vertices: rows shifted by a third of a row
    shifted = sheet(u + (0.9 / (n - 1)) / 3 * (u < 1.0), v)
    assert pair(shifted).misfit(mirror).holds
    bumped = sheet(u, v)
    bumped[:, 2] += 0.2 * np.exp(-((bumped[:, 0] - 0.5) ** 2 + bumped[:, 1] ** 2) / 0.04)
    broken = pair(bumped)
    assert not broken.misfit(mirror).holds
    assert broken.largest_group() == "C1"
    (miss,) = broken.failing("Cs")
    assert miss.describe().startswith("the mirror across (1.00, 0.00, 0.00): median")


def test_elements_are_described_in_words():
    r = symmetry.rotation
    assert fit.describe(r((0, 0, 1), np.pi / 2)) == "turn by 90° about (0.00, 0.00, 1.00)"
    assert fit.describe(-np.eye(3)) == "the inversion"
    assert fit.describe(symmetry.mirror((0, 1, 0))) == "the mirror across (0.00, 1.00, 0.00)"
    s4 = symmetry.mirror((0, 0, 1)) @ r((0, 0, 1), np.pi / 2)
    assert fit.describe(s4) == "rotoreflection by 90° about (0.00, 0.00, 1.00)"
