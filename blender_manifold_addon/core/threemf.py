"""3MF export: the core specification's package, written with zipfile.

A 3MF file is a zip (Open Packaging Conventions) holding ``[Content_Types].xml``,
``_rels/.rels`` (pointing at the model) and ``3D/3dmodel.model``: one mesh
object in millimetres, its vertices as float32 values written so that they
read back exactly, and a build item placing it. Optionally each triangle
names one of two base materials (the wall's two sheets). The file is written
to a temporary file and renamed, so a failed export leaves an earlier file
whole."""

import os
import zipfile
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from .outputs import atomic_write

CORE_NS = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
MODEL_PATH = "3D/3dmodel.model"
CONTENT_TYPES = """<?xml version="1.0" encoding="UTF-8"?>
<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">
 <Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>
 <Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>
</Types>
"""
RELS = f"""<?xml version="1.0" encoding="UTF-8"?>
<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">
 <Relationship Target="/{MODEL_PATH}" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>
</Relationships>
"""
#: the two sheets' materials: name and display colour
SHEETS = (("Sheet A", "#D9A441"), ("Sheet B", "#3D6FB6"))
#: rows formatted per string, to bound memory on large meshes
_CHUNK = 1 << 16


def _rows(f, template: str, values: np.ndarray) -> None:
    """Write ``template % row`` for each row of ``values``, a chunk per ``%``."""
    for s in range(0, len(values), _CHUNK):
        block = values[s:s + _CHUNK]
        f.write(((template * len(block)) % tuple(block.ravel().tolist())).encode("ascii"))


def _model(f, vertices: np.ndarray, triangles: np.ndarray, sheets, metadata: dict) -> None:
    head = [f'<?xml version="1.0" encoding="UTF-8"?>\n<model unit="millimeter" '
            f'xml:lang="en-US" xmlns={quoteattr(CORE_NS)}>\n']
    head += [f" <metadata name={quoteattr(k)}>{escape(str(v))}</metadata>\n"
             for k, v in metadata.items() if v is not None]
    head.append(" <resources>\n")
    if sheets is not None:
        head.append('  <basematerials id="1">\n')
        head += [f"   <base name={quoteattr(n)} displaycolor={quoteattr(c)}/>\n" for n, c in SHEETS]
        head.append("  </basematerials>\n")
    head.append('  <object id="2" type="model"' + (' pid="1" pindex="0"' if sheets is not None
                                                 else "") + ">\n   <mesh>\n    <vertices>\n")
    f.write("".join(head).encode("utf-8"))
    # %.9g of a float32 reads back as the same float32
    _rows(f, '     <vertex x="%.9g" y="%.9g" z="%.9g"/>\n',
          vertices.astype(np.float32).astype(np.float64))
    f.write(b"    </vertices>\n    <triangles>\n")
    if sheets is None:
        _rows(f, '     <triangle v1="%d" v2="%d" v3="%d"/>\n', triangles)
    else:
        _rows(f, '     <triangle v1="%d" v2="%d" v3="%d" pid="1" p1="%d"/>\n',
              np.column_stack([triangles, sheets]))
    f.write(b'    </triangles>\n   </mesh>\n  </object>\n </resources>\n'
            b' <build>\n  <item objectid="2"/>\n </build>\n</model>\n')


def write_3mf(path: str | os.PathLike, vertices: np.ndarray, triangles: np.ndarray, *,
              title: str | None = None, designer: str | None = None,
              generator: str = "blender_manifold_addon", sheets: np.ndarray | None = None) -> None:
    """Write the mesh (``vertices`` in millimetres, as posed; outward
    ``triangles``) to ``path``. ``sheets``: per triangle 0 or 1, the sheet of
    the wall it belongs to (two materials), or None for one."""
    vertices = np.asarray(vertices, np.float64)
    triangles = np.asarray(triangles, np.int64)
    if vertices.ndim != 2 or vertices.shape[1] != 3 or triangles.ndim != 2 \
            or triangles.shape[1] != 3 or not len(triangles):
        raise ValueError(f"a 3MF mesh needs (n, 3) vertices and (m, 3) triangles, not "
                         f"{vertices.shape} and {triangles.shape}")
    if not np.isfinite(vertices.astype(np.float32)).all():
        raise ValueError("vertex coordinates are not finite in float32")
    if triangles.min() < 0 or triangles.max() >= len(vertices):
        raise ValueError(f"triangles refer to vertices outside 0..{len(vertices) - 1}")
    if sheets is not None:
        sheets = np.asarray(sheets, np.int64)
        if sheets.shape != (len(triangles),) or not np.isin(sheets, (0, 1)).all():
            raise ValueError("sheets must give 0 or 1 for every triangle")
    metadata = {"Title": title, "Designer": designer, "Application": generator}

    def write(f):
        with zipfile.ZipFile(f, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("[Content_Types].xml", CONTENT_TYPES)
            z.writestr("_rels/.rels", RELS)
            with z.open(MODEL_PATH, "w", force_zip64=True) as model:
                _model(model, vertices, triangles, sheets, metadata)

    atomic_write(path, write)
