"""Two cross-tunnels bridging valleys of a saddle inside a 3-period Gabo ribbon (Hild's *Whole*).

Section 5, Fig. 9: Séquin's version of Eva Hild's *Whole*, two cross-tunnels
surrounded by an undulating 3-period Gabo curve. The paper's model has C2h
symmetry; this one has Ci (a centre of inversion) and no more.

Construction (``whole_parts``): the Gabo ribbon stands on its sphere; the
film spanned inside its inner edge is a monkey saddle, three valleys seen
from above and three from below. One cross-tunnel bridges the valley under
the dip at +y from above, the other the valley over the rise at -y from
below. The inversion through the centre maps the one onto the other (and
above onto below). The mirror x → -x through both valleys would have to map
each cross-tunnel onto itself with its rims swapped, which puts its upper
tunnel where its lower one is but keeps its direction; the two tunnels cross
at right angles, so no cross-tunnel has that mirror, and the half-turn
about the x axis (the mirror times the inversion) goes with it: Ci.

Topology: the film is a sphere with five holes (the ribbon's inner edge and
four collar rims), χ = -3; each cross-tunnel has χ = -4; the ribbon χ = 0;
gluing along circles adds nothing: χ = -11. The only border is the ribbon's
outer edge, b = 1. Each collar meets the film from one side, so the surface
is two-sided (s = 2) and genus = (2 + 11 - 1)/2 = 6: two handles per
cross-tunnel (its tunnels) and one per collar (the collar itself, a handle
on the film).
"""

from .whole_parts import topology, whole_like

TITLE = "Whole"
SECTION = 5
FIGURE = "9"
SYMMETRY = "Ci"
EXPECT = topology(tunnels=2)
LEVELS = 3


def build():
    return whole_like("Whole", periods=3, valleys=((0, True), (2, False)), levels=LEVELS)
