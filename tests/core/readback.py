"""An independent check of a written binary STL against the report that
came with it, sharing no code with the core: the file is read back as the
float32 it holds, welded by exact coordinates, and must be a closed
2-manifold (every edge in exactly two triangles, running opposite ways),
which manifold3d accepts, whose shells nest properly (a shell inside an odd
number of others is a cavity, of negative volume; the rest positive) and
whose volume and genus are the report's."""

import numpy as np

_FACET = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])


def read_back(path):
    """(float64 vertices, (T, 3) triangles) of a binary STL, welded exactly."""
    data = path.read_bytes()
    count = int.from_bytes(data[80:84], "little")
    assert len(data) == 84 + 50 * count, "the file's size disagrees with its header"
    points = np.frombuffer(data, dtype=_FACET, count=count, offset=84)["corners"].reshape(-1, 3)
    # +0.0 folds -0.0 onto 0.0, which np.unique would keep apart as bytes
    vertices, index = np.unique(points + np.float32(0.0), axis=0, return_inverse=True)
    return vertices.astype(np.float64), index.reshape(-1, 3)


def _shells(tri, n_vertices):
    """Shell label per triangle (triangles sharing a vertex belong together
    in a closed manifold with no bow-ties, which ``check`` asserts first)."""
    label = np.arange(n_vertices)
    a, b = tri[:, [0, 1, 2]].ravel(), tri[:, [1, 2, 0]].ravel()
    while True:
        lo = np.minimum(label[a], label[b])
        new = label.copy()
        np.minimum.at(new, a, lo)
        np.minimum.at(new, b, lo)
        new = new[new]
        if np.array_equal(new, label):
            break
        label = new
    _, shell = np.unique(label[tri[:, 0]], return_inverse=True)
    return shell.ravel()


def _winding(point, p):
    """Winding number of the closed triangle soup ``p`` (T, 3, 3) around ``point``."""
    r = p - point
    length = np.linalg.norm(r, axis=2)
    a, b, c = r[:, 0], r[:, 1], r[:, 2]
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    dot = {k: np.einsum("ij,ij->i", x, y) for k, (x, y) in
           {"ab": (a, b), "bc": (b, c), "ca": (c, a)}.items()}
    den = (length[:, 0] * length[:, 1] * length[:, 2] + dot["ab"] * length[:, 2]
           + dot["bc"] * length[:, 0] + dot["ca"] * length[:, 1])
    return np.sum(2 * np.arctan2(det, den)) / (4 * np.pi)


def check(path, solid_report):
    """Assert everything the module docstring says; ``solid_report`` is the
    ``solid`` part of the JSON report."""
    import manifold3d

    v, tri = read_back(path)
    assert len(tri) == solid_report["triangles"]
    # every edge twice, once each way: each directed edge once
    directed = np.stack([tri.ravel(), np.roll(tri, -1, axis=1).ravel()], axis=1)
    keys = directed[:, 0] * len(v) + directed[:, 1]
    assert len(np.unique(keys)) == len(keys), "a directed edge appears twice"
    reverse = directed[:, 1] * len(v) + directed[:, 0]
    assert np.isin(reverse, keys).all(), "an edge has one triangle only"
    p = v[tri]
    area2 = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    assert (area2 > 0).all(), "a triangle of zero area"
    m = manifold3d.Manifold(manifold3d.Mesh(vert_properties=v.astype(np.float32),
                                            tri_verts=tri.astype(np.uint32)))
    assert m.status().name == "NoError", m.status().name

    shell = _shells(tri, len(v))
    n = shell.max() + 1
    six = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))
    volumes = np.bincount(shell, weights=six, minlength=n) / 6
    for s in range(n):
        inside = sum(abs(_winding(p[shell == s][0, 0], p[shell == o])) > 0.5
                     for o in range(n) if o != s)
        assert (volumes[s] > 0) == (inside % 2 == 0), \
            f"shell {s} (volume {volumes[s]:.6g}) lies inside {inside} others"
    assert abs(volumes.sum() - solid_report["volume"]) <= 1e-9 * np.abs(six).sum() / 6

    edges = len(keys) // 2
    corner_shell = np.repeat(shell, 3)
    vertex_shell = np.zeros(len(v), dtype=np.int64)
    vertex_shell[tri.ravel()] = corner_shell
    euler = np.bincount(vertex_shell, minlength=n) - np.bincount(corner_shell, minlength=n) / 2 \
        + np.bincount(shell, minlength=n)
    assert len(v) - edges + len(tri) == euler.sum()
    assert int(((2 - euler) / 2).sum()) == solid_report["genus"]
