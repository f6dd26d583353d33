"""Shared construction of the section-5 sculptures (*Whole*, its one- and
three-tunnel variants, *The Lighthouse*): cross-tunnels standing as arches
in the valleys of a saddle-shaped film spanned inside an undulating Gabo
ribbon.

The Gabo ribbon stands on its sphere (tilt 90°), so its inner edge is a
Gabo curve a little inside the sphere; the film is at first the cone over
that edge from the centre: its rays are the ribbon's own directions, so
film and ribbon meet smoothly. Over the n periods the cone rises and falls
n times; seen from above, each dip is a valley between two steep flanks
(where the curve crosses the equator), and seen from below each rise is
one.

The film is a polar grid of quads: a square grid in the middle (or the top
of a funnel, for *The Lighthouse*) with 24 vertices round its edge, one
ring of pentagons doubling that to 48, then rings of 48 quads out to the
ribbon. A hole is a block of those quads taken out (16 edge vertices),
joined by 16 quads to the 16 of a collar rim. The free
vertices are then smoothed (each moved towards the mean of its neighbours,
the ribbon, funnel and rim vertices held), which bends the film round the
holes.

Each collar lies along the floor of its valley, in the valley's mirror
plane (``Arches``): an elbow at each end of the collar turns into a hole in
the valley's floor, so the cross-tunnel stands over the floor (or hangs
under it) as an arch. Its tube meets the film from one side at both feet: a
handle, so the surface stays two-sided. (Laid across a valley, from flank
to flank, a collar is mapped onto itself by the valley's mirror with its
ends swapped, which no cross-tunnel allows.)

Topology: see ``topology``.
"""

import math

import numpy as np

from ..modeling import Sculpt

#: spokes of the film's outer rings, and of the ribbon
SPOKES = 48
#: vertices round the film's middle (a 6 × 6 square grid, or a funnel's top)
INNER = 24
#: a hole is HOLE × HOLE quads: 2·(HOLE + HOLE) = 16 vertices, a collar rim's
HOLE = 4
#: the flange round a collar rim: this many times the rim's radius
FLANGE = 1.5


def topology(tunnels, funnels=0):
    """EXPECT of a film with ``tunnels`` cross-tunnels and ``funnels`` funnels
    inside a Gabo ribbon: the film has h = 1 + 2·tunnels + funnels holes,
    χ = (2 - h) - 4·tunnels; borders are the ribbon's outer edge and the
    funnels' bottoms; two-sided."""
    holes = 1 + 2 * tunnels + funnels
    euler = (2 - holes) - 4 * tunnels
    borders = 1 + funnels
    return {"borders": borders, "sides": 2, "euler": euler, "genus": (2 - euler - borders) // 2}


def valley(periods, number, above):
    """The two flank spokes of a valley: the ``number``-th dip of the Gabo
    curve (seen from above) or rise (seen from below), z = sin(n·t)·c."""
    quarter = SPOKES // (4 * periods)
    centre = (3 if above else 1) * quarter + number * SPOKES // periods
    return (centre - quarter) % SPOKES, (centre + quarter) % SPOKES


def cone(edge, s, spoke):
    return s * edge[spoke % SPOKES]


def cross_tunnel_margin(length, radius, flare, separation=None):
    """collar_margin that makes a cross-tunnel of ``radius`` ``length`` long
    (``separation`` by default 0.9 radii)."""
    separation = 0.9 * radius if separation is None else separation
    half = min(0.35 * separation, radius * math.pi / 8)
    return length / 2 - separation / 2 - half


class Film:
    """The film's grid: rings of vertex ids, faces, and the vertices held."""

    def __init__(self, edge, radii, inner=None):
        """``edge``: the ribbon's inner edge, SPOKES points; ``radii``: the
        cone fraction s of ring 0 (INNER vertices) and of the rings of
        SPOKES after it; the last ring is the edge itself. Ring 0 is
        ``inner`` (INNER points, held) if given, else the edge of a square
        grid."""
        self.rings, self.xyz, self.faces, self.spoke = [], [], [], []
        for j, s in enumerate(radii):
            count = INNER if j == 0 else SPOKES
            step = SPOKES // count
            self.rings.append(np.arange(count) + len(self.xyz))
            self.xyz += [cone(edge, s, i * step) for i in range(count)]
            self.spoke += [i * step for i in range(count)]
        self.xyz = np.array(self.xyz)
        self.held = set(self.rings[-1].tolist())
        if inner is not None:
            self.xyz[self.rings[0]] = inner
            self.held |= set(self.rings[0].tolist())
        self.cells, self.rims = {}, []
        a, b = self.rings[0], self.rings[1]
        for i in range(INNER):
            self.faces.append([a[i], a[(i + 1) % INNER], b[(2 * i + 2) % SPOKES], b[2 * i + 1],
                               b[2 * i]])
        for j in range(1, len(self.rings) - 1):
            a, b = self.rings[j], self.rings[j + 1]
            for k in range(SPOKES):
                self.cells[j, k] = len(self.faces)
                self.faces.append([a[k], a[(k + 1) % SPOKES], b[(k + 1) % SPOKES], b[k]])
        if inner is None:
            self._square()

    def _square(self):
        """A 6 × 6 grid inside ring 0, whose middle of the +x side is ring 0's
        first vertex (so the grid keeps the mirror and 2-fold symmetries)."""
        m = INNER // 4
        walk = ([(m, b) for b in range(m)] + [(a, m) for a in range(m, 0, -1)]
                + [(0, b) for b in range(m, 0, -1)] + [(a, 0) for a in range(m)])
        walk = walk[m // 2:] + walk[:m // 2]
        ids = {ab: self.rings[0][i] for i, ab in enumerate(walk)}
        extra = []
        for a in range(1, m):
            for b in range(1, m):
                ids[a, b] = len(self.xyz) + len(extra)
                extra.append((0.0, 0.0, 0.0))
        self.xyz = np.vstack([self.xyz, extra])
        self.spoke += [0] * len(extra)
        for a in range(m):
            for b in range(m):
                # wound as the rings are, so that smoothing weighs every edge once
                self.faces.append([ids[a, b], ids[a, b + 1], ids[a + 1, b + 1], ids[a + 1, b]])

    def hole(self, ring, spoke, rim, wide=HOLE // 2, flange=FLANGE):
        """Take out the quads round vertex (ring, spoke), ``wide`` spokes to
        either side and len(rim)/4 - ``wide`` rings (so that the block's edge
        has as many vertices as the rim), and join the block's edge to ``rim``,
        matched to it without twist, through a flat flange ``flange`` times
        the rim's size."""
        w, h = wide, len(rim) // 4 - wide
        for j in range(ring - h, ring + h):
            for d in range(-w, w):
                self.faces[self.cells[j, (spoke + d) % SPOKES]] = None
        r = lambda j, k: self.rings[j][k % SPOKES]  # noqa: E731
        lo, hi = ring - h, ring + h
        edge = ([r(lo, spoke + d) for d in range(-w, w)]
                + [r(j, spoke + w) for j in range(lo, hi)]
                + [r(hi, spoke - d) for d in range(-w, w)]
                + [r(j, spoke - w) for j in range(hi, lo, -1)])
        ids = np.arange(len(rim)) + len(self.xyz)
        self.xyz = np.vstack([self.xyz, rim])
        self.rims.append(ids)
        self.spoke += [spoke] * len(rim)
        self.held |= set(ids.tolist())
        best = None
        for order in (ids, ids[::-1]):
            for shift in range(len(rim)):
                pair = np.roll(order, -shift)
                cost = np.sum((self.xyz[edge] - self.xyz[pair]) ** 2)
                if best is None or cost < best[0]:
                    best = cost, pair, order[0] != ids[0]
        pair = best[1]
        # the block's edge becomes a flat flange round the rim, continuing its
        # flare; the film then bends to meet it
        centre = rim.mean(axis=0)
        self.xyz[edge] = centre + flange * (self.xyz[pair] - centre)
        self.held |= set(edge)
        n = len(edge)
        for i in range(n):
            self.faces.append([edge[i], edge[(i + 1) % n], pair[(i + 1) % n], pair[i]])
        # these faces run along the rim against its order unless it was reversed
        self.along = best[2]

    def tube(self, rings):
        """Extend the last hole's rim by a tube through ``rings`` (each as
        many points as the rim, in its order), held; the last ring becomes
        that hole's rim."""
        previous = self.rims[-1]
        for ring in rings:
            ids = np.arange(len(ring)) + len(self.xyz)
            self.xyz = np.vstack([self.xyz, ring])
            self.spoke += [self.spoke[previous[0]]] * len(ring)
            self.held |= set(ids.tolist())
            n = len(ring)
            for i in range(n):
                a, b = (previous[i], previous[(i + 1) % n]), (ids[i], ids[(i + 1) % n])
                self.faces.append([a[1], a[0], b[0], b[1]] if self.along else
                                  [a[0], a[1], b[1], b[0]])
            previous = ids
        self.rims[-1] = previous

    def smooth(self, iterations, rate=0.5):
        """Move the free vertices towards the mean of their neighbours."""
        edges = np.array([(f[i], f[(i + 1) % len(f)]) for f in self.kept() for i in range(len(f))])
        free = np.ones(len(self.xyz), bool)
        free[list(self.held)] = False
        count = np.bincount(edges[:, 0], minlength=len(self.xyz)).astype(float)
        for _ in range(iterations):
            total = np.zeros_like(self.xyz)
            np.add.at(total, edges[:, 0], self.xyz[edges[:, 1]])
            mean = total / np.maximum(count, 1)[:, None]
            self.xyz[free] += rate * (mean[free] - self.xyz[free])

    def kept(self):
        return [f for f in self.faces if f is not None]

    def rim(self, number):
        """Ids of the ``number``-th hole's rim vertices, in rim order."""
        return [int(v) for v in self.rims[number]]


def add_patch(s, xyz, faces, anchors):
    """The faces as connector faces: vertices in ``anchors`` (id -> port
    vertex) anchored, the others free at ``xyz``; unused vertices left out."""
    keep = np.unique(np.concatenate([np.asarray(f) for f in faces]))
    new = np.full(len(xyz), -1)
    new[keep] = np.arange(len(keep))
    s.patch([anchors.get(int(v), xyz[v]) for v in keep],
            [[int(new[v]) for v in f] for f in faces])


#: shared by every piece: the ribbon's amplitude (a latitude) and width, the collars' flare
SIZES = dict(amplitude=0.85, width=0.8, flare=0.15)


def gabo_values(periods, radius, amplitude=SIZES["amplitude"]):
    return dict(radius=radius, amplitude=amplitude, periods=periods,
                width=SIZES["width"], tilt=math.pi / 2, segments=SPOKES)


def finish(s, film, anchors, rims, smoothing):
    """Smooth the film, anchor its vertices on the ribbon (``anchors``) and
    on each hole's rim (``rims``: (tunnel, port) in hole order) to those
    ports, and add it to ``s``; returns the collection."""
    film.smooth(smoothing)
    for number, (tunnel, port) in enumerate(rims):
        anchors.update({v: Sculpt.on_port(tunnel, port, slot)
                        for slot, v in enumerate(film.rim(number))})
    add_patch(s, film.xyz, film.kept(), anchors)
    return s.collection


#: *Whole* (``whole_arches``): the film's rings, with an arch's feet on rings
#: 2 and 8 (hole blocks of 6 × 2 and 4 × 4 quads, a free ring between them);
#: the collar radius, tunnel separation (in collar radii), waists and quads
#: along each tunnel; the elbows' bend (in rim radii) and legs (in collar
#: radii). The collar has the smallest radius whose tunnels' mouths print
#: (their bends stay wider than the wall's half thickness), and the valley
#: just holds its arch, so the ribbon is larger than the other pieces'.
#: Four quads along a tunnel rather than the kind's six round its mouths
#: more gently, enough for waists of 2 mm rather than 1.5: at level 3 the
#: mouths bend by about 0.8 mm (a wall over 1.6 mm folds them), at level 2
#: by about 0.9 mm (over 1.7 mm), where six quads and 1.5 mm waists bent by
#: 0.76 mm and most Jitters of 2 % of *The Lighthouse* folded them
ARCH = dict(radii=(0.06, 0.13, 0.307, 0.47, 0.53, 0.58, 0.637, 0.72, 0.8, 0.88, 0.963, 1.0),
            feet=(2, 8), wide=(3, 2), collar_radius=0.8, separation=1.15, waist=0.2, rings=4,
            bend=1.3, leg=0.6, flange=1.5, steps=4, smoothing=40, gabo_radius=9.0)


def arch(rim, axis, up, bend, leg, steps):
    """Rings of an elbow from a collar's ``rim`` (pointing along ``axis``,
    away from the collar) turning by 90° towards -``up`` about a pivot
    ``bend`` below the collar's axis, then straight down by ``leg``: the
    rings run from that foot to the rim itself."""
    centre = rim.mean(axis=0)
    pivot = centre - bend * up
    rings = []
    for k in range(steps + 1):
        phi = 0.5 * math.pi * k / steps
        # the rotation in the (up, axis) plane taking up to cos·up + sin·axis
        rel = rim - pivot
        a, b = rel @ up, rel @ axis
        rest = rel - np.outer(a, up) - np.outer(b, axis)
        c, s = math.cos(phi), math.sin(phi)
        rings.append(pivot + rest + np.outer(a * c - b * s, up) + np.outer(a * s + b * c, axis))
    rings.append(rings[-1] - leg * up)
    return rings[::-1]


class Arches:
    """Cross-tunnels standing as arches over valley floors (see ``arch``):
    the frame of the first, at the dip ``spoke`` of the ribbon's ``edge``,
    and the film's feet for it and for its images under other elements."""

    def __init__(self, edge, spoke, radii=ARCH["radii"], feet=ARCH["feet"], above=True):
        self.rings = feet
        self.spoke, self.r = spoke, ARCH["collar_radius"]
        ray = edge[spoke] / np.linalg.norm(edge[spoke])
        up = np.cross(ray, np.cross((0.0, 0.0, 1.0), ray))
        # the side of the film the arch stands on: above a valley seen from
        # above, below one seen from below
        self.ray, self.up = ray, (1 if above else -1) * up / np.linalg.norm(up)
        self.bend = ARCH["bend"] * self.r * (1 + SIZES["flare"])
        self.leg = ARCH["leg"] * self.r
        # the collar's ends: a bend beyond each foot along the ray
        ends = [radii[f] * np.linalg.norm(edge[spoke]) for f in feet]
        ends = ends[0] + self.bend, ends[1] - self.bend
        self.length, self.separation = ends[1] - ends[0], ARCH["separation"] * self.r
        # collar (local z) along the ray, lower tunnel (local y) across the
        # valley, upper tunnel (local x) along its normal: the valley's mirror
        # keeps it
        m = np.eye(4)
        m[:3, 2], m[:3, 1] = ray, np.cross((0.0, 0.0, 1.0), ray) / np.linalg.norm(ray[:2])
        m[:3, 0] = np.cross(m[:3, 1], ray)
        m[:3, 3] = 0.5 * (ends[0] + ends[1]) * ray + (self.bend + self.leg) * self.up
        self.matrix = m

    def tunnel(self, s, name, g=np.eye(3)):
        """The cross-tunnel, moved by ``g``."""
        matrix = np.eye(4)
        matrix[:3, :3] = g
        return s.feature("cross_tunnel", name=name, matrix=matrix @ self.matrix,
                         collar_radius=self.r, separation=self.separation,
                         flare=SIZES["flare"], upper_radius=ARCH["waist"],
                         lower_radius=ARCH["waist"], rings=ARCH["rings"],
                         collar_margin=cross_tunnel_margin(self.length, self.r, SIZES["flare"],
                                                           self.separation))

    def feet(self, film, ports, g, spoke):
        """The holes and elbows in ``film`` for the tunnel moved by ``g`` to
        the valley at ``spoke``, whose ports' points are ``ports`` (bottom,
        top)."""
        axis, up = g @ self.ray, g @ self.up
        for points, ring, wide, sign in zip(ports, self.rings, ARCH["wide"], (-1, 1)):
            rings = arch(points, sign * axis, up, self.bend, self.leg, ARCH["steps"])
            film.hole(ring, spoke, rings[0], wide, ARCH["flange"])
            film.tube(rings[1:])


def whole_arches(name, *, levels, periods=3, turn=0.0, images=(np.eye(3),), thickness_mm=1.5,
                 mm_per_unit=10.0, gabo_radius=ARCH["gabo_radius"], radii=ARCH["radii"],
                 feet=ARCH["feet"], roll=0, amplitude=SIZES["amplitude"]):
    """Cross-tunnels standing as arches (``Arches``) in valleys of the saddle
    inside a Gabo ribbon of ``periods``, ``gabo_radius`` and ``amplitude``, turned by
    ``turn`` degrees about z: one over the floor of the first valley seen
    from above and its images under the matrices ``images`` (the first the
    identity), each in the valley its image lands in. Each collar lies in its
    valley's mirror plane along the floor's ray, and an elbow at each of its
    ends turns into a hole in the floor. The film's rings are at ``radii``,
    the arches' feet on rings ``feet``; its spoke k runs to the ribbon's edge
    point k + ``roll`` (a mirror through spoke S keeps the film's middle
    square grid only where S is a multiple of 6)."""
    s = Sculpt(name, levels=levels, thickness_mm=thickness_mm, mm_per_unit=mm_per_unit)
    ribbon = s.feature("gabo", name="Gabo Ribbon", rotation=(0.0, 0.0, turn),
                       **gabo_values(periods, gabo_radius, amplitude))
    edge = np.roll(s.port_points(ribbon, "edge_a"), -roll, axis=0)
    film = Film(edge, radii)
    anchors = {int(v): Sculpt.on_port(ribbon, "edge_a", (k + roll) % SPOKES)
               for k, v in enumerate(film.rings[-1])}
    arches = Arches(edge, (sum(valley(periods, 0, True)) // 2 - roll) % SPOKES, radii, feet)
    rims = []
    for number, g in enumerate(images):
        tunnel = arches.tunnel(s, f"Cross Tunnel {number + 1}", g)
        spoke = int(np.argmin(np.linalg.norm(edge - g @ edge[arches.spoke], axis=1)))
        arches.feet(film, [s.port_points(tunnel, port) for port in ("bottom", "top")], g, spoke)
        rims += [(tunnel, "bottom"), (tunnel, "top")]
    return finish(s, film, anchors, rims, ARCH["smoothing"])


#: *The Lighthouse*: its ribbon, a little larger than *Whole*'s, leaves room
#: between the funnel's top (ring 0) and each arch's inner foot; the arch
#: itself is *Whole*'s (``ARCH``)
LIGHTHOUSE = dict(gabo_radius=10.0, radii=(0.09, 0.14, 0.183, 0.33, 0.477, 0.53, 0.58, 0.627,
                                            0.7, 0.773, 0.846, 0.92, 1.0), feet=(3, 9))


def lighthouse_arches(name, *, levels, thickness_mm=1.5, mm_per_unit=10.0, funnel_height=9.4,
                      funnel_bottom=4.5, funnel_flare=0.3, funnel_rings=4):
    """*The Lighthouse* with C3v: an arch (``Arches``) hanging under the
    floor of each valley of a 3-period Gabo ribbon's saddle seen from below,
    a funnel below its middle as a stand. Ribbon and funnel are turned by
    -30° about z, so that the rises lie on the mirrors of C3v as
    ``symmetry`` orients it (through 0°, 120° and 240°). Built as one sixth,
    from 0° to 60° round z, with CYCLIC_MIRROR symmetry of order 3: the
    ribbon and the funnel are kept once, the cross-tunnel (on the mirror at
    0°) once per coset of that mirror, three times; the sixth's film, with
    half of the arch's elbows, is copied six times."""
    s = Sculpt(name, levels=levels, thickness_mm=thickness_mm, mm_per_unit=mm_per_unit,
               symmetry="CYCLIC_MIRROR", order=3)
    turn = (0.0, 0.0, -30.0)
    ribbon = s.feature("gabo", name="Gabo Ribbon", rotation=turn,
                       **gabo_values(3, LIGHTHOUSE["gabo_radius"]))
    edge = s.port_points(ribbon, "edge_a")
    radii = LIGHTHOUSE["radii"]
    stand = s.feature("funnel", name="Funnel", location=(0.0, 0.0, -funnel_height),
                      rotation=turn, bottom_radius=funnel_bottom,
                      top_radius=radii[0] * float(np.linalg.norm(edge[0])),
                      height=funnel_height, flare=funnel_flare, segments=INNER,
                      rings=funnel_rings)
    film = Film(edge, radii, inner=s.port_points(stand, "top"))
    arches = Arches(edge, sum(valley(3, 0, False)) // 2, radii, LIGHTHOUSE["feet"], above=False)
    tunnel = arches.tunnel(s, "Cross Tunnel")
    ports = [s.port_points(tunnel, port) for port in ("bottom", "top")]
    for turns in range(3):
        g = turned(np.eye(3), turns).T
        arches.feet(film, [p @ g.T for p in ports], g, arches.spoke + turns * SPOKES // 3)
    film.smooth(ARCH["smoothing"])
    # the sixth: faces whose middle lies between the mirrors at 60° and 120°;
    # vertices on those mirrors put on them exactly, so that the copies weld
    low, high = 0.0, math.radians(60.0)
    faces = [f for f in film.kept()
             if low < math.atan2(*film.xyz[f].mean(axis=0)[1::-1]) < high]
    for angle in (low, high):
        normal = np.array([-math.sin(angle), math.cos(angle), 0.0])
        off = film.xyz @ normal
        near = np.abs(off) < 1e-4 * LIGHTHOUSE["gabo_radius"]
        film.xyz[near] -= np.outer(off[near], normal)
    anchors = {int(v): Sculpt.on_port(ribbon, "edge_a", k) for k, v in enumerate(film.rings[-1])}
    anchors.update({int(v): Sculpt.on_port(stand, "top", k) for k, v in enumerate(film.rings[0])})
    for number, port in enumerate(("bottom", "top")):
        anchors.update({v: Sculpt.on_port(tunnel, port, slot)
                        for slot, v in enumerate(film.rim(number))})
    add_patch(s, film.xyz, faces, anchors)
    return s.collection


def turned(points, turns):
    """``points`` rotated by ``turns`` thirds of a turn about z."""
    c, s = math.cos(2 * math.pi * turns / 3), math.sin(2 * math.pi * turns / 3)
    return points @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
