"""What the print checks hold a piece to and how it is printed: the printer
(add-on preferences, overridable per sculpture), the pose and the scale.

``PrinterFields`` holds the printer's properties once, for both the
preferences and a sculpture's override; their defaults are
``core.printer.PrinterSettings``' (where they come from is said there)."""

import bpy

from .. import names
from ..core.pose import MODES
from ..core.printer import PrinterSettings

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


class PrintSettings(PrinterFields, bpy.types.PropertyGroup):
    """A sculpture's print: pose, scale, its own printer and its last checks."""

    pose: bpy.props.EnumProperty(name="Pose", items=POSE_ITEMS, default="model",
                                 description="How the piece stands on the bed")
    scale: bpy.props.EnumProperty(name="Scale", items=SCALE_ITEMS, default="UNIT",
                                  description="How big the piece prints")
    fit_mm: bpy.props.FloatProperty(
        name="Fit to (mm)", default=100.0, min=1.0, soft_max=1000.0, precision=1,
        description="Longest side of the posed piece, in millimetres, when the scale fits it")
    #: set by the Override printer operator (``start_override``), not a checkbox: bpy
    #: 4.2 crashes at exit under a PropertyGroup with Python functions (an update
    #: callback, a method), so this module keeps them outside the classes
    override_printer: bpy.props.BoolProperty(
        name="Override printer", default=False,
        description="Check this sculpture against its own printer settings instead of the "
                    "add-on preferences'")
    #: JSON of the last print check (``print_checks.run``), findings on the result's faces
    report: bpy.props.StringProperty(default="")
    #: what that check saw (``print_checks.checked_key``), to tell a stale one
    checked_from: bpy.props.StringProperty(default="")


def preferences():
    """The add-on preferences, or None where the add-on is not enabled."""
    addon = bpy.context.preferences.addons.get(names.PACKAGE)
    return addon.preferences if addon is not None else None


def printer(fields: PrinterFields) -> PrinterSettings:
    """The printer the fields of the preferences or of an override say."""
    return PrinterSettings(min_wall=fields.min_wall, min_gap=fields.min_gap,
                           min_bore=fields.min_bore, overhang_angle=fields.overhang_angle,
                           bed_size=tuple(fields.bed_size))


def draw_printer(layout, fields: PrinterFields):
    for name in PRINTER_FIELDS:
        layout.prop(fields, name)


def fit(print_settings: PrintSettings) -> float | None:
    """The longest side to fit in mm, or None when the scale is mm per unit."""
    return print_settings.fit_mm if print_settings.scale == "FIT" else None


def start_override(print_settings: PrintSettings):
    """Override the printer, starting from the preferences' printer."""
    prefs = preferences()
    if prefs is not None:
        for name in PRINTER_FIELDS:
            setattr(print_settings, name, getattr(prefs, name))
    print_settings.override_printer = True


def printer_of(print_settings: PrintSettings) -> PrinterSettings:
    """The printer a sculpture is checked against: its override, else the preferences'."""
    if print_settings.override_printer:
        return printer(print_settings)
    prefs = preferences()
    return printer(prefs) if prefs is not None else DEFAULT


classes = (PrintSettings,)
