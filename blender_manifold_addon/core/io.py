"""Reading and writing OBJ and STL, with numpy and the standard library only.

The OBJ reader handles a whole file as one byte array: tokens, lines, keywords
and numbers are found by whole-array operations, so Python never loops over
lines or tokens (a million faces read in a second or two). Every writer goes
through ``outputs``, so a failed export never leaves a truncated file or
destroys the previous one.
"""

import functools
import itertools
import os
import re
from collections.abc import Callable
from typing import BinaryIO

import numpy as np

from .mesh import PolyMesh
from .outputs import atomic_write

__all__ = ["MeshFileError", "ObjParseError", "StlParseError", "atomic_write",
           "read_obj", "write_obj", "obj_writer", "read_stl", "write_stl", "stl_writer"]


class MeshFileError(ValueError):
    """A mesh file that cannot be read. ``path`` names the file; ``line`` is the
    1-based physical line for text formats (``None`` when it does not apply)."""

    def __init__(self, path: str, problem: str, line: int | None = None):
        self.path, self.problem, self.line = path, problem, line
        where = path if line is None else f"{path}, line {line}"
        super().__init__(f"{where}: {problem}")


class ObjParseError(MeshFileError):
    pass


class StlParseError(MeshFileError):
    pass


# ---------------------------------------------------------------- writing

_CHUNK = 1 << 16  # lines formatted per string, to bound memory on huge meshes


def _write_lines(f, formats, values, offsets):
    """Write line ``i`` as ``formats[i] % tuple(values[offsets[i]:offsets[i + 1]])``.

    One ``%`` over a whole chunk keeps the formatting loop in C."""
    for s in range(0, len(formats), _CHUNK):
        e = min(s + _CHUNK, len(formats))
        text = "".join(formats[s:e]) % tuple(values[offsets[s]:offsets[e]].tolist())
        f.write(text.encode("ascii"))


@functools.lru_cache(maxsize=None)
def _face_format(size):
    return "f" + " %d" * size + "\n"


def write_obj(path: str | os.PathLike, mesh: PolyMesh) -> None:
    """Write ``mesh`` as OBJ (see ``obj_writer``)."""
    atomic_write(path, obj_writer(mesh))


def obj_writer(mesh: PolyMesh) -> Callable[[BinaryIO], None]:
    """``write(binary file)`` of ``mesh`` as OBJ: ``v`` lines in ``repr``
    precision, so float64 coordinates read back bit for bit, and 1-based
    ``f`` lines, n-gons kept."""
    def write(f):
        f.write(b"# written by blender_manifold_addon\n")
        n_vertices = mesh.n_vertices
        _write_lines(f, ["v %r %r %r\n"] * n_vertices, mesh.vertices.ravel(),
                     np.arange(n_vertices + 1) * 3)
        _write_lines(f, list(map(_face_format, mesh.face_sizes.tolist())),
                     mesh.corner_verts + 1, mesh.face_offsets)
    return write


_STL_FACET = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)),
                       ("attribute", "<u2")])
# must not start with "solid", which would make it look like ASCII STL
_STL_HEADER = b"binary STL written by blender_manifold_addon".ljust(80, b" ")
_ASCII_FACET = ("  facet normal %.9g %.9g %.9g\n    outer loop\n"
                + "      vertex %.9g %.9g %.9g\n" * 3 + "    endloop\n  endfacet\n")


def _stl_facets(mesh):
    """Fan-triangulate: corner positions ``(T, 3, 3)`` and unit normals ``(T, 3)``
    by the right-hand rule over the winding, zero for degenerate triangles."""
    corners = mesh.vertices[mesh.triangles()]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    np.divide(normals, length, out=normals, where=length > 0)
    return corners, normals


def write_stl(path: str | os.PathLike, mesh: PolyMesh, ascii: bool = False) -> None:
    """Write ``mesh`` as STL (see ``stl_writer``)."""
    atomic_write(path, stl_writer(mesh, ascii))


def stl_writer(mesh: PolyMesh, ascii: bool = False) -> Callable[[BinaryIO], None]:
    """``write(binary file)`` of ``mesh`` as STL, binary unless ``ascii``;
    n-gons are fan-triangulated."""
    corners, normals = _stl_facets(mesh)
    if ascii:
        # %.9g of a float32 reads back to the same float32
        rows = np.concatenate([normals, corners.reshape(-1, 9)], axis=1).astype(np.float32)

        def write(f):
            f.write(b"solid mesh\n")
            _write_lines(f, [_ASCII_FACET] * len(rows), rows.ravel(),
                         np.arange(len(rows) + 1) * 12)
            f.write(b"endsolid mesh\n")
    else:
        if len(corners) >= 2 ** 32:
            raise ValueError(f"binary STL holds at most 2**32 - 1 triangles, not {len(corners)}")
        facets = np.zeros(len(corners), dtype=_STL_FACET)
        facets["normal"] = normals
        facets["corners"] = corners

        def write(f):
            f.write(_STL_HEADER)
            f.write(np.array(len(facets), dtype="<u4").tobytes())
            facets.tofile(f)
    return write


# ---------------------------------------------------------------- STL reading

_ASCII_VERTEX = re.compile(rb"\bvertex\s+(\S+)\s+(\S+)\s+(\S+)")


def read_stl(path: str | os.PathLike) -> PolyMesh:
    """Read binary or ASCII STL into a ``PolyMesh`` of triangles.

    Corners with exactly equal coordinates become one vertex, so neighbouring
    triangles share vertices. Coordinates are single precision in both
    flavours (STL's own precision), so binary and ASCII files weld alike."""
    path = os.fspath(path)
    with open(path, "rb") as f:
        data = f.read()
    # the size test comes first: binary headers may start with "solid" too; and
    # binary facets end in (mostly zero) attribute bytes, which text never has
    count = int.from_bytes(data[80:84], "little")
    if len(data) >= 84 and len(data) == 84 + _STL_FACET.itemsize * count:
        points = np.frombuffer(data, dtype=_STL_FACET, count=count, offset=84)["corners"]
    elif data.lstrip()[:5] == b"solid" and b"\0" not in data:
        points = _ascii_stl_points(data, path)
    else:
        raise StlParseError(path, f"not ASCII STL, and as binary STL its header announces "
                                  f"{count} triangles ({84 + _STL_FACET.itemsize * count} "
                                  f"bytes) but the file has {len(data)} bytes")
    vertices, corner_verts = _weld(points.reshape(-1, 3))
    return PolyMesh(vertices, corner_verts, np.arange(len(points) + 1) * 3)


def _ascii_stl_points(data, path):
    words = [w for m in _ASCII_VERTEX.findall(data) for w in m]
    try:
        points = np.array(words, dtype=np.float64)
    except ValueError:
        bad = _first_non_float(words)
        m = next(itertools.islice(_ASCII_VERTEX.finditer(data), bad // 3, None))
        raise StlParseError(path, f"bad number {words[bad].decode(errors='replace')!r}",
                            data.count(b"\n", 0, m.start()) + 1) from None
    if len(points) % 9:
        raise StlParseError(path, f"{len(points) // 3} vertices do not make whole triangles")
    return points.astype(np.float32).reshape(-1, 3, 3)


def _weld(points):
    """Merge equal points; returns ``(unique points, index of each input point)``.

    Sorting with ``lexsort`` compares values, so -0.0 and 0.0 merge (a byte-wise
    ``np.unique(axis=0)`` would keep them apart, and is several times slower)."""
    order = np.lexsort(points.T[::-1])
    ordered = points[order]
    starts = np.ones(len(points), dtype=bool)
    np.any(ordered[1:] != ordered[:-1], axis=1, out=starts[1:])
    inverse = np.empty(len(points), dtype=np.int64)
    inverse[order] = np.cumsum(starts) - 1
    return ordered[starts].astype(np.float64), inverse


# ---------------------------------------------------------------- OBJ reading

_SPACE, _NL, _CR, _HASH, _SLASH, _BACKSLASH, _PLUS, _MINUS, _ZERO, _NINE = b" \n\r#/\\+-09"
_V, _F = b"vf"
_MAX_DIGITS = 18  # any 18-digit number fits int64, so parsing cannot overflow
_NOT_DIGIT_OR_SPACE = np.ones(256, dtype=bool)
_NOT_DIGIT_OR_SPACE[[_SPACE, *range(_ZERO, _NINE + 1)]] = False


def read_obj(path: str | os.PathLike) -> PolyMesh:
    """Read the vertices and faces of an OBJ file into one ``PolyMesh``.

    Understands ``v x y z [w | r g b]`` and ``f`` with ``v``, ``v/vt``,
    ``v//vn`` and ``v/vt/vn`` corners, negative (relative) indices, n-gons,
    ``#`` comments, and lines continued by a trailing backslash; all other
    statements are ignored and all objects and groups are merged. Positive
    indices may refer to vertices defined later in the file. Faces with fewer
    than three corners are kept for validation to report.

    Raises ``ObjParseError`` naming the file and physical line of the first
    problem found."""
    path = os.fspath(path)
    with open(path, "rb") as f:
        data = f.read()
    return _parse_obj(data.removeprefix(b"\xef\xbb\xbf"), path)


def _parse_obj(data, path):
    # Sentinel newlines at both ends put every line between two newlines, and
    # make "newlines before position p" the 1-based physical line of p.
    buf = np.empty(len(data) + 2, dtype=np.uint8)
    buf[0] = buf[-1] = _NL
    buf[1:-1] = np.frombuffer(data, dtype=np.uint8)
    newlines = np.flatnonzero(buf == _NL)

    def error(pos, problem):
        return ObjParseError(path, problem, int(np.searchsorted(newlines, pos)))

    ends = _splice_continuations(buf, newlines)
    _blank_comments(buf, ends)

    # bytes up to the space (tab, CR, LF, control characters) separate tokens
    solid = buf > _SPACE
    edges = np.flatnonzero(solid[1:] != solid[:-1]) + 1
    tok_start, tok_end = edges[0::2], edges[1::2]
    # logical line i lies between ends[i] and ends[i + 1]
    before = np.searchsorted(tok_start, ends)
    first, count = before[:-1], np.diff(before)

    lines = np.flatnonzero(count > 0)
    keyword = first[lines]
    one_letter = np.where(tok_end[keyword] - tok_start[keyword] == 1, buf[tok_start[keyword]], 0)
    v_lines, f_lines = lines[one_letter == _V], lines[one_letter == _F]

    short = v_lines[count[v_lines] < 4]
    if short.size:
        raise error(tok_start[first[short[0]]], "a vertex needs x, y and z coordinates")
    coord = (first[v_lines, None] + np.arange(1, 4)).ravel()
    words = np.where(_range_mask(len(buf), tok_start[coord], tok_end[coord]), buf,
                     _SPACE).tobytes().split()
    try:
        vertices = np.array(words, dtype=np.float64).reshape(-1, 3)
    except ValueError:
        bad = _first_non_float(words)
        raise error(tok_start[coord[bad]],
                    f"bad number {words[bad].decode(errors='replace')!r}") from None

    sizes = count[f_lines] - 1
    corner = _ranges(first[f_lines] + 1, first[f_lines] + count[f_lines])
    start = tok_start[corner]
    # the vertex index is the part of v/vt/vn before the first slash
    slashes = np.append(np.flatnonzero(buf == _SLASH), len(buf))
    stop = np.minimum(tok_end[corner], slashes[np.searchsorted(slashes, start)])
    text = np.where(_range_mask(len(buf), start, stop), buf, _SPACE)
    bad = _malformed_ints(buf, start, stop, text)
    if bad.size:
        i = bad[0]
        token = bytes(buf[start[i]:tok_end[corner[i]]]).decode(errors="replace")
        raise error(start[i], f"bad vertex index {token!r}")
    # validated, so np.fromstring parses them exactly, in C; count= also makes an
    # empty list parse as empty rather than as [0]
    raw = np.fromstring(text.tobytes(), dtype=np.int64, sep=" ", count=len(start))

    # a negative index counts back from the last vertex defined before its face
    defined = np.repeat(np.searchsorted(v_lines, f_lines), sizes)
    index = np.where(raw < 0, raw + defined, raw - 1)
    bad = np.flatnonzero((index < 0) | (index >= len(vertices)))  # 0 becomes -1
    if bad.size:
        i = bad[0]
        if raw[i] == 0:
            problem = "vertex index 0 (OBJ counts from 1)"
        elif raw[i] < 0:
            problem = f"vertex index {raw[i]} reaches before the first vertex " \
                      f"({defined[i]} defined so far)"
        else:
            problem = f"vertex index {raw[i]} is out of range (the file has {len(vertices)})"
        raise error(start[i], problem)
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    return PolyMesh(vertices, index, offsets)


def _splice_continuations(buf, newlines):
    """Join lines ending in a backslash (before LF or CRLF) with the next one:
    blank the backslash and return the newlines that still end a line."""
    backslash = np.flatnonzero(buf == _BACKSLASH)
    newline = backslash + 1 + (buf[backslash + 1] == _CR)
    spliced = (buf[newline] == _NL) & (newline < len(buf) - 1)  # keep the closing sentinel
    buf[backslash[spliced]] = _SPACE
    return np.setdiff1d(newlines, newline[spliced], assume_unique=True)


def _blank_comments(buf, ends):
    """Blank each line from its first '#' on."""
    hashes = np.flatnonzero(buf == _HASH)
    line = np.searchsorted(ends, hashes)
    first = np.ones(len(hashes), dtype=bool)
    np.not_equal(line[1:], line[:-1], out=first[1:])
    buf[_ranges(hashes[first], ends[line[first]])] = _SPACE


def _malformed_ints(buf, start, stop, text):
    """Indices ``i`` where ``buf[start[i]:stop[i]]`` is not an optional sign and
    1 to 18 digits; ``text`` is ``buf`` with everything outside the ranges blanked."""
    signed = (buf[start] == _PLUS) | (buf[start] == _MINUS)
    n_digits = stop - start - signed
    bad = (n_digits < 1) | (n_digits > _MAX_DIGITS)
    odd = np.flatnonzero(_NOT_DIGIT_OR_SPACE[text])
    owner = np.searchsorted(start, odd, side="right") - 1
    bad[owner[~(signed[owner] & (odd == start[owner]))]] = True
    return np.flatnonzero(bad)


def _range_mask(n, start, stop):
    """Boolean mask of length ``n``, true inside the sorted, disjoint ranges
    ``[start[i], stop[i])``: runs alternate gap, range, gap, ..., gap."""
    bounds = np.concatenate([[0], np.stack([start, stop], axis=1).ravel(), [n]])
    alternate = np.arange(len(bounds) - 1) % 2 == 1
    return np.repeat(alternate, np.diff(bounds))


def _ranges(start, stop):
    """Concatenation of ``arange(start[i], stop[i])`` over all ``i``."""
    length = stop - start
    shift = np.repeat(start - (np.cumsum(length) - length), length)
    return np.arange(int(length.sum()), dtype=np.int64) + shift


def _first_non_float(words):
    """Index of the first word ``float()`` rejects (numpy rejected one of them)."""
    for i, word in enumerate(words):
        try:
            float(word)
        except ValueError:
            return i
    raise AssertionError("numpy and float() disagree")  # unreachable: same parser
