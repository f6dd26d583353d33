"""Three cross-tunnels hanging as arches under the rises of a 3-period Gabo ribbon's saddle on a funnel stand, from one sixth.

Section 5, Fig. 11: three cross-tunnels in a circular arrangement, surrounded
by a 3-period Gabo curve, with a large funnel at the bottom as a stand; the
paper models one third of the control surface, completes it with two copies
rotated by ±120°, and calls the model's symmetry C3v ("overall 6-fold").

Construction (``whole_parts.lighthouse_arches``): the film spanned inside
the ribbon's inner edge is a monkey saddle, three valleys seen from above
and three seen from below (under its three rises). Under each rise hangs an
arch as in *Whole* (``whole``): a cross-tunnel whose collar lies along the
valley's floor ray, in the valley's mirror plane, its lower tunnel across
the valley and its upper one along the floor's normal, with an elbow at
each end turning (up) into a hole in the film, one towards the middle and
one towards the ribbon. Under the rises rather than over the dips: the film
falls from the funnel's flat top into a dip nearly along the funnel's wall,
too steeply for an arch's foot there, while it rises away from it. The
funnel's narrow top is the film's middle. Ribbon and funnel are turned by
-30° about z, so that the rises lie on the mirrors of C3v as ``symmetry``
orients it (through 0°, 120° and 240°). The modelled piece is one sixth,
from 0° to 60° round z: half of the film and of the arch at 0°, whose
cross-tunnel lies on the mirror. The sculpture's CYCLIC_MIRROR symmetry of
order 3 copies the piece six times and welds the copies along the mirrors;
it keeps the ribbon and the funnel (on the axis) once and the cross-tunnel
once per coset of its mirror, three times.

Symmetry: the turns by 120° about z map the arches onto each other; each
vertical mirror through a rise maps its arch onto itself (a cross-tunnel's
own mirrors contain its collar and one tunnel) and the other two onto each
other: C3v, six elements. No horizontal axis or mirror keeps the funnel
below, so the group is no larger. (Laid across a valley, from flank to
flank, a collar is mapped onto itself by the valley's mirror with its ends
swapped, which no cross-tunnel allows: the former construction, with C3
only.)

As in *Whole*, the collars (radius 8 mm) are the smallest whose tunnels'
mouths print, and the ribbon (radius 100 mm) is sized to hold the arches.
Each tunnel has four quads along it rather than the kind's six, which
rounds its mouths (a bend of 0.8-0.9 mm at levels 3-2 against the wall's
0.75 mm half thickness, where six gave 0.76 mm and most Jitters of 2 %
folded them), and that leaves room for waists of 2 mm rather than 1.5: the
tunnels' bores are about 2.5 mm across (the narrowest passage the print
checks find: 2.3 mm), about 1.2 % of the 205 mm piece, far
from the tenth the paper's pictures suggest. What limits them: a waist is
at most 0.9 of its hole's half-height, and a hole is one of the collar's
eight 45° columns (2.8 mm here); a wider waist turns the tunnel's wall
nearer a right angle with the collar and bends the mouths tighter (by
about a tenth from 2 to 2.5 mm); a wider collar needs a longer arch and so
a larger ribbon, and at 8.8 mm the piece (226 mm) no longer fits the
default printer's 220 mm bed, while a smaller ribbon with it leaves the
collar too short and folds it.

Topology: the film is a sphere with eight holes (the ribbon's inner edge,
the funnel's top and six feet), χ = -6; three cross-tunnels χ = -12;
elbows, ribbon and funnel χ = 0: χ = -18. Borders: the ribbon's outer edge
and the funnel's bottom, b = 2. Two-sided; genus = (2 + 18 - 2)/2 = 9: two
tunnels and an arch handle per cross-tunnel.
"""

from .whole_parts import lighthouse_arches, topology

TITLE = "The Lighthouse"
SECTION = 5
FIGURE = "11"
SYMMETRY = "C3v"
EXPECT = topology(tunnels=3, funnels=1)
LEVELS = 3
VIEW = {"elevation": 15.0, "azimuth": -40.0}
#: the stages of the modelling its figures show (Figs. 11a, 11b; ``--stage``)
STAGES = ("features", "piece")


def build():
    return lighthouse_arches("The Lighthouse", levels=LEVELS)
