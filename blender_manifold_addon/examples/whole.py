"""Two cross-tunnels standing as arches in valleys of a saddle inside a 3-period Gabo ribbon (Hild's *Whole*).

Section 5, Fig. 9: Séquin's version of Eva Hild's *Whole*, two cross-tunnels
surrounded by an undulating 3-period Gabo curve, with strict C2h symmetry:
a vertical mirror plane and a horizontal two-fold axis.

Construction (``whole_parts.whole_arches``): the Gabo ribbon stands on its
sphere; the film spanned inside its inner edge is a monkey saddle, three
valleys seen from above and three from below. The curve (cos t, sin t,
h·sin 3t) is kept by the mirror x → -x (the yz plane, through the dip at +y
and the rise at -y) and by the half-turn about the x axis, which swaps dip
and rise. One cross-tunnel lies in the valley under the dip at +y, its
collar along the valley's floor ray (in the mirror plane), its lower tunnel
across the valley (along x) and its upper tunnel along the floor's normal
(in the mirror plane). An elbow at each end of the collar turns it down
into a hole in the floor, one towards the middle and one towards the
ribbon: the cross-tunnel stands over the floor as an arch. The other
cross-tunnel, its elbows and holes are the first's image under the
half-turn: an arch under the rise at -y, seen from below.

Symmetry: the mirror maps the ribbon, the film's polar grid (spoke k to
24 - k) and each arch onto itself, since a cross-tunnel's own mirrors
contain its collar axis and one tunnel (D2d); the half-turn maps the one
arch onto the other; their product is the inversion: C2h = {E, C2(x),
σ(yz), i}. Its two-fold axis lies along x, not z as ``symmetry`` orients
C2h, hence ``SYMMETRY_FRAME``. No threefold turn keeps the arches, nor does
a mirror through another valley (which has none), so the group is no
larger. (Laid across a valley, from flank to flank, a collar is mapped
onto itself by the mirror with its ends swapped, which no cross-tunnel
allows: the former construction, with Ci only.)

The collar is the smallest whose tunnels' mouths print (radius 8 mm), and
the valley of the larger ribbon (radius 90 mm) just holds its arch. Four
quads along each tunnel round its mouths enough for waists of 2 mm
(``whole_parts.ARCH``): the tunnels' bores are about 2.5 mm across (the
narrowest passage the print checks find: 2.3 mm), under 1.5 % of the piece. A wider bore needs a wider collar than this valley has room
for: a waist is at most 0.9 of its hole's half-height (2.8 mm for this
collar), and a wider one bends the mouths tighter.

Topology: the film is a sphere with five holes (the ribbon's inner edge and
four feet), χ = -3; each cross-tunnel has χ = -4; its elbows, the ribbon
and the gluing along circles add nothing: χ = -11. The only border is the
ribbon's outer edge, b = 1. Each arch's tube meets the film from one side
at both feet, so the surface is two-sided (s = 2) and genus = (2 + 11 -
1)/2 = 6: two handles per cross-tunnel (its tunnels) and one per arch (the
tube itself, a handle on the film).
"""

import numpy as np

from .whole_parts import topology, whole_arches

TITLE = "Whole"
SECTION = 5
FIGURE = "9"
SYMMETRY = "C2h"
#: the group's two-fold axis (its z) is the horizontal x axis, its mirror the
#: vertical yz plane
SYMMETRY_FRAME = ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
EXPECT = topology(tunnels=2)
LEVELS = 3
#: along the mirror plane, from above one arch, the other's feet beyond
VIEW = {"elevation": 50.0, "azimuth": 180.0}


def build():
    # the second arch is the first's image under the half-turn about x
    return whole_arches("Whole", levels=LEVELS, images=(np.eye(3), np.diag((1.0, -1.0, -1.0))))
