"""3MF export, read back with the 3MF Consortium's lib3mf and checked by manifold3d."""

import os
import zipfile

import lib3mf
import manifold3d
import numpy as np
import pytest

from blender_manifold_addon.core.pose import choose
from blender_manifold_addon.core.printer import PrinterSettings
from blender_manifold_addon.core.threemf import write_3mf

from .print_shapes import join, mushroom, tube



def read(path):
    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.QueryReader("3mf").ReadFromFile(os.fspath(path))
    objects = model.GetMeshObjects()
    assert objects.MoveNext()
    mesh = objects.GetCurrentMeshObject()
    assert not objects.MoveNext()  # one object
    vertices = np.array([v.Coordinates[0:3] for v in mesh.GetVertices()], np.float64)
    triangles = np.array([t.Indices[0:3] for t in mesh.GetTriangleIndices()], np.int64)
    return model, mesh, vertices, triangles


def metadata(model):
    group = model.GetMetaDataGroup()
    entries = [group.GetMetaData(i) for i in range(group.GetMetaDataCount())]
    return {m.GetName(): m.GetValue() for m in entries}


def manifold_status(vertices, triangles):
    mesh = manifold3d.Mesh(vert_properties=np.ascontiguousarray(vertices, np.float32),
                           tri_verts=np.ascontiguousarray(triangles, np.uint32))
    return manifold3d.Manifold(mesh).status().name


def posed_mushroom():
    v, t = mushroom(n=40)
    v = v * 1.2345678
    return choose("auto", v, t, PrinterSettings()).apply(v), t


def test_read_back_holds_millimetres_the_same_triangles_and_a_manifold(tmp_path):
    posed, t = posed_mushroom()
    path = tmp_path / "mushroom.3mf"
    write_3mf(path, posed, t, title="Mushroom", designer="Tester")
    model, mesh, vertices, triangles = read(path)
    assert model.GetUnit() == lib3mf.ModelUnit.MilliMeter
    assert np.array_equal(vertices, posed.astype(np.float32).astype(np.float64))
    assert np.array_equal(triangles, t)
    assert manifold_status(vertices, triangles) == "NoError"
    assert metadata(model) == {"Title": "Mushroom", "Designer": "Tester",
                               "Application": "blender_manifold_addon"}
    builds = model.GetBuildItems()
    assert builds.MoveNext() and builds.GetCurrent().GetObjectResourceID() == mesh.GetResourceID()


def test_metadata_text_is_escaped(tmp_path):
    v, t = tube(n=8)
    path = tmp_path / "t.3mf"
    title = 'Wholly <"two" & one>'
    write_3mf(path, v, t, title=title)
    assert metadata(read(path)[0])["Title"] == title


def test_two_sheets_as_two_materials(tmp_path):
    v, t = join(tube(n=8), mushroom(n=8))
    sheets = (np.arange(len(t)) % 3 == 0).astype(int)
    path = tmp_path / "two.3mf"
    write_3mf(path, v, t, sheets=sheets)
    model, mesh, _, _ = read(path)
    groups = model.GetBaseMaterialGroups()
    assert groups.MoveNext()
    group = groups.GetCurrentBaseMaterialGroup()
    assert group.GetCount() == 2
    ids = list(group.GetAllPropertyIDs())
    got = [mesh.GetTriangleProperties(i) for i in range(len(t))]
    assert all(p.ResourceID == group.GetResourceID() for p in got)
    assert [ids.index(p.PropertyIDs[0]) for p in got] == sheets.tolist()


def test_package_parts(tmp_path):
    v, t = tube(n=8)
    path = tmp_path / "t.3mf"
    write_3mf(path, v, t)
    with zipfile.ZipFile(path) as z:
        assert sorted(z.namelist()) == ["3D/3dmodel.model", "[Content_Types].xml", "_rels/.rels"]
        assert b'unit="millimeter"' in z.read("3D/3dmodel.model")


@pytest.mark.parametrize("bad", ["nan", "index", "sheets"])
def test_a_failed_export_leaves_the_earlier_file_whole(tmp_path, bad):
    v, t = tube(n=8)
    path = tmp_path / "t.3mf"
    write_3mf(path, v, t)
    before = path.read_bytes()
    kwargs = {}
    if bad == "nan":
        v = v.copy()
        v[3, 1] = np.nan
    elif bad == "index":
        t = t.copy()
        t[0, 0] = len(v)
    else:
        kwargs["sheets"] = np.full(len(t), 2)
    with pytest.raises(ValueError):
        write_3mf(path, v, t, **kwargs)
    assert path.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["t.3mf"]
