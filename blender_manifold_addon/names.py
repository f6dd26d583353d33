"""Every name the add-on persists, and the defaults, in one place.

A name here is written into .blend files (custom properties, attributes, node-group tags,
the collection's property group) or read by scripts, so changing one breaks files saved
before: add a new name and migrate the old one instead (see ``model/migrate.py``).

Public or internal: names beginning ``manifold_`` are the public interface — attributes
of the result mesh that the display, scripts and exports read, and the collection's
``manifold_sculpture`` settings. Names beginning ``bma_`` are internal bookkeeping
(ids, anchors, ports, tags): they may change between versions with a migration.

This module imports nothing: the core, the generators and the Blender layer all read it.
"""

# The add-on's package, which Blender knows its preferences by (``bl_ext.<repo>.<id>`` in an
# installed extension, ``blender_manifold_addon`` from a checkout).
PACKAGE = __package__
