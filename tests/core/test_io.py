"""OBJ and STL reading and writing, and the atomic write every writer uses."""

import os
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blender_manifold_addon.core.io import (MeshFileError, ObjParseError, StlParseError,
                                            atomic_write, read_obj, read_stl, write_obj,
                                            write_stl)
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.outputs import OutputPathError

# tmp_path is shared by the examples of one test; each example overwrites its files
SETTINGS = settings(deadline=None, max_examples=60,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])

# the layout the STL format prescribes, spelled out here independently of io.py
STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attr", "<u2")])


@st.composite
def meshes(draw, coords=st.floats(allow_nan=False, allow_infinity=False), max_vertices=12):
    """Arbitrary n-gon meshes (3 to 8 corners; no topology implied)."""
    n = draw(st.integers(1, max_vertices))
    vertices = draw(st.lists(st.tuples(coords, coords, coords), min_size=n, max_size=n))
    faces = draw(st.lists(st.lists(st.integers(0, n - 1), min_size=3, max_size=8), max_size=10))
    return PolyMesh.from_faces(np.array(vertices, dtype=np.float64).reshape(-1, 3), faces)


def assert_same_mesh(got, expected):
    assert got.vertices.shape == expected.vertices.shape
    # bytes, not values: -0.0 must stay -0.0
    assert got.vertices.tobytes() == expected.vertices.tobytes()
    assert got.corner_verts.tolist() == expected.corner_verts.tolist()
    assert got.face_offsets.tolist() == expected.face_offsets.tolist()


def parse(tmp_path, text):
    path = tmp_path / "in.obj"
    path.write_bytes(text.encode())
    return read_obj(path)


# ---------------------------------------------------------------- OBJ

@SETTINGS
@given(mesh=meshes())
def test_obj_round_trip_is_exact(tmp_path, mesh):
    path = tmp_path / "mesh.obj"
    write_obj(path, mesh)
    assert_same_mesh(read_obj(path), mesh)


TRIANGLE_AND_QUAD = PolyMesh.from_faces(
    np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], dtype=np.float64),
    [[0, 1, 2, 3], [0, 1, 4]])
VERTEX_LINES = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"


@pytest.mark.parametrize("corner", ["{i}", "{i}/7", "{i}//3", "{i}/7/3", "{r}", "{r}/7/3",
                                    "{r}//3"])
def test_all_index_forms_give_the_same_mesh(tmp_path, corner):
    def face(indices):
        n = TRIANGLE_AND_QUAD.n_vertices
        return "f " + " ".join(corner.format(i=i + 1, r=i - n) for i in indices) + "\n"
    text = VERTEX_LINES + "vt 0 0\nvn 0 0 1\n" + "".join(map(face, TRIANGLE_AND_QUAD.faces()))
    assert_same_mesh(parse(tmp_path, text), TRIANGLE_AND_QUAD)


def test_negative_indices_count_back_from_the_face(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 0 0\nv 6 0 0\nv 5 1 0\nf -3 -2 -1 -4\n"
    assert parse(tmp_path, text).faces() == [[0, 1, 2], [3, 4, 5, 2]]


def test_comments_continuations_and_other_statements(tmp_path):
    text = ("# exported by hand\r\n"
            "mtllib parts.mtl\n"
            "o first\n"
            "   v 0 0 0   # trailing comment\n"
            "v\t1 0 0 1.0\n"                      # w ignored
            "v 0 1 \\\n"                          # continued vertex line
            "  0 0.5 0.5 0.5\n"                   # vertex colours ignored
            "vt 0.5 0.5\nvn 0 0 1\ns off\nusemtl steel\n\n"
            "f 1 2 3#comment without a space\n"
            "g second\n"
            "v 0 0 1\r\n"
            "l 1 4\n"
            "f 1 \\\r\n"                          # CRLF continuation
            "2 \\\n"
            "  4\n"
            "# a comment ending in a backslash continues too \\\n"
            "f 9 9 9\n"
            "o third\n"
            "f 2 3 4")                            # no final newline
    mesh = parse(tmp_path, text)
    assert mesh.vertices.tolist() == [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    assert mesh.faces() == [[0, 1, 2], [0, 1, 3], [1, 2, 3]]


def test_faces_with_fewer_than_three_corners_are_kept(tmp_path):
    mesh = parse(tmp_path, "v 0 0 0\nv 1 0 0\nf 1 2\nf 2\nf\n")
    assert mesh.faces() == [[0, 1], [1], []]


@pytest.mark.parametrize("text", ["", "\n\n", "# nothing here\n", "\ufeff", "o empty\r\n"])
def test_files_without_geometry_give_an_empty_mesh(tmp_path, text):
    mesh = parse(tmp_path, text)
    assert (mesh.n_vertices, mesh.n_faces) == (0, 0)
    assert mesh.vertices.shape == (0, 3)


def test_backslash_at_the_very_end(tmp_path):
    assert parse(tmp_path, "v 0 0 0\nv 1 2 3 \\").vertices.tolist() == [[0, 0, 0], [1, 2, 3]]


def test_byte_order_mark_is_skipped(tmp_path):
    assert parse(tmp_path, "\ufeffv 1 2 3\n").vertices.tolist() == [[1, 2, 3]]


TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"


@pytest.mark.parametrize("text, line, fragment", [
    ("v 1 2 x\n", 1, "bad number 'x'"),
    ("v 0 0 0\nv 1,5 0 0\n", 2, "bad number '1,5'"),
    ("v 0 0 0\nv 1 2\n", 2, "x, y and z"),
    (TRI + "f 1 2 0\n", 4, "index 0"),
    (TRI + "f 1 2 4\n", 4, "index 4 is out of range"),
    ("v 0 0 0\nf 1 -2 -1\n" + TRI, 2, "index -2 reaches before the first vertex (1 defined"),
    (TRI + "f 1 2 3\nf 1 2.5 3\n", 5, "bad vertex index '2.5'"),
    (TRI + "f x/1 2 3\n", 4, "bad vertex index 'x/1'"),
    (TRI + "f /1 2 3\n", 4, "bad vertex index '/1'"),
    (TRI + "f 1 - 3\n", 4, "bad vertex index '-'"),
    (TRI + "f 1 2 3-1\n", 4, "bad vertex index '3-1'"),
    (TRI + "f 1 2 99999999999999999999\n", 4, "bad vertex index"),
    ("v 0 0 \\\n0\r\n# f 1 2 9\r\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n 4\n", 7, "index 4"),
])
def test_parse_errors_name_file_and_line(tmp_path, text, line, fragment):
    with pytest.raises(ObjParseError) as caught:
        parse(tmp_path, text)
    err = caught.value
    assert isinstance(err, ValueError) and isinstance(err, MeshFileError)
    assert err.line == line
    assert str(err).startswith(f"{tmp_path / 'in.obj'}, line {line}: ")
    assert fragment in str(err)


JUNK = ["vt 0.5 0.25", "vn 0 0 1", "vp 0.5", "o part", "g left right", "s 1", "usemtl steel",
        "mtllib a b.mtl", "l 1 2", "# comment", "", "  \t "]


@st.composite
def obj_texts(draw):
    """A mesh and an OBJ text for it in a random but legal style: index forms,
    relative indices, interleaved vertices and faces, whitespace, CRLF,
    comments, continuations and statements the reader ignores."""
    mesh = draw(meshes())
    off = mesh.face_offsets  # not mesh.faces(): that gives [[]] for no faces
    n, faces = mesh.n_vertices, [mesh.corner_verts[a:b].tolist() for a, b in zip(off, off[1:])]
    eol = draw(st.sampled_from(["\n", "\r\n"]))
    gap = st.sampled_from([" ", "\t", "   ", f" \\{eol}", f"\\{eol}  "])

    def corner(i, defined):
        relative = i < defined and draw(st.booleans())
        index = i - defined if relative else i + 1
        return draw(st.sampled_from(["{}", "{}/5", "{}//2", "{}/5/2"])).format(index)

    def line(tokens):
        text = draw(st.sampled_from(["", " ", "\t"])) + tokens[0]
        for token in tokens[1:]:
            text += draw(gap) + token
        return text + draw(st.sampled_from(["", "  ", " # note", "#note"]))

    # vertices defined before each face; non-decreasing keeps the face order
    defined = sorted(draw(st.lists(st.integers(0, n), min_size=len(faces), max_size=len(faces))))
    statements = []
    for k in range(n + 1):
        statements += [["f"] + [corner(i, k) for i in face]
                       for face, d in zip(faces, defined) if d == k]
        if k < n:
            extra = draw(st.sampled_from([[], ["1"], ["0.5", "0.25", "1"]]))
            statements.append(["v"] + [repr(x) for x in mesh.vertices[k].tolist()] + extra)
    lines = []
    for tokens in statements:
        lines += draw(st.lists(st.sampled_from(JUNK), max_size=2)) + [line(tokens)]
    return eol.join(lines) + draw(st.sampled_from(["", eol])), mesh


@SETTINGS
@given(case=obj_texts())
def test_any_legal_obj_style_parses_to_its_mesh(tmp_path, case):
    text, mesh = case
    assert_same_mesh(parse(tmp_path, text), mesh)


# ---------------------------------------------------------------- STL

def stl_records(path):
    data = path.read_bytes()
    count = int.from_bytes(data[80:84], "little")
    assert len(data) == 84 + 50 * count
    return np.frombuffer(data, dtype=STL_RECORD, offset=84)


def ascii_normals(path):
    rows = re.findall(r"facet normal (\S+) (\S+) (\S+)", path.read_text())
    return np.array(rows, dtype=np.float64).reshape(-1, 3)


def file_normals(path, ascii):
    return ascii_normals(path) if ascii else stl_records(path)["normal"].astype(np.float64)


small = st.floats(-1000, 1000, width=32)


@SETTINGS
@given(mesh=meshes(coords=st.floats(allow_nan=False, allow_infinity=False, width=32)),
       ascii=st.booleans())
def test_stl_round_trip_keeps_every_triangle_in_float32(tmp_path, mesh, ascii):
    path = tmp_path / "mesh.stl"
    write_stl(path, mesh, ascii=ascii)
    got = read_stl(path)
    expected = mesh.vertices[mesh.triangles()].astype(np.float32)
    assert got.is_uniform(3) and got.n_faces == len(expected)
    assert np.array_equal(got.vertices[got.triangles()], expected)
    # welded: one vertex per distinct position
    assert len(np.unique(got.vertices, axis=0)) == got.n_vertices


@pytest.mark.parametrize("ascii", [False, True])
def test_stl_normals_of_known_triangles(tmp_path, ascii):
    vertices = np.array([[0, 0, 0], [2, 0, 0], [0, 3, 0], [4, 0, 0]], dtype=np.float64)
    mesh = PolyMesh.from_faces(vertices, [[0, 1, 2], [0, 2, 1], [0, 1, 3]])
    path = tmp_path / "t.stl"
    write_stl(path, mesh, ascii=ascii)
    assert file_normals(path, ascii).tolist() == [[0, 0, 1], [0, 0, -1], [0, 0, 0]]


@SETTINGS
@given(mesh=meshes(coords=small), ascii=st.booleans())
def test_stl_normals_follow_the_winding(tmp_path, mesh, ascii):
    path = tmp_path / "mesh.stl"
    write_stl(path, mesh, ascii=ascii)
    normals = file_normals(path, ascii)
    c = mesh.vertices[mesh.triangles()]
    cross = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    length = np.linalg.norm(cross, axis=1)
    flat = length == 0
    assert np.all(normals[flat] == 0)
    expected = cross[~flat] / length[~flat, None]
    assert np.allclose(normals[~flat], expected, rtol=0, atol=1e-6)


def test_binary_stl_layout(tmp_path):
    path = tmp_path / "q.stl"
    write_stl(path, TRIANGLE_AND_QUAD)  # a quad and a triangle: three triangles
    data = path.read_bytes()
    assert len(data) == 84 + 3 * 50
    assert not data.startswith(b"solid")
    records = stl_records(path)
    assert records["attr"].tolist() == [0, 0, 0]
    corners = TRIANGLE_AND_QUAD.vertices[[[0, 1, 2], [0, 2, 3], [0, 1, 4]]]
    assert np.array_equal(records["corners"], corners.astype(np.float32))


def test_ascii_stl_layout(tmp_path):
    path = tmp_path / "q.stl"
    write_stl(path, TRIANGLE_AND_QUAD, ascii=True)
    lines = path.read_text().split("\n")
    assert lines[0].startswith("solid") and lines[-2].startswith("endsolid")
    assert sum(line.split()[:1] == ["vertex"] for line in lines) == 9


CUBE = PolyMesh.from_faces(
    np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)]),
    [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])


@pytest.mark.parametrize("ascii", [False, True])
def test_stl_reading_welds_shared_corners(tmp_path, ascii):
    path = tmp_path / "cube.stl"
    write_stl(path, CUBE, ascii=ascii)
    cube = read_stl(path)
    assert (cube.n_vertices, cube.n_faces) == (8, 12)
    tri = cube.triangles()
    directed = np.stack([tri, np.roll(tri, -1, axis=1)], axis=2).reshape(-1, 2)
    # closed and consistently wound: each directed edge once, its reverse once
    assert len({tuple(e) for e in directed.tolist()}) == 36
    assert {tuple(e) for e in directed.tolist()} == {tuple(e) for e in directed[:, ::-1].tolist()}


def test_negative_zero_welds_with_zero(tmp_path):
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [-0.0, 0, 0], [0, -1, 0]])
    path = tmp_path / "z.stl"
    write_stl(path, PolyMesh.from_faces(vertices, [[0, 1, 2], [3, 4, 1]]))
    assert read_stl(path).n_vertices == 4


def test_binary_stl_whose_header_says_solid(tmp_path):
    path = tmp_path / "s.stl"
    write_stl(path, CUBE)
    path.write_bytes(b"solid but binary".ljust(80) + path.read_bytes()[80:])
    assert read_stl(path).n_faces == 12


def test_unreadable_stl(tmp_path):
    path = tmp_path / "bad.stl"
    write_stl(path, CUBE)
    path.write_bytes(path.read_bytes()[:-1])
    with pytest.raises(StlParseError, match="bad.stl: .* announces 12 triangles .* 683 bytes"):
        read_stl(path)
    # truncated, with a header that looks like ASCII: still an error, not an empty mesh
    path.write_bytes(b"solid cube".ljust(80) + path.read_bytes()[80:])
    with pytest.raises(StlParseError, match="announces 12 triangles"):
        read_stl(path)
    path.write_text("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                    "   vertex 1 0 0\n   vertex 0 one 0\n")
    with pytest.raises(StlParseError, match=r"bad.stl, line 6: bad number 'one'"):
        read_stl(path)
    path.write_text("solid x\n vertex 0 0 0\n vertex 1 0 0\nendsolid x\n")
    with pytest.raises(StlParseError, match="whole triangles"):
        read_stl(path)


# ---------------------------------------------------------------- atomic writes

def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "model.stl"
    path.write_bytes(b"the previous good file")

    def half_then_fail(f):
        f.write(b"half a new file")
        raise RuntimeError("disk on fire")
    with pytest.raises(RuntimeError, match="disk on fire"):
        atomic_write(path, half_then_fail)
    assert path.read_bytes() == b"the previous good file"
    assert os.listdir(tmp_path) == ["model.stl"]


def test_writer_failing_midway_leaves_nothing(tmp_path):
    # faces promise more corners than there are: formatting fails after the v lines
    broken = PolyMesh(np.zeros((3, 3)), [0, 1], [0, 3])
    path = tmp_path / "broken.obj"
    with pytest.raises(TypeError):
        write_obj(path, broken)
    assert os.listdir(tmp_path) == []


def test_successful_write_replaces_the_file(tmp_path):
    path = tmp_path / "cube.obj"
    path.write_text("old")
    write_obj(path, CUBE)
    assert read_obj(path).n_faces == 6
    assert os.listdir(tmp_path) == ["cube.obj"]


@pytest.mark.skipif(os.name == "nt", reason="POSIX permission bits")
def test_written_files_are_not_left_private(tmp_path):
    new, old = tmp_path / "new.stl", tmp_path / "old.stl"
    old.write_text("old")
    old.chmod(0o640)
    write_stl(new, CUBE)
    write_stl(old, CUBE)
    assert (new.stat().st_mode & 0o777, old.stat().st_mode & 0o777) == (0o644, 0o640)


@pytest.mark.parametrize("writer", [write_obj, write_stl])
def test_writing_into_a_missing_directory(tmp_path, writer):
    missing = tmp_path / "no" / "such"
    with pytest.raises(OutputPathError, match=f"directory {re.escape(str(missing))} does not"):
        writer(missing / "mesh.out", CUBE)
    assert os.listdir(tmp_path) == []
