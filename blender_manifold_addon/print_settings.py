"""What the print checks hold a piece to and how it is printed: the printer
(add-on preferences, overridable per sculpture), the pose and the scale.

``PrinterFields`` holds the printer's properties once, for both the
preferences and a sculpture's override; their defaults are
``core.printer.PrinterSettings``' (where they come from is said there)."""

import bpy

from .core.pose import MODES
from .core.printer import PrinterSettings

DEFAULT = PrinterSettings()

POSE_ITEMS = [
    ("model", "As modelled", "Print the piece the way up it is modelled, lowest point on the bed"),
    ("stand", "Standing", "Rest the piece on its lowest stable base, such as a foot funnel"),
    ("auto", "Automatic", "Among the stable orientations, the one needing the least support"),
]
assert [item[0] for item in POSE_ITEMS] == list(MODES)

SCALE_ITEMS = [
    ("UNIT", "Millimetres per unit", "Print each Blender unit at the sculpture's mm per unit"),
    ("FIT", "Fit longest side", "Scale the posed piece so its longest side is Fit To long "
                                "(the wall thickness scales with it)"),
]


PRINTER_FIELDS = ("min_wall", "min_gap", "min_bore", "overhang_angle", "bed_size")


class PrinterFields:
    """The printer's properties, shared by the preferences and the override."""

    min_wall: bpy.props.FloatProperty(
        name="Minimum wall (mm)", default=DEFAULT.min_wall, min=0.01, soft_max=10.0,
        precision=2, description="Thinnest wall the printer prints solid, in millimetres "
                                 "(about two nozzle widths)")
    min_gap: bpy.props.FloatProperty(
        name="Minimum gap (mm)", default=DEFAULT.min_gap, min=0.01, soft_max=10.0, precision=2,
        description="Walls closer than this, in millimetres, fuse in print")
    min_bore: bpy.props.FloatProperty(
        name="Minimum bore (mm)", default=DEFAULT.min_bore, min=0.01, soft_max=50.0,
        precision=1, description="Narrowest passage, in millimetres, whose support can still "
                                 "be pulled out")
    overhang_angle: bpy.props.FloatProperty(
        name="Overhang angle (°)", default=DEFAULT.overhang_angle, min=1.0, max=89.0,
        precision=1, description="Faces leaning further than this from the vertical, in "
                                 "degrees, need support (a wall is 0°, a ceiling 90°)")
    bed_size: bpy.props.FloatVectorProperty(
        name="Bed size (mm)", size=3, default=DEFAULT.bed_size, min=1.0, soft_max=1000.0,
        precision=0, description="Build volume, width × depth × height in millimetres")

    def printer(self) -> PrinterSettings:
        return PrinterSettings(min_wall=self.min_wall, min_gap=self.min_gap,
                               min_bore=self.min_bore, overhang_angle=self.overhang_angle,
                               bed_size=tuple(self.bed_size))

    def draw_printer(self, layout):
        for name in PRINTER_FIELDS:
            layout.prop(self, name)


class PrintSettings(PrinterFields, bpy.types.PropertyGroup):
    """A sculpture's print: pose, scale, its own printer and its last checks."""

    pose: bpy.props.EnumProperty(name="Pose", items=POSE_ITEMS, default="model",
                                 description="How the piece stands on the bed")
    scale: bpy.props.EnumProperty(name="Scale", items=SCALE_ITEMS, default="UNIT",
                                  description="How big the piece prints")
    fit_mm: bpy.props.FloatProperty(
        name="Fit to (mm)", default=100.0, min=1.0, soft_max=1000.0, precision=1,
        description="Longest side of the posed piece, in millimetres, when the scale fits it")
    override_printer: bpy.props.BoolProperty(
        name="Override printer", default=False, update=lambda self, _: self.start_override(),
        description="Check this sculpture against its own printer settings instead of the "
                    "add-on preferences'")
    #: JSON of the last print check (``print_checks.run``), findings on the result's faces
    report: bpy.props.StringProperty(default="")
    #: what that check saw (``print_checks.checked_key``), to tell a stale one
    checked_from: bpy.props.StringProperty(default="")

    def start_override(self):
        """An override starts from the preferences' printer, to be changed from there."""
        prefs = preferences()
        if self.override_printer and prefs is not None:
            for name in PRINTER_FIELDS:
                setattr(self, name, getattr(prefs, name))

    def fit(self) -> float | None:
        return self.fit_mm if self.scale == "FIT" else None


def preferences():
    """The add-on preferences, or None where the add-on is not enabled."""
    addon = bpy.context.preferences.addons.get(__package__)
    return addon.preferences if addon is not None else None


def printer_of(print_settings: PrintSettings) -> PrinterSettings:
    """The printer a sculpture is checked against: its override, else the preferences'."""
    if print_settings.override_printer:
        return print_settings.printer()
    prefs = preferences()
    return prefs.printer() if prefs is not None else DEFAULT


classes = (PrintSettings,)
