"""A seeded, smooth, bounded random field over space (no bpy), for jitter.

Each channel is a blend of a few plane waves with random directions, phases
and wavelengths of the order of ``scale``: its values lie in [-1, 1] and
change by at most 2π·1.5/scale per unit of distance, so points close
together (neighbouring features of one sculpture) get nearly the same
values, and points far apart (a feature and its symmetry copy) unrelated
ones. The same seed gives the same field, bit for bit.
"""

import numpy as np

#: plane waves per channel
MODES = 4
#: wavelengths lie between scale/1.5 and scale/0.5
FREQUENCIES = (0.5, 1.5)


class SmoothField:
    """``field(points)`` → (n, channels) values in [-1, 1]."""

    def __init__(self, seed: tuple[int, ...], channels: int, scale: float):
        rng = np.random.default_rng(list(seed))
        directions = rng.normal(size=(channels, MODES, 3))
        directions /= np.linalg.norm(directions, axis=2, keepdims=True)
        frequency = rng.uniform(*FREQUENCIES, (channels, MODES)) * 2.0 * np.pi / scale
        self.waves = directions * frequency[..., None]
        self.phase = rng.uniform(0.0, 2.0 * np.pi, (channels, MODES))
        weight = rng.uniform(0.5, 1.0, (channels, MODES))
        self.weight = weight / weight.sum(axis=1, keepdims=True)

    def __call__(self, points: np.ndarray) -> np.ndarray:
        points = np.atleast_2d(np.asarray(points, dtype=np.float64))
        angle = np.einsum("nd,cmd->ncm", points, self.waves) + self.phase
        return np.einsum("ncm,cm->nc", np.sin(angle), self.weight)
