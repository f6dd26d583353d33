"""Every name the add-on persists, and the defaults, in one place.

A name here is written into .blend files (custom properties, attributes, node-group tags,
the collection's property group) or read by scripts, so changing one breaks files saved
before: add the new name beside the old, and have ``model.sculpture.register`` (or the
reader of that name) take the old one over, with a test in ``tests/blender/test_old_files.py``.

Public or internal: names beginning ``manifold_`` are the public interface — attributes of
the result mesh that the display, scripts and exports read, the connector's seam faces, and
the collection's ``manifold_sculpture`` settings; keep them. Names beginning ``bma_`` are
internal bookkeeping (ids, anchors, ports, tags) that only the add-on reads.

This module imports nothing: the core, the generators and the Blender layer all read it.
"""

# The add-on's package, which Blender knows its preferences by (``bl_ext.<repo>.<id>`` in an
# installed extension, ``blender_manifold_addon`` from a checkout).
PACKAGE = __package__

# --- on the collection, the objects and the node groups (internal) ---
#: the collection's property group (``model.sculpture.SculptureSettings``)
SCULPTURE_SETTINGS = "manifold_sculpture"
# Retired: ``bma_connector`` and ``bma_result`` marked those objects; older files carry them,
# nothing reads them. The sculpture's settings point at its connector and result, and that
# alone makes them so (``model.sculpture.is_connector``).
#: a feature object's kind name, and its stable id (anchors name features by it)
KIND_PROPERTY = "bma_feature"
UID_PROPERTY = "bma_uid"
#: the Geometry Nodes modifier of a feature
MODIFIER_NAME = "Manifold Feature"
#: a rim's curve data, kept on the rim
CURVE_PROPERTY = "bma_rim_curve"
#: node groups: the kind they draw, the kind a part group belongs to, their version
GROUP_TAG = "bma_kind"
PART_TAG = "bma_kind_part"
GROUP_VERSION_PROPERTY = "bma_version"
#: which result the display labels were made for (``services.display``)
LABELS_PROPERTY = "bma_labels_of"
#: a build script's camera direction, kept on the sculpture for the batch's pictures
VIEW_PROPERTY = "bma_view"

# --- attributes of meshes ---
#: feature meshes: the port a point is on (1-based, 0 off ports) and its place along it
PORT_ATTRIBUTE = "bma_port"
PORT_INDEX_ATTRIBUTE = "bma_port_index"
#: feature meshes: points that weld to each other, and points on a port (node groups)
WELD_ATTRIBUTE = "bma_weld"
ON_PORT_ATTRIBUTE = "bma_on_port"
#: the connector: each vertex's anchor (feature id, port, place along the port)
ANCHOR_FEATURE = "bma_anchor_feature"
ANCHOR_PORT = "bma_anchor_port"
ANCHOR_FRACTION = "bma_anchor_fraction"
#: the connector: the recorded band or tube that made each face (0: none), and the
#: records of its bands and tubes (``services.connect.records``), on its mesh
CONNECTION_ATTRIBUTE = "bma_connection"
CONNECTIONS_PROPERTY = "bma_connections"
#: the connector: faces the seam should run along (public: Move Seam Here writes it)
SEAM_HERE_ATTRIBUTE = "manifold_seam_here"
#: the result (public): sheet of the wall, border loop, feature kind, seam edges, colours
SHEET_ATTRIBUTE = "manifold_sheet"
BORDER_ATTRIBUTE = "manifold_border"
KIND_ATTRIBUTE = "manifold_kind"
SEAM_ATTRIBUTE = "manifold_seam"
COLOR_ATTRIBUTE = "manifold_display"
OVERHANG_ATTRIBUTE = "manifold_overhang"
OVERHANG_COLOR = "manifold_overhang_color"

#: the result's display modes (persisted enum identifiers, with label and tooltip)
DISPLAY_MODES = [
    ("PLAIN", "Plain", "The result in its material colours"),
    ("SHEETS", "Sheets and seam",
     "The two sheets of the wall in two colours; on a single-sided surface they swap "
     "across the seam, drawn dark"),
    ("RIMS", "Rims", "Each border loop (rim) in its own colour, as listed below"),
    ("KINDS", "Feature kinds",
     "Rims red, funnels blue, tunnels green, connecting mesh yellow, as the paper "
     "draws them")]

# --- defaults, each defined here only ---
#: where in Blender's user folder (its DATAFILES) solids are kept on which our proof and
#: manifold3d disagree, for a bug report
DISAGREEMENTS_FOLDER = "blender_manifold_addon/disagreements"
#: Catmull-Clark levels of a new sculpture (and of the core's command line)
LEVELS = 3
#: the most levels anything builds: each level quadruples the faces
MAX_LEVELS = 7
#: printed wall of a new sculpture, in millimetres
THICKNESS_MM = 2.0
#: printed size of one Blender unit where the scene's units say nothing else
MM_PER_UNIT = 25.0
#: live rebuild's levels, at most the sculpture's
LIVE_LEVELS = 3
#: order n of C_n, D_n, C_nv for a new sculpture
SYMMETRY_ORDER = 3
#: live rebuild of new sculptures, and the size beyond which it waits for Build
LIVE_REBUILD = True
LIVE_FACE_LIMIT = 300_000
