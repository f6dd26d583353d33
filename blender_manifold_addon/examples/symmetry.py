"""Point groups named in Schönflies notation, as the examples state theirs
(``SYMMETRY``), oriented as the sculptures are built: the main axis along z,
the two-fold axes of D_n starting with x, the mirrors of C_nv starting with
the xz plane, T and O with their two- or four-fold axes along x, y and z.

``elements("C3v")`` gives the group's 3×3 matrices, identity first."""

import re

import numpy as np

from ..assembly.symmetry import closure, mirror, rotation

INVERSION = -np.eye(3)
HORIZONTAL = mirror((0, 0, 1))
BODY_DIAGONAL = rotation((1, 1, 1), 2 * np.pi / 3)


def generators(name):
    """Matrices that generate the group ``name``: C1, Ci, Cs (mirror in the
    yz plane), Cn, Cnv, Cnh, Dn, Dnh, Dnd, T, Td, Th, O, Oh."""
    if name == "Ci":
        return [INVERSION]
    if name == "Cs":
        return [mirror((1, 0, 0))]
    cubic = {"T": [BODY_DIAGONAL, rotation((0, 0, 1), np.pi)],
             "O": [BODY_DIAGONAL, rotation((0, 0, 1), np.pi / 2)]}
    cubic.update({"Th": cubic["T"] + [INVERSION], "Td": cubic["T"] + [mirror((1, -1, 0))],
                  "Oh": cubic["O"] + [INVERSION]})
    if name in cubic:
        return cubic[name]
    match = re.fullmatch(r"([CD])([1-9][0-9]*)([vhd]?)", name)
    if not match:
        raise ValueError(f"unknown point group {name!r}")
    kind, n, extra = match.group(1), int(match.group(2)), match.group(3)
    out = [rotation((0, 0, 1), 2 * np.pi / n)]
    if kind == "D":
        out.append(rotation((1, 0, 0), np.pi))
    if extra == "v":
        out.append(mirror((0, 1, 0)))
    if extra == "h":
        out.append(HORIZONTAL)
    if extra == "d":
        # the mirrors halfway between the two-fold axes
        half = np.pi / (2 * n)
        out.append(mirror((-np.sin(half), np.cos(half), 0)))
    return out


def elements(name):
    return closure(generators(name))
