"""Loops round a Dyck disk's rim (sections 8 and 9): a tube from a stub on
one side of an upright disk to a stub on its other side.

A tube between two ports (``Sculpt.tube``) is one cubic curve along both
stubs' axes, which from opposite sides would run straight through the
disk. So each loop passes a short upright ``tunnel`` straight below (or
above) the disk, beyond its rim: one tube arches from the upper-side stub
into the tunnel's end on that side, and one from the lower-side stub into
the tunnel's other end. The disk stands in the xz plane (made with
``DISK_ROTATION``, its upper side facing -y), so the half-turn about z that
swaps the two stubs maps the loop onto itself.

A loop is an annulus made of three (the tunnel and two tubes, χ = 0, glued
along circles, χ = 0): it adds nothing to χ and closes two stub ends. It
leaves the disk's upper side and comes back on the lower side, so it turns
the surface over.
"""

from ..modeling import Sculpt

#: a disk's rotation (degrees): its plane the xz plane, its upper side facing -y
DISK_ROTATION = (90.0, 0.0, 0.0)
#: the tubes' rows are this many times as long as their loops' edges
ROW_LENGTH = 1.5


#: the tunnels' radius (a stub's) and length, and their centres' distance from the disk's
TUNNEL_RADIUS, TUNNEL_LENGTH, REACH = 0.3, 0.6, 1.9


def looped_disk(name, kind, loops, *, levels):
    """A sculpture of one upright ``kind`` disk (at its defaults) with
    ``loops``, each (up stub, down stub, +1 above the disk or -1 below);
    returns its collection."""
    s = Sculpt(name, levels=levels, thickness_mm=1.6, mm_per_unit=20.0)
    disk = s.feature(kind, name="Disk", rotation=DISK_ROTATION)
    for k, (up, down, side) in enumerate(loops, start=1):
        rim_loop(s, disk, up, down, side * REACH, name=f"Loop {k}")
    return s.collection


def rim_loop(s: Sculpt, disk, up, down, height, *, name):
    """A loop from stub ``up`` to stub ``down`` of ``disk`` (standing at the
    origin, turned by DISK_ROTATION) through a tunnel centred on the z axis
    at ``height`` (beyond the rim)."""
    tunnel = s.feature("tunnel", name=name, location=(0.0, 0.0, height),
                       rotation=DISK_ROTATION, waist_radius=TUNNEL_RADIUS,
                       end_radius_a=TUNNEL_RADIUS, end_radius_b=TUNNEL_RADIUS,
                       length=TUNNEL_LENGTH, segments=s.port_length(disk, up), rings=2)
    # the tunnel's end_b faces -y, the upper side; both tubes run from their
    # stub, so the half-turn maps one's construction onto the other's
    s.tube(disk, up, tunnel, "end_b", row_length=ROW_LENGTH)
    s.tube(disk, down, tunnel, "end_a", row_length=ROW_LENGTH)
    return tunnel
