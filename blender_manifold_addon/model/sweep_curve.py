"""A sweep's curve: the curve object, a child of the sweep, that its Geometry
Nodes group follows (its Curve input). Any spline type, open or cyclic, any
number of points; the artist edits it with Blender's curve tools and the
sweep follows live, as the group reads the object itself. Only its first
spline counts.

The sweep holds the curve's data in a custom property, so the curve object
can be found (and the data kept) as the rim's is: after the curve object is
deleted, Edit Curve gives the data a new one. The curve is locked to the
sweep (its points are in the sweep's own space); one moved anyway is still
read where it is, relative to the sweep.
"""

import bpy
import numpy as np

from ..bl import node_inputs
from ..generators import sweep
from .rim_curve import object_showing

CURVE_PROPERTY = "bma_sweep_curve"
LOCKS = ("lock_location", "lock_rotation", "lock_scale")


def has_curve(kind):
    return kind is not None and kind.name == sweep.KIND.name


def curve_data(obj):
    return obj.get(CURVE_PROPERTY) if obj is not None else None


def curve_object(obj):
    """The object showing the sweep's curve, or None."""
    return object_showing(curve_data(obj))


def write(data, points, cyclic=False, tilt=None, radius=None):
    """Make ``data`` one poly spline through ``points`` ((n, 3)), with tilt and radius."""
    path = sweep.Path(points, cyclic, tilt, radius)
    data.splines.clear()
    spline = data.splines.new("POLY")
    spline.points.add(len(path.points) - 1)
    co = np.hstack([path.points, np.ones((len(path.points), 1))])
    spline.points.foreach_set("co", co.ravel())
    spline.points.foreach_set("tilt", path.tilt)
    spline.points.foreach_set("radius", path.radius)
    spline.use_cyclic_u = bool(cyclic)
    data.update_tag()


def link(obj, mod, identifier, collection=None):
    """Give the sweep a curve object as its child, through the default arc
    (or the data of a deleted one, which the sweep keeps), and point the
    group's Curve input (``identifier`` on modifier ``mod``) at it."""
    data = curve_data(obj)
    if data is None:
        data = bpy.data.curves.new(f"{obj.name} Path", "CURVE")
        data.dimensions = "3D"
        path = sweep.default_path()
        write(data, path.points, path.cyclic, path.tilt, path.radius)
        obj[CURVE_PROPERTY] = data
    curve = curve_object(obj)
    if curve is None:
        curve = bpy.data.objects.new(data.name, data)
        (collection or obj.users_collection[0]).objects.link(curve)
        curve.parent = obj
        for lock in LOCKS:
            setattr(curve, lock, (True, True, True))
        curve.show_in_front = True
    node_inputs.write(mod, identifier, curve)
    # the modifier's new object input needs the depsgraph's relations rebuilt,
    # which setting the group again asks for
    mod.node_group = mod.node_group
    return curve


def path(obj, depsgraph=None):
    """The sweep's path as Blender evaluates its curve (Bézier handles, NURBS
    weights, resolution), in the sweep's space: a ``sweep.Path``, None without
    a curve. Tilt and radius are the points' own on a poly spline; on others
    the largest radius stands for all (the checks need no more). Read from
    the first spline (``errors`` refuses a curve of more)."""
    curve = curve_object(obj)
    if curve is None or not len(curve.data.splines):
        return None
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    spline = curve.data.splines[0]
    one = spline.type == "POLY"
    points = spline.points if spline.type != "BEZIER" else spline.bezier_points
    tilt, radius = np.empty(len(points)), np.empty(len(points))
    points.foreach_get("tilt", tilt)
    points.foreach_get("radius", radius)
    evaluated = curve.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        co = np.empty(3 * len(mesh.vertices))
        mesh.vertices.foreach_get("co", co)
    finally:
        evaluated.to_mesh_clear()
    relative = np.array(obj.matrix_world.inverted() @ curve.matrix_world)
    co = co.reshape(-1, 3) @ relative[:3, :3].T + relative[:3, 3]
    if one and len(co) == len(points):
        return sweep.Path(co, spline.use_cyclic_u, tilt, radius)
    return sweep.Path(co, spline.use_cyclic_u, None, np.full(len(co), radius.max(initial=1.0)))


def errors(obj, values):
    """Why the sweep cannot be built along its curve, naming where (without
    the sweep's name)."""
    curve = curve_object(obj)
    if curve is None:
        return ["it has no curve to follow (its curve object was deleted)"]
    splines = len(curve.data.splines)
    if splines != 1:
        return [f"its curve {curve.name!r} has {splines} splines; a sweep follows one "
                "(join them or delete the others)" if splines else
                f"its curve {curve.name!r} has no spline"]
    return sweep.path_problems(values, path(obj))
