"""Feature generators, one module per feature kind: its parameters, patches
(shape formulas), ports and expected topology, as a ``feature.Kind``.

Kinds and their numpy evaluation need no bpy; ``nodes`` turns a kind into a
Geometry Nodes group inside Blender.
"""

from . import branching_tunnel
from . import bulb
from . import cross_tunnel
from . import dyck
from . import free_rim
from . import funnel
from . import gabo
from . import moebius_rim
from . import rim
from . import saddle
from . import sweep
from . import toroid
from . import tunnel
from . import tunnel_chain
from . import twisted_rim

#: every feature kind, by name, in menu order
KINDS = {k.name: k for k in (
    funnel.KIND,
    tunnel.KIND,
    branching_tunnel.KIND,
    bulb.KIND,
    toroid.SEGMENT,
    toroid.END,
    rim.KIND,
    twisted_rim.KIND,
    free_rim.KIND,
    gabo.KIND,
    moebius_rim.KIND,
    sweep.KIND,
    saddle.KIND,
    cross_tunnel.KIND,
    tunnel_chain.KIND,
    dyck.DYCK_DISK,
    dyck.DYCK_DISK4,
)}
