"""Single-Sided Interruption: Interruption's foot, vessel and three tunnels under a stretched Möbius rim.

Section 7, Fig. 17: Séquin replaces the bent oval border loop of
*Interruption* by a stretched version of the Möbius rim and keeps the same
internal combination of three tunnels. Here the vessel, funnel and tunnels
are those of ``interruption`` (``interruption_parts.tunnelled_vessel``); the
``moebius_rim``, turned 90° about x so that its figure-8 opens into a saddle
oval over the vessel's mouth, is hung on as in ``moebius_rim_sculpture``:
the wall rises to half of the ribbon's one edge loop, and the ribbon bridges
a notch at the front.

Topology: the features are annuli (funnel, three tunnels; χ = 0) and a
Möbius band (the rim; χ = 0, one border loop). The wall is a sphere with
eight boundary loops (funnel top, six tunnel ends, and its top: the rim's
attached half-edge closed by the notch), χ = 2 − 8 = −6. Gluing along seven
circles adds nothing; gluing to the ribbon along an arc subtracts 1:
χ = −7. Borders: the foot, and the ribbon's free half-edge with the notch:
b = 2. The Möbius band makes it single-sided: s = 1. Genus (2 − χ − b)/s =
(2 + 7 − 2)/1 = 7 cross-caps: Interruption's three handles (each two
cross-caps on a single-sided surface) and the rim's one.
"""

from ..modeling import Sculpt
from .interruption_parts import COLUMNS, hang_from_moebius_rim, tunnelled_vessel

TITLE = "Single-Sided Interruption"
SECTION = 7
FIGURE = "17"
SYMMETRY = "C1"
EXPECT = {"borders": 2, "sides": 1, "euler": -7, "genus": 7}
#: made to be single-sided (section 7)
PAPER = {"sides": 1}
LEVELS = 3
VIEW = {"elevation": 20.0, "azimuth": 160.0}
#: the stages of the modelling its figures show (Fig. 17a; ``--stage``)
STAGES = ("quads",)

#: quads along the rim: its attached half is COLUMNS - 3 long, 3 columns run under the bridge
SEGMENTS = COLUMNS - 2
BRIDGE = 1


def build():
    s = Sculpt("Single-Sided Interruption", levels=LEVELS, thickness_mm=2.0, mm_per_unit=22.0)
    sheet, last = tunnelled_vessel(s)
    rim = s.feature("moebius_rim", name="Möbius Rim", location=(0.0, 0.0, 5.9),
                    rotation=(90.0, 0.0, 0.0), size=2.0, stretch=3.5, undulation=0.45,
                    width=0.5, segments=SEGMENTS)
    hang_from_moebius_rim(sheet, last, rim, BRIDGE, rows=5, notch_depth=0.1)
    sheet.build()
    return s.collection
