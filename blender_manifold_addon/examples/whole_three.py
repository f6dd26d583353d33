"""Three cross-tunnels standing side by side as arches in neighbouring valleys of a saddle inside a 4-period Gabo ribbon.

Section 5, Fig. 10c-d: three cross-tunnels placed side by side as an inner
core, wrapped in a 4-period Gabo curve, the voids between ribbon and
tunnels filled.

Construction (``whole_parts.whole_arches``): the film spanned inside the
ribbon's inner edge has four valleys seen from above (under the dips) and
four seen from below. The ribbon is turned by -67.5° about z so that the
dips lie at 0°, 90°, 180° and 270°. Over the dips at 0°, 90° and 180° stands
an arch as in *Whole* (``whole``): a cross-tunnel whose collar lies along
the valley's floor ray, in the valley's mirror plane, its lower tunnel
across the valley and its upper one along the floor's normal, an elbow at
each end turning down into a hole in the floor. The three are one arch and
its images under the quarter and half turns about z: the middle one at +y,
the outer two beside it at ±x, their lower tunnels facing each other across
the valleys between; the valley at -y stays open. The feet are on rings 3
and 9 of *The Lighthouse*'s rings (``whole_parts.LIGHTHOUSE``), which keep
the three inner feet apart round the middle (with *Whole*'s rings and ribbon,
feet on rings 2 and 8, 147 faces fold there). The film's spokes are rolled by three
against the ribbon's edge points so that the mirror through the middle arch
passes through the film's spoke 18, a diagonal of its middle square grid.

Sizes: the ribbon's radius is 103 mm (at 100 mm, with amplitude 0.85, 4
faces fold between the inner feet), its amplitude 0.5 rad rather than the others' 0.85: a 4-period
valley at 0.85 rises so steeply beside the collar that the passage between
a lower tunnel's mouth and the film is 0.84 mm across (1.83 mm at 0.65);
at 0.5 the narrowest passages are the tunnels' own bores, 2.27 mm (2 mm
waists, as in *Whole*). The piece is about 198 × 198 × 99 mm.

Symmetry: the mirror x → -x (the yz plane, through the middle valley) keeps
the ribbon, the film's grid (spoke k to 36 - k) and the middle arch (a
cross-tunnel's own mirrors contain its collar and one tunnel), and swaps
the outer two: Cs. Every other element of the ribbon's D4d moves the open
valley (the turns about z, the mirror through 0° and 180°, those through
the rises) or takes dips to rises and so arches over the film to under it
(the horizontal two-fold axes, the rotoreflections), so the group is no
larger. Measured at level 1: the mirror's misfit is 3e-8 of the size at
the 95th percentile.

Topology: the film is a sphere with seven holes (the ribbon's inner edge and
six feet), χ = -5; three cross-tunnels χ = -12; elbows and ribbon χ = 0:
χ = -17. One border (the ribbon's outer edge), two-sided (each arch's tube
meets the film from one side at both feet), genus = (2 + 17 - 1)/2 = 9:
two tunnels and an arch handle per cross-tunnel.
"""

import numpy as np

from .whole_parts import LIGHTHOUSE, topology, whole_arches

TITLE = "Whole with three cross-tunnels"
SECTION = 5
FIGURE = "10c"
SYMMETRY = "Cs"
EXPECT = topology(tunnels=3)
LEVELS = 3
#: along the mirror plane, from above the middle arch, the outer two beside it
VIEW = {"elevation": 50.0, "azimuth": 180.0}
#: the quarter and half turns about z
QUARTER = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
HALF = np.diag((-1.0, -1.0, 1.0))


def build():
    return whole_arches("Whole Three", levels=LEVELS, periods=4, turn=-67.5,
                        images=(np.eye(3), QUARTER, HALF), gabo_radius=10.3, amplitude=0.5,
                        radii=LIGHTHOUSE["radii"], feet=LIGHTHOUSE["feet"], roll=3)
