"""The core's print-check problems worded for the artist (a ``core.check_wording.Wording``):
sizes in millimetres of the print, volumes in mm³, and places on the artist's
objects instead of indices of the subdivided surface: a feature by its name
(its faces are generated, so there is nothing in it to select), the connector
by the indices of its own faces. What the messages name is what Select Problem
selects."""

import numpy as np

from ..bl import units
from ..core.check_wording import Wording
from ..core.reports import Problem
from ..core.errors import listing


def _and(items):
    return items[0] if len(items) == 1 else f"{', '.join(items[:-1])} and {items[-1]}"


class ObjectWording(Wording):
    """Wording on the objects an ``assembly.combine.Assembly`` was gathered from."""

    def __init__(self, assembly, mm_per_unit):
        self.assembly, self.mm_per_unit = assembly, mm_per_unit
        #: the connector's part number (it comes last), or None without one
        self.connector = len(assembly.parts) - 1 if assembly.connector_positions is not None \
            else None
        #: part number → the control faces of it named so far, parts in the order named
        self.named = {}

    def length(self, value):
        return units.millimetres(value * self.mm_per_unit)

    def volume(self, value):
        return units.print_volume(value, self.mm_per_unit)

    def vertex(self, surface, vertex):
        """A surface vertex: the objects (connector faces) of the faces around it."""
        return self.faces(surface, surface.he.face[surface.he.vert == vertex])

    def faces(self, surface, faces):
        # surface face → the control face it was subdivided from → the part it came from
        origin = self.assembly.face_origin[np.unique(surface.control_face[faces])]
        said = []
        for part in dict.fromkeys(origin[:, 0].tolist()):
            own = np.unique(origin[origin[:, 0] == part, 1])
            self.named.setdefault(part, set()).update(own.tolist())
            name = self.assembly.parts[part].name
            said.append(f"{name} faces {listing(own)}" if part == self.connector else name)
        return _and(said)

    def problem(self):
        """What Select Problem selects (a ``Problem``): every connector face named, else the
        first feature named (as an object); None if nothing was named."""
        if not self.named:
            return None
        part = self.connector if self.connector in self.named else next(iter(self.named))
        return Problem(self.assembly.parts[part].name, "face", tuple(sorted(self.named[part])))
