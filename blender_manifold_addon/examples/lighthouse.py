"""Three cross-tunnels in a 3-period Gabo ribbon's saddle on a funnel stand, from one third.

Section 5, Fig. 11: three cross-tunnels in a circular arrangement, their
lower tunnels pointing radially, surrounded by a 3-period Gabo curve, with a
large funnel at the bottom as a stand; one third of the control surface is
modelled and two copies rotated by ±120° complete it. The paper's model has
C3v symmetry; this one has C3.

Construction (``whole_parts``): the film spanned inside the ribbon's inner
edge is a monkey saddle, three valleys seen from above; a cross-tunnel
bridges each, its collar tangential and its lower tunnel radial. The
funnel's narrow top is the film's middle. The modelled third runs from 30°
to 150° round the vertical axis, with one cross-tunnel; the sculpture's
CYCLIC symmetry of order 3 copies it (and its cross-tunnel) and welds the
copies along the seams at 30°, 150° and 270°. The ribbon and the funnel are
features on the axis, which the symmetry keeps once, and every copy of the
third joins them. A mirror through a valley would swap that collar's rims,
which a cross-tunnel does not allow (see ``whole``), so the whole has C3.

Topology: the film is a sphere with eight holes (the ribbon's inner edge,
the funnel's top and six collar rims), χ = -6; three cross-tunnels χ = -12;
ribbon and funnel χ = 0: χ = -18. Borders: the ribbon's outer edge and the
funnel's bottom, b = 2. Two-sided; genus = (2 + 18 - 2)/2 = 9: two tunnels
and a collar handle per cross-tunnel.
"""

from .whole_parts import lighthouse_like, topology

TITLE = "The Lighthouse"
SECTION = 5
FIGURE = "11"
SYMMETRY = "C3"
EXPECT = topology(tunnels=3, funnels=1)
LEVELS = 3
VIEW = {"elevation": 15.0, "azimuth": -40.0}
#: the stages of the modelling its figures show (Figs. 11a, 11b; ``--stage``)
STAGES = ("features", "piece")


def build():
    return lighthouse_like("The Lighthouse", levels=LEVELS)
