"""A rim alone, driven by its curve: the sculpture that tests/blender/data/rim-4.2.blend
holds, saved by Blender 4.2 LTS (where modifier inputs were ID properties) with

    .venv-blender42/bin/python -m blender_manifold_addon.batch tests/blender/data/rim_alone.py \
        --blend tests/blender/data/rim-4.2.blend
"""

from blender_manifold_addon.modeling import Sculpt


def build():
    s = Sculpt("Rim alone", levels=1, thickness_mm=2.0, mm_per_unit=20.0)
    s.feature("rim", name="Rim", radius=1.5, width=0.4, out_3=1.2, up_5=0.2)
    return s.collection
