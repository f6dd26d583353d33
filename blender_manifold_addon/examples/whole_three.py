"""Three cross-tunnels bridging valleys of a saddle inside a 4-period Gabo ribbon.

Section 5, Fig. 10c-d: three cross-tunnels side by side, wrapped in a
4-period Gabo curve, the voids between ribbon and tunnels filled.

Construction (``whole_parts``): the film spanned inside the ribbon's inner
edge has four valleys seen from above and four from below; the three
cross-tunnels bridge three neighbouring valleys seen from above (valleys
seen from above and from below alternate, so no two of these share a
flank). The mirror through the middle one would swap that collar's rims,
which a cross-tunnel does not allow (see ``whole``): no symmetry (C1).

Topology: the film is a sphere with seven holes (the ribbon's inner edge and
six collar rims), χ = -5; three cross-tunnels χ = -12; the ribbon χ = 0:
χ = -17. One border (the ribbon's outer edge), two-sided, genus =
(2 + 17 - 1)/2 = 9: two tunnels and a collar handle per cross-tunnel.
"""

from .whole_parts import topology, whole_like

TITLE = "Whole with three cross-tunnels"
SECTION = 5
FIGURE = "10c"
SYMMETRY = "C1"
EXPECT = topology(tunnels=3)
LEVELS = 3


def build():
    return whole_like("Whole Three", periods=4, valleys=((0, True), (1, True), (2, True)),
                      levels=LEVELS)
