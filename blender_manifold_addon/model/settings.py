"""A sculpture's build settings as a value.

``BuildSettings.of(collection)`` reads them off the sculpture; ``dataclasses.replace`` makes
an override (the batch's ``--levels`` and ``--thickness``) without writing into the scene.
The build takes the value and the fingerprint hashes it, so a result records exactly what it
was built with. ``SETTINGS`` says each one's label, meaning, unit, range and default once:
the sculpture's properties, the preferences and the batch's ``--help`` are made from it
(and ``SKELETON_STAGES`` the batch's ``--stage`` choices and their help).

No bpy here: the batch's option parser reads these before Blender's data is loaded.
"""

from dataclasses import astuple, dataclass, fields

from .. import names


@dataclass(frozen=True)
class Setting:
    """What one build setting is: for the property, the preference and ``--help``."""
    label: str
    description: str
    default: object
    min: float | None = None
    max: float | None = None
    soft_max: float | None = None


SETTINGS: dict[str, Setting] = {
    "levels": Setting("Levels", "Catmull-Clark levels before thickening; each level "
                      "quadruples the faces", names.LEVELS, 0, names.MAX_LEVELS, 5),
    "thickness_mm": Setting("Thickness (mm)", "Printed wall thickness, in millimetres",
                            names.THICKNESS_MM, 0.01, None, 20.0),
    "mm_per_unit": Setting("Scale (mm per unit)", "Printed size of one Blender unit, for the "
                           "wall thickness and exports", names.MM_PER_UNIT, 1e-3, None, 1000.0),
    "even": Setting("Even Thickness", "Keep the wall thickness measured across the wall", True),
    "keep_corners": Setting("Keep Corners", "Border vertices with one face stay put", False),
    "symmetry": Setting("Symmetry", "The group whose copies of the features and connector make "
                        "the whole sculpture from the part modelled", "NONE"),
    "symmetry_order": Setting("Order", "n of Cn, Cnv, Cnh, Dn, Dnh, Dnd, and of S2n (turns by 180°/n)", names.SYMMETRY_ORDER, 1, 24),
    "weld_features": Setting("Merge Coinciding Borders", "Weld feature border vertices that lie "
                             "on top of each other", False),
}

#: what a skeleton picture (the batch's ``--skeleton-png``) can show instead of the whole
#: control mesh, ``--stage``: the stages the paper tells its method with
#: (``assembly.stages``)
SKELETON_STAGES: dict[str, str] = {
    "features": "the features alone (Figs. 8b, 11a)",
    "quads": "the features and the connecting faces that touch them, the first quads "
             "(Figs. 8c, 17a)",
    "piece": "the features and the one piece of connecting mesh the symmetry copies, before "
             "its copies (Fig. 11b)",
}


@dataclass(frozen=True)
class BuildSettings:
    """Everything a build reads of the sculpture's settings."""
    levels: int = SETTINGS["levels"].default
    thickness_mm: float = SETTINGS["thickness_mm"].default
    mm_per_unit: float = SETTINGS["mm_per_unit"].default
    even: bool = SETTINGS["even"].default
    keep_corners: bool = SETTINGS["keep_corners"].default
    symmetry: str = SETTINGS["symmetry"].default
    symmetry_order: int = SETTINGS["symmetry_order"].default
    weld_features: bool = SETTINGS["weld_features"].default

    @classmethod
    def of(cls, collection) -> "BuildSettings":
        """The settings of the sculpture ``collection`` now."""
        s = getattr(collection, names.SCULPTURE_SETTINGS)
        return cls(**{name: getattr(s, name) for name in NAMES})

    @property
    def thickness(self) -> float:
        """The wall in model units, as the core takes it."""
        return self.thickness_mm / self.mm_per_unit

    def digest(self) -> bytes:
        return repr(astuple(self)).encode()


#: the settings' names, in the order of ``BuildSettings``
NAMES = tuple(f.name for f in fields(BuildSettings))
