"""How big a build gets, known before it starts: each level of Catmull-Clark
makes one quad per corner of the last, so the faces grow fourfold, and a
build that cannot fit in memory is refused with the numbers instead of
growing until the machine gives up."""

import os

from .errors import MeshError
from .mesh import PolyMesh

#: peak bytes per face of the last level, measured on a torus at 3 and 4
#: levels (``tests/core/test_budget.py`` holds builds to them)
BYTES_PER_FACE = {"surface": 500, "solid": 2300}


class BudgetError(MeshError):
    element = "face"


#: more levels than this make more faces than any memory holds (4^40 > 10^24)
COUNTED_LEVELS = 40


def surface_faces(mesh: PolyMesh, levels: int) -> float:
    """Faces after ``levels`` steps: the corners, then four times as many a
    step (infinite past ``COUNTED_LEVELS``)."""
    if levels > COUNTED_LEVELS:
        return float("inf")
    return mesh.n_faces if levels == 0 else mesh.n_corners * 4 ** (levels - 1)


def needed(mesh: PolyMesh, levels: int, solid: bool) -> float:
    """Bytes a build of ``mesh`` at ``levels`` needs at its peak, about."""
    return surface_faces(mesh, levels) * BYTES_PER_FACE["solid" if solid else "surface"]


def available() -> int | None:
    """The memory the system has free for a new task, or None if unknown."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check(mesh: PolyMesh, levels: int, solid: bool, limit: int | None = None) -> None:
    """Raise ``BudgetError`` if the build needs more than ``limit`` bytes
    (default: the memory available; no bound where that is unknown)."""
    where = "the limit given"
    if limit is None:
        limit, where = available(), "the memory available"
        if limit is None:
            return
    need = needed(mesh, levels, solid)
    if need > limit:
        raise BudgetError(f"{levels} levels on {mesh.n_faces} faces make "
                          f"{surface_faces(mesh, levels):,} faces and would need about "
                          f"{need / 1e9:.3g} GB, more than {where} ({limit / 1e9:.3g} GB): "
                          f"use fewer levels, or raise --max-memory")
