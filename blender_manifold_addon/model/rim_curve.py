"""A rim's curve: a curve object the artist edits with Blender's own curve
tools, whose points drive the control points of a rim or twisted rim.

The curve is the rim's centre curve exactly: one cyclic NURBS spline of order
4 with uniform knots (Endpoint and Bézier off) through 8 points of weight 1,
a uniform periodic cubic B-spline, which is what the kind evaluates
(``generators.rim``). It is a child of the rim with its transform locked, so
its points are in the rim's own space; moving, turning or scaling the rim
takes the curve along.

Drivers on the rim's modifier inputs read the points: control point k's
distance from the axis, its turn from its place round the axis and its
height, relative to the rim's radius, each clamped to its range, as
``rim.point_values`` computes them. They are simple expressions, which
Blender evaluates without Python, so the rim follows the curve live in Edit
Mode, with auto-run scripts off and in files opened without the add-on. The
modifier inputs stay what the kind's Geometry Nodes group and its numpy twin
evaluate, so the kind's tests hold for every curve.

A point pulled out of range (a curve that crosses itself has one) is held
at its limit, so the rim's mesh stays valid, and ``problems`` names the rim
and the point; Snap Curve to Rim moves the curve onto what the rim uses. The
rim holds its curve's data in a custom property: when the curve object is
deleted, the drivers still read the data, so the rim keeps its shape; Edit
Curve gives the data a new object, Free Control Points drops the drivers
and frees the sliders.
"""

import math

import bpy
import numpy as np

from ..generators import free_rim, rim
from ..generators.expr import NumpyMath
from ..names import CURVE_PROPERTY, KIND_PROPERTY

LOCKS = ("lock_location", "lock_rotation", "lock_scale")
#: the kinds that come with a curve, and their control points
SPECS = {"rim": rim.EIGHT, "twisted_rim": rim.EIGHT, "free_rim": free_rim.POINTS}
#: the parameters a rim's curve stands for: the control points, relative to the radius
CURVE_PARAMS = frozenset({"radius", *(prm.name for spec in SPECS.values()
                                      for prm in spec.all_params)})


def has_curve(kind):
    """Whether features of ``kind`` come with a curve."""
    return kind is not None and kind.name in SPECS


def spec_of(obj):
    """The control points of the rim ``obj``."""
    return SPECS[obj[KIND_PROPERTY]]


def curve_data(obj):
    """The rim's curve data, or None."""
    return obj.get(CURVE_PROPERTY) if obj is not None else None


def object_showing(data):
    """The object (in a collection) showing curve ``data``, or None."""
    if data is None:
        return None
    return next((o for o in bpy.data.objects
                 if o.type == "CURVE" and o.data == data and o.users_collection), None)


def curve_object(obj):
    """The object showing the rim's curve, or None if it was deleted."""
    return object_showing(curve_data(obj))


def rim_of(obj):
    """The rim whose curve ``obj`` is, or None."""
    if obj is None or obj.type != "CURVE":
        return None
    if curve_data(obj.parent) == obj.data:
        return obj.parent
    return next((o for o in bpy.data.objects if curve_data(o) == obj.data), None)


def write(obj, values):
    """Put the rim's curve through the control points of ``values`` (every
    parameter of the rim), as a fresh spline if it is not the right kind."""
    data = curve_data(obj)
    spec = spec_of(obj)
    points = rim.control_points(NumpyMath(), values, spec)
    splines = data.splines
    if not (len(splines) == 1 and splines[0].type == "NURBS"
            and len(splines[0].points) == spec.count):
        splines.clear()
        splines.new("NURBS").points.add(spec.count - 1)
    spline = splines[0]
    for point, (x, y, z) in zip(spline.points, points):
        point.co = (x, y, z, 1.0)
    spline.order_u = 4
    spline.use_cyclic_u = True
    spline.use_endpoint_u = spline.use_bezier_u = False
    data.update_tag()


def _place(obj, data, collection):
    """A new object showing ``data``, a child of the rim in its own space."""
    curve = bpy.data.objects.new(data.name, data)
    (collection or obj.users_collection[0]).objects.link(curve)
    curve.parent = obj
    for lock in LOCKS:
        setattr(curve, lock, (True, True, True))
    curve.show_in_front = True  # the ribbon runs along the curve and would hide it
    return curve


def _clamped(expression, param):
    return f"min(max({expression}, {param.min!r}), {param.max!r})"


def _expressions(spec, k):
    """(parameter, driver expression) of control point k's inputs; x, y, z
    are the point's coordinates, r the rim's radius (see ``rim.point_values``)."""
    angle = 2.0 * math.pi * k / spec.count
    c, s = round(math.cos(angle), 15), round(math.sin(angle), 15)
    out, turn, up = spec.params(k)
    return ((out, _clamped("sqrt(x*x + y*y) / r", out)),
            (turn, _clamped(f"atan2({c!r}*y - {s!r}*x, {c!r}*x + {s!r}*y)", turn)),
            (up, _clamped("z / r", up)))


def _variable(driver, name, id_type, target, path):
    var = driver.variables.new()
    var.name, var.type = name, "SINGLE_PROP"
    var.targets[0].id_type = id_type
    var.targets[0].id = target
    var.targets[0].data_path = path


def _drive(obj, data, paths):
    spec = spec_of(obj)
    for k in range(spec.count):
        for param, expression in _expressions(spec, k):
            obj.driver_remove(paths[param.name])
            driver = obj.driver_add(paths[param.name]).driver
            driver.type = "SCRIPTED"
            for i, axis in enumerate("xyz"):
                _variable(driver, axis, "CURVE", data, f"splines[0].points[{k}].co[{i}]")
            _variable(driver, "r", "OBJECT", obj, paths["radius"])
            driver.expression = expression


def drivers(obj, paths):
    """The rim's drivers, one per control-point input (None where there is none)."""
    anim = obj.animation_data
    by_path = {fc.data_path: fc.driver for fc in (anim.drivers if anim else ())}
    return [by_path.get(paths[p.name]) for p in spec_of(obj).all_params]


def link(obj, values, paths, collection=None):
    """Give the rim a curve through its control points (``values``, all its
    parameters) that drives them from now on; ``paths`` are the data paths
    of its inputs (``features.input_paths``). A rim that keeps the data of a
    deleted curve gets a new object for it."""
    data = curve_data(obj)
    if data is None:
        data = bpy.data.curves.new(f"{obj.name} Curve", "CURVE")
        data.dimensions = "3D"
        obj[CURVE_PROPERTY] = data
        write(obj, values)
    curve = curve_object(obj) or _place(obj, data, collection)
    if None in drivers(obj, paths):
        _drive(obj, data, paths)
    return curve


def snap(obj, values):
    """Move the curve onto what the rim uses (``values``, its parameters as
    held in range) and back into the rim's space."""
    write(obj, values)
    curve = curve_object(obj)
    if curve is not None:
        curve.parent = obj
        curve.matrix_parent_inverse.identity()
        curve.matrix_basis.identity()


def free(obj, paths):
    """Drop the curve and its drivers: the control points keep their values
    and are plain inputs again."""
    for param in spec_of(obj).all_params:
        obj.driver_remove(paths[param.name])
    curve, data = curve_object(obj), curve_data(obj)
    del obj[CURVE_PROPERTY]
    if curve is not None:
        bpy.data.objects.remove(curve)
    if data is not None and data.users == 0:
        bpy.data.curves.remove(data)


def _spline_problems(data, radius, spec):
    """What makes the curve another curve than the rim's, in words."""
    if len(data.splines) != 1:
        return [f"its curve has {len(data.splines)} splines; a rim follows one"]
    spline = data.splines[0]
    out = []
    if (spline.type != "NURBS" or spline.order_u != 4 or not spline.use_cyclic_u
            or spline.use_endpoint_u or spline.use_bezier_u):
        out.append("its curve must be a cyclic NURBS spline of order 4 with Endpoint and "
                   f"Bézier off (it is {spline.type.title()}, order {spline.order_u}"
                   f"{', cyclic' if spline.use_cyclic_u else ', open'}"
                   f"{', Endpoint on' if spline.use_endpoint_u else ''}"
                   f"{', Bézier on' if spline.use_bezier_u else ''})")
    n = len(spline.points)
    if n != spec.count:
        out.append(f"its curve has {n} control points; a rim's curve has exactly "
                   f"{spec.count} (subdividing or deleting points changes the count)")
        return out
    co = np.empty(4 * n)
    spline.points.foreach_get("co", co)
    co = co.reshape(n, 4)
    for k in np.flatnonzero(np.abs(co[:, 3] - 1.0) > 1e-6):
        out.append(f"point {k + 1} has weight {co[k, 3]:.3g}; the rim takes every weight "
                   "as 1")
    return out + rim.curve_problems(co[:, :3], radius, spec)


def problems(obj, radius):
    """What keeps the rim from following its curve, each naming the rim and
    the point or setting (empty when it follows it, or has no curve)."""
    data = curve_data(obj)
    if data is None:
        return []
    curve = curve_object(obj)
    out = []
    if curve is None:
        out.append("its curve object was deleted; the rim keeps the curve's last shape")
    elif not np.allclose(np.array(curve.matrix_world), np.array(obj.matrix_world), atol=1e-6):
        out.append(f"its curve {curve.name!r} was moved off the rim, which reads the points "
                   "in its own space")
    out += _spline_problems(data, radius, spec_of(obj))
    return [f"{obj.name}: {p}" for p in out]
