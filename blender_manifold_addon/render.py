"""Pictures of meshes, rendered headless and reproducibly.

Workbench (Blender's own solid-shading engine) with a fixed camera set up
from the objects' bounding box, a studio light and no noise, so the same
scene always gives the same picture; Cycles on the CPU where Workbench has
no GPU context to run in."""

import math

import bpy
import numpy as np
from mathutils import Vector


def _bounds(objects):
    pts = []
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for obj in objects:
        ev = obj.evaluated_get(depsgraph)
        pts += [ev.matrix_world @ Vector(c) for c in ev.bound_box]
    arr = np.array(pts)
    return arr.min(axis=0), arr.max(axis=0)


def frame_camera(scene, objects, elevation=28.0, azimuth=-40.0, margin=0.85):
    """A camera looking at the objects from the given angles, fitting them in view."""
    lo, hi = _bounds(objects)
    centre = Vector(((lo + hi) / 2).tolist())
    radius = float(np.linalg.norm(hi - lo)) / 2 or 1.0
    cam_data = bpy.data.cameras.new("Render Camera")
    cam_data.lens = 50.0
    cam = bpy.data.objects.new("Render Camera", cam_data)
    scene.collection.objects.link(cam)
    el, az = math.radians(elevation), math.radians(azimuth)
    direction = Vector((math.cos(el) * math.sin(az), -math.cos(el) * math.cos(az), math.sin(el)))
    fov = cam_data.angle_y if scene.render.resolution_y < scene.render.resolution_x \
        else cam_data.angle_x
    distance = margin * radius / math.sin(fov / 2)
    cam.location = centre + direction * distance
    cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
    cam_data.clip_end = distance * 4
    scene.camera = cam
    return cam


def render(objects, path, size=(640, 480), engine="BLENDER_WORKBENCH", **view):
    """Render ``objects`` (others hidden) to the PNG file ``path``."""
    scene = bpy.context.scene
    hidden = [o for o in scene.objects if o not in objects and not o.hide_render]
    for o in hidden:
        o.hide_render = True
    scene.render.engine = engine
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "PNG"
    if engine == "BLENDER_WORKBENCH":
        shading = scene.display.shading
        shading.light = "STUDIO"
        shading.color_type = "OBJECT"
        shading.show_cavity = True
        shading.show_specular_highlight = True
        scene.display.render_aa = "16"
    else:
        scene.cycles.samples = 32
        scene.cycles.device = "CPU"
        scene.cycles.seed = 0
    world = scene.world or bpy.data.worlds.new("Render World")
    scene.world = world
    world.color = (0.95, 0.95, 0.95)
    cam = frame_camera(scene, objects, **view)
    scene.render.filepath = str(path)
    try:
        bpy.ops.render.render(write_still=True)
    finally:
        bpy.data.objects.remove(cam)
        for o in hidden:
            o.hide_render = False
    return path
