"""Built node groups kept for the next process: building a kind's group takes
seconds (each node, link and input value Python adds makes Blender update the
whole tree: about 5 ms a node in a tree of 700, so most of a batch's
``model`` stage), and appending it from a .blend file takes milliseconds.

One library file per kind, named by a hash of Blender's version and the
generators' source (a change to either makes new files, and a new file
replaces the kind's older ones), in Blender's user data folder. A library
that cannot be read, or holds anything but the kind's current group, is
ignored and the group built; one that cannot be written is skipped."""

import hashlib
import os
import tempfile
from pathlib import Path

import bpy

from ..names import GROUP_VERSION_PROPERTY
from .feature import Kind

FOLDER = "blender_manifold_addon/node_groups"
_key = None


def source_key() -> str:
    """A hash of Blender's version and every module the groups are built from."""
    global _key
    if _key is None:
        digest = hashlib.sha1(bpy.app.version_string.encode())
        for path in sorted(Path(__file__).parent.glob("*.py")):
            digest.update(path.name.encode() + b"\0" + path.read_bytes())
        _key = digest.hexdigest()[:16]
    return _key


def path(kind: Kind) -> Path:
    return Path(bpy.utils.user_resource("DATAFILES", path=FOLDER)) / \
        f"{kind.name}-{source_key()}.blend"


def appended(kind: Kind, tag: str, version: int) -> bpy.types.NodeTree | None:
    """The kind's group appended from its library, or None."""
    library = path(kind)
    if not library.is_file():
        return None
    try:
        with bpy.data.libraries.load(str(library), link=False) as (source, loaded):
            loaded.node_groups = list(source.node_groups)
    except (OSError, RuntimeError):  # not a .blend file, or a damaged one
        return None
    came = [g for g in loaded.node_groups if g is not None]
    found = [g for g in came if g.get(tag) == kind.name and g.get(GROUP_VERSION_PROPERTY) == version]
    if len(found) != 1:
        for group in came:
            bpy.data.node_groups.remove(group)
        return None
    return found[0]


def nested(tree: bpy.types.NodeTree) -> list[bpy.types.NodeTree]:
    """``tree`` and every group its nodes use, at any depth."""
    out, todo = [], [tree]
    while todo:
        group = todo.pop()
        if group not in out:
            out.append(group)
            todo += [n.node_tree for n in group.nodes
                     if n.bl_idname == "GeometryNodeGroup" and n.node_tree is not None]
    return out


def keep(tree: bpy.types.NodeTree, kind: Kind) -> bpy.types.NodeTree:
    """Write ``tree`` (the kind's group, as built) and the groups it uses to the
    kind's library, whole or not at all; returns ``tree``."""
    library = path(kind)
    tmp = None
    try:
        library.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(suffix=".blend", dir=library.parent)
        os.close(fd)
        bpy.data.libraries.write(tmp, set(nested(tree)), fake_user=True)
        os.replace(tmp, library)
        for stale in library.parent.glob(f"{kind.name}-*.blend"):  # of older sources
            if stale != library:
                stale.unlink(missing_ok=True)
    except (OSError, RuntimeError):
        if tmp is not None and os.path.exists(tmp):
            os.remove(tmp)
    return tree
