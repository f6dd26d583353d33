"""One cross-tunnel bridging a valley of a saddle inside a 2-period Gabo ribbon (a baseball seam).

Section 5, Fig. 10a-b: the features of *Whole* in another configuration, a
single cross-tunnel augmented with a simple 2-period Gabo curve, as in the
seam of a baseball.

Construction (``whole_parts``): the film spanned inside the ribbon's inner
edge is a saddle, two valleys seen from above and two from below; the
cross-tunnel bridges one of the valleys seen from above, its collar running
from flank to flank. The mirror through that valley would swap the collar's
rims, which a cross-tunnel's crossed tunnels do not allow (see ``whole``),
and no other symmetry of the ribbon keeps the valley: the sculpture has no
symmetry (C1).

Topology: the film is a sphere with three holes (the ribbon's inner edge and
the two collar rims), χ = -1; the cross-tunnel has χ = -4, the ribbon χ = 0:
χ = -5. One border (the ribbon's outer edge), two-sided, genus =
(2 + 5 - 1)/2 = 3: the cross-tunnel's two tunnels and the collar, a handle
on the film.
"""

from .whole_parts import topology, whole_like

TITLE = "Whole with one cross-tunnel"
SECTION = 5
FIGURE = "10a"
SYMMETRY = "C1"
EXPECT = topology(tunnels=1)
LEVELS = 3
#: from above the side its cross-tunnel bridges, so the tunnel and collar show
VIEW = {"elevation": 45.0, "azimuth": 110.0}


def build():
    return whole_like("Whole One", periods=2, valleys=((0, True),), levels=LEVELS)
