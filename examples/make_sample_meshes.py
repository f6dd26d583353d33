"""Writes the sample control meshes in this folder (run from the repository root:
``python examples/make_sample_meshes.py``). Sizes are in millimetres.

- trefoil_band.obj: a ribbon with three half-twists around a circle: single-sided,
  one border loop that is a trefoil knot (χ = 0, genus 1 as a non-orientable surface).
"""

import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))  # run as a script from a checkout

from blender_manifold_addon.core.io import write_obj  # noqa: E402
from blender_manifold_addon.core.mesh import PolyMesh  # noqa: E402


def twisted_band(half_twists, around, across, radius, width):
    points, faces = [], []
    n = across + 1
    for i in range(around):
        t = 2 * math.pi * i / around
        a = half_twists * t / 2
        for j in range(n):
            s = width * (j / across - 0.5)
            r = radius + s * math.cos(a)
            # a gentle wave along the way keeps it from looking machined
            points.append((r * math.cos(t), r * math.sin(t),
                           s * math.sin(a) + 0.15 * radius * math.sin(3 * t)))
    for i in range(around):
        for j in range(across):
            if i + 1 < around:
                faces.append([i * n + j, (i + 1) * n + j, (i + 1) * n + j + 1, i * n + j + 1])
            else:
                flip = half_twists % 2
                k0, k1 = (across - j, across - j - 1) if flip else (j, j + 1)
                faces.append([i * n + j, k0, k1, i * n + j + 1])
    return PolyMesh.from_faces(points, faces)


if __name__ == "__main__":
    write_obj(HERE / "trefoil_band.obj", twisted_band(3, 36, 3, 30.0, 18.0))
