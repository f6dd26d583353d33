"""One cross-tunnel standing as an arch in a valley of a saddle inside a 2-period Gabo ribbon (a baseball seam).

Section 5, Fig. 10a-b: the features of *Whole* in another configuration, a
single cross-tunnel augmented with a simple 2-period Gabo curve, as in the
seam of a baseball.

Construction (``whole_parts.whole_arches``): the film spanned inside the
ribbon's inner edge is a saddle, two valleys seen from above and two from
below. The ribbon is turned by -45° about z so that one valley seen from
above lies at +y, on the yz plane; the cross-tunnel stands over its floor
as an arch, as in *Whole*: its collar along the floor's ray, in the yz
plane, its lower tunnel across the valley and its upper one along the
floor's normal, an elbow at each end turning down into a hole in the
floor.

Symmetry: the mirror x → -x keeps the ribbon, the film's grid and the arch
(a cross-tunnel's own mirrors contain its collar and one tunnel): Cs. The
ribbon's other symmetries (the half-turn about z, the mirror through the
other valleys, the rotoreflections of its D2d) move the valley the arch
stands in, so the group is no larger. (Laid across the valley, the collar
was mapped onto itself by that mirror with its ends swapped, which no
cross-tunnel allows: the former construction had no symmetry.)

Topology: the film is a sphere with three holes (the ribbon's inner edge and
the arch's two feet), χ = -1; the cross-tunnel has χ = -4, its elbows and
the ribbon χ = 0: χ = -5. One border (the ribbon's outer edge), two-sided,
genus = (2 + 5 - 1)/2 = 3: the cross-tunnel's two tunnels and the arch, a
handle on the film.
"""

from .whole_parts import topology, whole_arches

TITLE = "Whole with one cross-tunnel"
SECTION = 5
FIGURE = "10a"
SYMMETRY = "Cs"
EXPECT = topology(tunnels=1)
LEVELS = 3
#: along the mirror plane, from above the arch
VIEW = {"elevation": 50.0, "azimuth": 180.0}


def build():
    return whole_arches("Whole One", levels=LEVELS, periods=2, turn=-45.0)
