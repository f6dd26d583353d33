"""The solid's shells as the print checks see them.

Whether they are closed and consistently oriented (``watertight_problem``), which shell each
face is on and each shell's genus, their volumes (``face_products``) and whether those of one
surface component nest into one wall.

Apart from the wall's own measures (``walls``) because these are the solid's topology and
volume, which ``assembly.preview`` foresees before a build (``expected_shells``).
"""

import numpy as np

from .check_wording import Wording
from .graph import relabel
from .mesh import PolyMesh
from .subdivide import Level
from .thicken import Solid
from .topology import Topology
from .vectors import corner_coordinates, triangle_normals


def expected_shells(topology: Topology) -> list[tuple[int, int]]:
    """Per surface component: (number of shells, genus of each shell). A
    component with a border or a single side thickens to one shell of genus
    1 - χ; a closed two-sided one to an outer and an inner shell of its genus."""
    return [(1, 1 - c.euler) if (c.borders or c.sides == 1) else (2, c.genus)
            for c in topology.components]


def shell_labels(solid: Solid, surface: Level, topology: Topology,
                 expected: list[tuple[int, int]]) -> tuple[np.ndarray, np.ndarray]:
    """Shell of every solid face, as the construction made them: one per
    surface component, two (outer and inner) for a closed two-sided one.
    Returns (label per face, surface component per shell). The genus and
    volume checks catch a construction that went wrong; manifold3d confirms
    the shells are closed."""
    control = surface.control_face[solid.source_face]
    comp = topology.face_component[control]
    two = np.array([count == 2 for count, _ in expected], dtype=bool)
    # the copy as stored of a face wound against its component lies on the inner shell
    inner = (solid.sheet < 0) ^ topology.face_flip[control]
    label, n = relabel(2 * comp + (two[comp] & inner))
    comp_of_shell = np.zeros(n, dtype=np.int64)
    comp_of_shell[label] = comp
    return label, comp_of_shell


def shell_genera(mesh: PolyMesh, label: np.ndarray, n: int) -> np.ndarray:
    """Genus of each closed shell from its Euler characteristic; in a closed
    surface every edge has two corners, so E = corners / 2."""
    corner_label = np.repeat(label, mesh.face_sizes)
    vertex_label = np.zeros(mesh.n_vertices, dtype=np.int64)
    vertex_label[mesh.corner_verts] = corner_label
    v = np.bincount(vertex_label, minlength=n)
    f = np.bincount(label, minlength=n)
    e2 = np.bincount(corner_label, minlength=n)
    return (2 - (v - e2 / 2 + f)) / 2


def shell_structure(solid: Solid, surface: Level, topology: Topology,
                    expected: list[tuple[int, int]]
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``shell_labels`` and the genus of each shell."""
    label, comp_of_shell = shell_labels(solid, surface, topology, expected)
    return label, comp_of_shell, shell_genera(solid.mesh, label, len(comp_of_shell))


def watertight_problem(mesh: PolyMesh) -> str | None:
    """Why the faces of ``mesh`` do not close up into consistently oriented
    shells, or None: the proof is that every directed edge (a, b) occurs
    once and its opposite (b, a) occurs too, so each edge has exactly two
    faces, which run along it in opposite directions."""
    a = mesh.corner_verts.astype(np.int64)
    b = a[mesh.next_corner()]
    n = np.int64(mesh.n_vertices)
    keys = np.sort(a * n + b)
    twice = int(np.count_nonzero(keys[1:] == keys[:-1]))
    if twice:
        return (f"{twice} edges of the solid are used twice in the same direction: its "
                f"faces are not consistently oriented")
    # the keys are distinct now, and so are their opposites: the edges are
    # closed under reversal exactly when both sort alike (a search of each
    # opposite among the keys took ten times as long)
    opposite = np.sort(b * n + a)
    if not np.array_equal(opposite, keys):
        open_edges = len(keys) - len(np.intersect1d(keys, opposite, assume_unique=True))
        return f"{open_edges} edges of the solid have one face only: it is not closed"
    return None


#: faces ``face_products`` works on at a time: a block's triangle corners stay
#: in the cache (at level 3 the whole torus's are 28 MB)
FACE_BLOCK = 16384


def face_products(mesh: PolyMesh, triangles: np.ndarray, block: int | None = None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Per face of ``mesh``, summed over its fan ``triangles`` (in face
    order): twice its vector area (3, F), six times the signed volume it
    spans with the origin, and twice its area; and how many triangles have
    no area. Faces go ``block`` at a time (default ``FACE_BLOCK``)."""
    n_f = mesh.n_faces
    tri_end = np.cumsum(mesh.face_sizes - 2)
    quads = mesh.is_uniform(4)
    columns = [np.ascontiguousarray(mesh.vertices[:, k]) for k in range(3)]
    vector, six, area = np.empty((3, n_f)), np.empty(n_f), np.empty(n_f)
    flat = 0
    size = block or FACE_BLOCK
    for lo in range(0, n_f, size):
        hi = min(lo + size, n_f)
        first = tri_end[lo - 1] if lo else 0
        p = corner_coordinates(mesh.vertices, triangles[first:tri_end[hi - 1]], columns)
        cross, area2 = triangle_normals(p)
        flat += int(np.count_nonzero(area2 == 0))
        volume = p[0][0] * cross[0] + p[0][1] * cross[1] + p[0][2] * cross[2]
        if quads:  # two triangles per face: add neighbours instead of a reduceat
            vector[:, lo:hi] = cross[:, 0::2] + cross[:, 1::2]
            six[lo:hi], area[lo:hi] = volume[0::2] + volume[1::2], area2[0::2] + area2[1::2]
            continue
        starts = np.r_[first, tri_end[lo:hi - 1]] - first
        vector[:, lo:hi] = np.add.reduceat(cross, starts, axis=1)
        six[lo:hi], area[lo:hi] = np.add.reduceat(volume, starts), np.add.reduceat(area2, starts)
    return vector, six, area, flat


def nesting_problem(volumes: np.ndarray, say: Wording = Wording()) -> str | None:
    """Why the shells of one surface component, of these signed volumes, are
    not one wall, or None: the larger shell must enclose positive volume and
    the inner one of a closed two-sided surface, the cavity, negative. A wall
    thicker than the model turns the inner sheet inside out through the
    centre, and it encloses positive volume too (winding number 2)."""
    order = np.argsort(-np.abs(volumes))
    if volumes[order[0]] <= 0:
        return f"is inside out (volume {say.volume(volumes.sum())})"
    if len(volumes) > 1 and volumes[order[1]] >= 0:
        return (f"has an inner shell of positive volume ({say.volume(volumes[order[1]])}), not a "
                f"cavity: the wall is thicker than the model there")
    return None
