"""Interruption made single-sided with one move: Swap Rim for Möbius Rim.

Section 7, Fig. 17, done as an artist would in the sidebar (Single-Sided
Moves → Swap Rim for Möbius Rim) rather than modelled anew as
``single_sided_interruption`` is: *Interruption* is built, then its bent
oval rim is replaced by a Möbius rim of about its size, a little above its
place; the connecting faces on the rim and the two rows of the wall below
it go, and the wall's ring left there is hung from half of the Möbius rim's
one edge (``assembly.moebius_hang``), the ribbon bridging a notch.

Topology, before → after: Interruption is b = 2, s = 2, χ = −6, genus 3.
Taking the rim away (an annulus glued along a circle) changes nothing of
χ; hanging the wall from an arc of the Möbius band (χ = 0) subtracts 1:
χ = −7. Borders: the foot, and the ribbon's free half-edge with the notch:
b = 2. The Möbius band makes it single-sided: s = 1, genus (2 + 7 − 2)/1 =
7 — what ``single_sided_interruption`` has.
"""

import bpy

from blender_manifold_addon.examples import interruption
from blender_manifold_addon.modeling import Sculpt

TITLE = "Interruption, made single-sided by a move"
SECTION = 7
FIGURE = "17"
BEFORE = interruption.EXPECT
EXPECT = {"borders": 2, "sides": 1, "euler": -7, "genus": 7}
LEVELS = 3
VIEW = interruption.VIEW


def build():
    collection = interruption.build()
    change = Sculpt.of(collection).swap_rim_for_moebius(bpy.data.objects["Rim"])
    assert [{k: getattr(t, k) for k in EXPECT} for t in (change.before, change.after)] \
        == [BEFORE, EXPECT], change.line()
    return collection
