"""The paper's sculptures as build scripts (``python -m
blender_manifold_addon.batch --list-examples``).

An example is a module here with:

- a docstring whose first line is its one-line description;
- ``TITLE``, ``SECTION`` and ``FIGURE`` (of the reference paper, e.g. "11");
- ``SYMMETRY``: its point group in Schönflies notation (e.g. "C3"), oriented
  as ``symmetry`` says, which the tests check on the built solid; optionally
  ``SYMMETRY_FRAME``, the 3×3 matrix whose columns are the directions of
  the group's x, y and z axes where the sculpture stands otherwise;
- ``EXPECT``: the topology its construction implies — ``borders``,
  ``sides``, ``euler``, ``genus`` (formula (1), the core's) — checked by the
  tests and shown in the gallery;
- ``LEVELS``: Catmull-Clark levels for the gallery build, and optionally
  ``TEST_LEVELS`` for the tests of the largest ones;
- optionally ``STAGES``: the stages of the modelling the paper's figures of
  it show (``--stage`` of ``--skeleton-png``: features, quads, piece), which
  the gallery pictures beside the skeleton;
- ``build()``: models the sculpture in the current (empty) scene with
  ``modeling.Sculpt`` and returns its collection.

A build script given to the batch by path follows the same rules (only
``build`` is required).
"""

import importlib
import importlib.util
from pathlib import Path

#: gallery order: the paper's order
NAMES = (
    "heptoroid",
    "viae_globi",
    "music_of_the_spheres",
    "interruption",
    "whole",
    "whole_one",
    "whole_three",
    "lighthouse",
    "wholly_topology",
    "wholly",
    "wholly_partial_toroids",
    "saddle_chain",
    "wholly_toroid_ends",
    "sudanese_band",
    "sudanese_figure_eight",
    "moebius_rim_sculpture",
    "single_sided_interruption",
    "dyck_disk_loop",
    "dyck_ring_5",
    "dyck_ring_7",
    "dyck_spiral",
    "dyck_disk4_same_side",
    "dyck_disk4_opposite_sides",
    "dyck_four_disks",
    "dyck_tetrahedral",
    "dyck_octahedral",
    "dyck_cube",
    "dyck_rhombic_dodecahedron",
    "split_tunnel",
)


def available():
    """The example names that have a script (all of ``NAMES`` when complete)."""
    here = Path(__file__).parent
    return [n for n in NAMES if (here / f"{n}.py").exists()]


def module(name):
    if name not in available():
        raise KeyError(name)
    return importlib.import_module(f"{__name__}.{name}")


def load_script(path):
    """A build script outside the package, as a module."""
    path = Path(path)
    spec = importlib.util.spec_from_file_location(f"bma_script_{path.stem}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    if not callable(getattr(mod, "build", None)):
        raise AttributeError(f"{path}: a build script needs a function build()")
    return mod


def summary(mod):
    """Its name, title, one-line description, figure and symmetry, as
    --list-examples prints them."""
    doc = (mod.__doc__ or "").strip().splitlines()
    return {"name": mod.__name__.rsplit(".", 1)[-1], "title": getattr(mod, "TITLE", ""),
            "section": getattr(mod, "SECTION", None), "figure": getattr(mod, "FIGURE", None),
            "symmetry": getattr(mod, "SYMMETRY", None), "description": doc[0] if doc else "",
            "expect": getattr(mod, "EXPECT", {}), "levels": getattr(mod, "LEVELS", 3)}
