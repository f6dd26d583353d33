"""Seeing the topology: the labels a result carries, and colours from them.

A build writes integer attributes onto the result mesh (``label``): per face
the sheet of the wall and the kind of feature it was made from, per point
its border loop, per edge whether the orientation seam runs along it (also
marked as a UV seam, so Edit Mode draws it). ``paint`` turns them into the
colour attribute of a display mode and has Solid shading show it; switching
modes needs no rebuild. ``skeleton`` is the control mesh as an object
coloured by kind, the way the paper draws its skeletons (Figs. 8b–d, 17a).
"""

import hashlib

import bpy
import numpy as np

from ..assembly import stages
from ..model import features
from ..core import labels, seam
from ..names import (BORDER_ATTRIBUTE, COLOR_ATTRIBUTE, KIND_ATTRIBUTE, LABELS_PROPERTY,
                     SEAM_ATTRIBUTE, SEAM_HERE_ATTRIBUTE, SHEET_ATTRIBUTE)



#: ``KIND_ATTRIBUTE`` codes
RIM, FUNNEL, TUNNEL, CONNECTING = 1, 2, 3, 4
#: the code of each colour class of the feature kinds (``generators.feature.COLOURS``)
KIND_CODES = {"rim": RIM, "funnel": FUNNEL, "tunnel": TUNNEL, "connecting": CONNECTING}
#: display colours (sRGB)
KIND_COLORS = {RIM: (0.85, 0.12, 0.1), FUNNEL: (0.15, 0.35, 0.9), TUNNEL: (0.15, 0.7, 0.25),
               CONNECTING: (0.95, 0.85, 0.2)}
SHEET_COLORS = {labels.STORED: (0.95, 0.6, 0.25), labels.REVERSED: (0.3, 0.55, 0.9),
                labels.RIM: (0.8, 0.8, 0.8)}
SEAM_COLOR = (0.08, 0.08, 0.08)
PLAIN_COLOR = (0.85, 0.85, 0.85)
#: rim colours, in the order of the Topology panel's COLLECTION_COLOR_0k icons
RIM_COLORS = [(0.88, 0.2, 0.2), (0.95, 0.55, 0.15), (0.9, 0.8, 0.15), (0.3, 0.75, 0.25),
              (0.2, 0.5, 0.9), (0.6, 0.3, 0.85), (0.9, 0.4, 0.7), (0.6, 0.42, 0.25)]


def rim_icon(k):
    """The panel icon in the colour of border loop ``k`` (from 1)."""
    return f"COLLECTION_COLOR_0{(k - 1) % len(RIM_COLORS) + 1}"


def part_codes(part):
    """``KIND_ATTRIBUTE`` code of each face of a part: the colour class its
    feature kind gives it (a Dyck disk's stubs are tunnels, the disk a
    rim); the connector's faces are connecting mesh."""
    obj = bpy.data.objects.get(part.name)
    kind = features.kind_of(obj)
    if kind is None:
        return np.full(part.mesh.n_faces, CONNECTING, dtype=np.int64)
    colours = kind.face_colours(features.get_params(obj))
    if len(colours) != part.mesh.n_faces:  # a curve's rim, say: its kind's class
        colours = [kind.colour] * part.mesh.n_faces
    return np.array([KIND_CODES[c] for c in colours], dtype=np.int64)


def kind_codes(assembly):
    """``KIND_ATTRIBUTE`` code of every control face (``part_codes``)."""
    per_part = [part_codes(part) for part in assembly.parts]
    part, index = assembly.face_origin[:, 0], assembly.face_origin[:, 1]
    out = np.empty(len(part), dtype=np.int64)
    for k, codes in enumerate(per_part):
        mine = part == k
        out[mine] = codes[index[mine]]
    return out


def preferred_faces(connector, assembly):
    """Control faces where the seam should pass: every symmetry copy of the
    connector faces marked by Move Seam Here."""
    prefer = np.zeros(assembly.mesh.n_faces, dtype=bool)
    attr = None if connector is None else connector.data.attributes.get(SEAM_HERE_ATTRIBUTE)
    if attr is None or attr.domain != "FACE" or not len(assembly.parts):
        return prefer
    marked = np.zeros(len(attr.data), dtype=np.int32)
    attr.data.foreach_get("value", marked)
    part, index = assembly.face_origin[:, 0], assembly.face_origin[:, 1]
    mine = (part == len(assembly.parts) - 1) & (assembly.parts[-1].name == connector.name)
    prefer[mine] = marked[np.minimum(index[mine], len(marked) - 1)] != 0
    return prefer


def _int_attribute(mesh, name, domain, values):
    attr = mesh.attributes.get(name)
    if attr is not None and (attr.domain, attr.data_type) != (domain, "INT"):
        mesh.attributes.remove(attr)
        attr = None
    if attr is None:
        attr = mesh.attributes.new(name, "INT", domain)
    if len(values):
        attr.data.foreach_set("value", np.asarray(values, dtype=np.int32))


def _read(mesh, name, size):
    attr = mesh.attributes.get(name)
    out = np.zeros(size, dtype=np.int32)
    if attr is not None and len(attr.data) == size and size:
        attr.data.foreach_get("value", out)
    return out


def _edge_keys(mesh):
    verts = np.empty(2 * len(mesh.edges), dtype=np.int32)
    mesh.edges.foreach_get("vertices", verts)
    verts = verts.reshape(-1, 2).astype(np.int64)
    return verts.min(axis=1) * len(mesh.vertices) + verts.max(axis=1)


def label(mesh, result, kinds, prefer):
    """Write the result's labels onto ``mesh`` (the solid's faces and points):
    the seam runs near the ``prefer`` control faces (``core.seam``). The
    labels depend on the faces, ``kinds`` and ``prefer`` alone, so a mesh that
    has them already (a live rebuild after a move) is left as it is; returns
    whether they were written."""
    key = hashlib.blake2b(np.ascontiguousarray(kinds).tobytes()
                          + np.packbits(prefer).tobytes()).hexdigest()
    if mesh.get(LABELS_PROPERTY) == key:
        return False
    solid, surface = result.solid, result.surface
    flips = seam.winding(result.control, prefer)[surface.control_face]
    sheet = labels.sheet_labels(solid, surface.he, flips)
    _int_attribute(mesh, SHEET_ATTRIBUTE, "FACE", sheet)
    _int_attribute(mesh, BORDER_ATTRIBUTE, "POINT", labels.solid_border_labels(solid, surface.he))
    _int_attribute(mesh, KIND_ATTRIBUTE, "FACE", kinds[surface.control_face[solid.source_face]])
    pairs = seam.solid_seam_edges(solid.mesh, sheet)
    on = np.isin(_edge_keys(mesh), pairs.min(axis=1) * len(mesh.vertices) + pairs.max(axis=1))
    _int_attribute(mesh, SEAM_ATTRIBUTE, "EDGE", on)
    mesh.edges.foreach_set("use_seam", on)
    mesh[LABELS_PROPERTY] = key
    return True


def _corner_faces(mesh):
    starts = np.empty(len(mesh.polygons), dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    return np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(mesh.loops))))


def _corner_attribute(mesh, name):
    values = np.empty(len(mesh.loops), dtype=np.int32)
    if len(values):
        mesh.attributes[name].data.foreach_get("value", values)
    return values


def _palette(colors, codes, default=PLAIN_COLOR):
    table = np.array([colors.get(k, default) for k in range(max(colors) + 1)])
    return table[np.clip(codes, 0, len(table) - 1)]


def corner_colors(mesh, mode):
    """(corners, 3) sRGB colours of the display ``mode`` from the mesh's labels."""
    face = _corner_faces(mesh)
    if mode == "SHEETS":
        rgb = _palette(SHEET_COLORS, _read(mesh, SHEET_ATTRIBUTE, len(mesh.polygons))[face])
        on_seam = _read(mesh, SEAM_ATTRIBUTE, len(mesh.edges)).astype(bool)
        at_seam = np.zeros(len(mesh.polygons), dtype=bool)
        at_seam[face[on_seam[_corner_attribute(mesh, ".corner_edge")]]] = True
        rgb[at_seam[face]] = SEAM_COLOR  # the faces along the seam: a dark line
    elif mode == "RIMS":
        border = _read(mesh, BORDER_ATTRIBUTE, len(mesh.vertices))[
            _corner_attribute(mesh, ".corner_vert")]
        colors = {k + 1: c for k, c in enumerate(RIM_COLORS)}
        rgb = _palette(colors, np.where(border > 0, (border - 1) % len(RIM_COLORS) + 1, 0))
    elif mode == "KINDS":
        rgb = _palette(KIND_COLORS, _read(mesh, KIND_ATTRIBUTE, len(mesh.polygons))[face])
    else:
        raise ValueError(f"no colours for display mode {mode!r}")
    return rgb


def _color_attribute(mesh, rgb):
    attr = mesh.color_attributes.get(COLOR_ATTRIBUTE)
    if attr is None or (attr.domain, attr.data_type) != ("CORNER", "BYTE_COLOR"):
        if attr is not None:
            mesh.color_attributes.remove(attr)
        attr = mesh.color_attributes.new(COLOR_ATTRIBUTE, "BYTE_COLOR", "CORNER")
    rgba = np.ones((len(rgb), 4), dtype=np.float32)
    rgba[:, :3] = rgb
    if len(rgba):
        attr.data.foreach_set("color_srgb", rgba.ravel())
    mesh.color_attributes.active_color = attr
    mesh.update()


def paint(obj, mode, shading=True):
    """Show ``obj`` (a result) in display ``mode``: its colour attribute (none
    when plain) and, with ``shading``, every Solid viewport (and the scene's
    Workbench render) on attribute colour (material colour when plain)."""
    if obj is not None and obj.type == "MESH":
        if mode == "PLAIN":
            attr = obj.data.color_attributes.get(COLOR_ATTRIBUTE)
            if attr is not None:
                obj.data.color_attributes.remove(attr)
        else:
            _color_attribute(obj.data, corner_colors(obj.data, mode))
    if shading:
        shade("MATERIAL" if mode == "PLAIN" else "VERTEX")


def shade(color_type):
    """Solid shading colours by ``color_type`` in every 3D viewport and in
    Workbench renders."""
    for screen in bpy.data.screens:
        for area in screen.areas:
            for space in area.spaces:
                if space.type == "VIEW_3D" and space.shading.color_type != color_type:
                    space.shading.color_type = color_type
    for scene in bpy.data.scenes:
        scene.display.shading.color_type = color_type


def skeleton(assembly, name, only=None):
    """The control mesh (features and connecting mesh, symmetry copies and
    all; with ``only``, a mask of its faces, those alone) as new objects in the scene: its
    faces, flat, in the colours of their kinds (colour attribute
    ``COLOR_ATTRIBUTE``), and its edges as dark wires; the caller removes
    them (``remove``)."""
    from ..bl.mesh import write_polymesh

    codes = kind_codes(assembly)
    mesh = assembly.mesh
    if only is not None:
        mesh, codes = stages.only_faces(mesh, only), codes[only]
    faces = write_polymesh(mesh, name)
    faces.polygons.foreach_set("use_smooth", np.zeros(len(faces.polygons), dtype=bool))
    _color_attribute(faces, _palette(KIND_COLORS, codes[_corner_faces(faces)]))
    edges = write_polymesh(mesh, f"{name} Edges")
    _color_attribute(edges, np.tile(SEAM_COLOR, (len(edges.loops), 1)))
    out = [bpy.data.objects.new(name, faces), bpy.data.objects.new(f"{name} Edges", edges)]
    # the wires as thick as the whole skeleton's, whatever the part drawn
    size = np.ptp(assembly.mesh.vertices, axis=0).max() if assembly.mesh.n_vertices else 1.0
    wire = out[1].modifiers.new("Edges", "WIREFRAME")
    wire.thickness = 0.004 * float(size)
    wire.use_replace = True
    for obj in out:
        bpy.context.scene.collection.objects.link(obj)
    return out


def remove(objects):
    for obj in objects:
        mesh = obj.data
        bpy.data.objects.remove(obj)
        if mesh.users == 0:
            bpy.data.meshes.remove(mesh)
