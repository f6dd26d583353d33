"""How the add-on says sizes: model lengths in the scene's units, printed
sizes in millimetres, printed volumes in cubic millimetres (as the STL, the
3MF and the batch JSON's ``solid.mm`` have them).

A model length is what the artist typed into a DISTANCE field, so it is said
the way Blender shows that field: the Blender units times the scene's unit
scale, in its length unit (or the unit Blender picks, when that is Adaptive).
"""

import bpy

#: a fixed length unit of the scene: (symbol, metres); Adaptive is not here
LENGTH_UNITS = {
    "KILOMETERS": ("km", 1e3), "METERS": ("m", 1.0), "CENTIMETERS": ("cm", 1e-2),
    "MILLIMETERS": ("mm", 1e-3), "MICROMETERS": ("µm", 1e-6),
    "MILES": ("mi", 1609.344), "FEET": ("'", 0.3048), "INCHES": ('"', 0.0254),
    "THOU": ("thou", 2.54e-5),
}
#: symbols written without a space before them, as Blender writes them
TIGHT = {"'", '"'}


def length(scene, value, digits=3):
    """A model length (Blender units) as the scene's DISTANCE fields show it."""
    units = scene.unit_settings
    if units.system == "NONE":
        return f"{value:.{digits}g}"
    metres = value * units.scale_length
    fixed = LENGTH_UNITS.get(units.length_unit)
    if fixed is None:
        return bpy.utils.units.to_string(units.system, "LENGTH", metres, precision=digits,
                                         split_unit=units.use_separate)
    symbol, size = fixed
    return f"{metres / size:.{digits}g}{'' if symbol in TIGHT else ' '}{symbol}"


def millimetres(value, digits=3):
    """A printed length, given in millimetres."""
    return f"{value:.{digits}g} mm"


def print_size(bbox, mm_per_unit):
    """The printed bounding box (``bbox`` in model units) as "x × y × z mm"."""
    low, high = bbox
    return " × ".join(f"{mm_per_unit * (b - a):.1f}" for a, b in zip(low, high)) + " mm"


def print_volume(volume, mm_per_unit):
    """The printed volume (``volume`` in model units³) in mm³, the one volume unit."""
    mm3 = volume * mm_per_unit ** 3
    return f"{mm3:,.0f} mm³" if abs(mm3) >= 100 else f"{mm3:.3g} mm³"


def scale_line(scene, mm_per_unit):
    """What one Blender unit of the scene prints as, for the panels."""
    return f"{length(scene, 1.0)} in the scene prints as {millimetres(mm_per_unit, 4)}"


def scene_mm_per_unit(scene):
    """The millimetres per Blender unit the scene's units set, or None where
    they are Blender's default scale (the add-on's own default applies): a
    unit scale the artist chose means its lengths are the print's."""
    units = scene.unit_settings
    if units.system == "NONE" or units.scale_length == 1.0:
        return None
    return 1000.0 * units.scale_length
