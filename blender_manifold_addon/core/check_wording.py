"""How the print checks' messages say sizes and places (``Wording``).

Apart from the checks so that a caller that knows more than the core (Blender: the artist's
objects, millimetres; ``services.check_wording``) can word every message its own way, and so
that the quick and the slow checks share one way of saying things.
"""

import numpy as np

from .errors import listing
from .subdivide import Level


class Wording:
    """How check messages say sizes and places. This one says them as the core
    knows them: in model units, at indices of the subdivided surface (the last
    level, not the input's); a caller that knows more (Blender: the artist's
    objects, millimetres) passes its own. ``surface`` is a ``subdivide.Level``.
    The slow checks word theirs on the thread they run on."""

    def length(self, value: float) -> str:
        return f"{value:.4g}"

    def volume(self, value: float) -> str:
        return f"{value:.6g}"

    def vertex(self, surface: Level, vertex: int) -> str:
        return f"subdivided-surface vertex {vertex}"

    def faces(self, surface: Level, faces: np.ndarray) -> str:
        return f"subdivided-surface faces {listing(np.unique(faces))}"
