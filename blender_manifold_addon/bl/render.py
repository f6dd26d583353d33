"""Pictures of meshes, rendered headless and reproducibly.

Workbench (Blender's own solid-shading engine) with a fixed camera set up
from the objects' bounding box, a studio light and no noise, so the same
scene always gives the same picture; Cycles on the CPU where Workbench has
no GPU context to run in."""

import math

import bpy
import numpy as np
from mathutils import Vector


def _points(objects, limit=50000):
    """World positions of the objects' evaluated vertices (an even sample of at
    most ``limit``), so the camera fits the shape rather than its bounding box."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    chunks = []
    for obj in objects:
        ev = obj.evaluated_get(depsgraph)
        mesh = ev.to_mesh()
        try:
            co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
            mesh.vertices.foreach_get("co", co)
        finally:
            ev.to_mesh_clear()
        m = np.array(ev.matrix_world, dtype=np.float64)
        pts = co.reshape(-1, 3).astype(np.float64)
        if not len(pts):
            pts = np.array([list(c) for c in ev.bound_box])
        chunks.append(pts @ m[:3, :3].T + m[:3, 3])
    pts = np.concatenate(chunks)
    return pts[::max(1, len(pts) // limit)]


def frame_camera(scene, objects, elevation=28.0, azimuth=-40.0, margin=0.9):
    """A camera looking at the objects from the given angles (degrees), placed
    so that they fill ``margin`` of the picture's width or height."""
    pts = _points(objects)
    cam_data = bpy.data.cameras.new("Render Camera")
    cam_data.lens = 50.0
    cam_data.sensor_fit = "AUTO"
    cam = bpy.data.objects.new("Render Camera", cam_data)
    scene.collection.objects.link(cam)
    el, az = math.radians(elevation), math.radians(azimuth)
    back = np.array([math.cos(el) * math.sin(az), -math.cos(el) * math.cos(az), math.sin(el)])
    right = np.cross([0.0, 0.0, 1.0], back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    # half field of view on each axis (the sensor fits the longer side)
    aspect = scene.render.resolution_x / scene.render.resolution_y
    half = math.atan(cam_data.sensor_width / 2 / cam_data.lens)
    tan_x, tan_y = (math.tan(half), math.tan(half) / aspect) if aspect >= 1 else \
        (math.tan(half) * aspect, math.tan(half))
    x, y, z = pts @ right, pts @ up, pts @ back
    # aim at the middle of the picture's extent, then back off until every point fits
    cx, cy = (x.min() + x.max()) / 2, (y.min() + y.max()) / 2
    distance = max(float(np.max(z + np.abs(x - cx) / (margin * tan_x))),
                   float(np.max(z + np.abs(y - cy) / (margin * tan_y))))
    target = cx * right + cy * up
    cam.location = Vector((target + distance * back).tolist())
    cam.rotation_euler = Vector((-back).tolist()).to_track_quat("-Z", "Y").to_euler()
    cam_data.clip_start = max(1e-3, 0.01 * float(np.ptp(z)))
    cam_data.clip_end = float(distance - z.min()) * 2 + 1.0
    scene.camera = cam
    return cam


def render(objects, path, size=(640, 480), engine="BLENDER_WORKBENCH", color_type="OBJECT",
           framing=None, **view):
    """Render ``objects`` (others hidden) to the PNG file ``path``; Workbench
    colours them by ``color_type`` (``VERTEX``: their active colour attribute).
    The camera frames ``framing`` (objects; default ``objects``), so a part
    can be shown where it sits in the whole."""
    scene = bpy.context.scene
    hidden = [o for o in scene.objects if o not in objects and not o.hide_render]
    for o in hidden:
        o.hide_render = True
    scene.render.engine = engine
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "PNG"
    # no date, time or file name in the PNG's metadata: the same scene gives
    # the same file, byte for byte
    for stamp in ("date", "time", "render_time", "filename", "frame", "memory", "hostname"):
        setattr(scene.render, f"use_stamp_{stamp}", False)
    if engine == "BLENDER_WORKBENCH":
        shading = scene.display.shading
        shading.light = "STUDIO"
        shading.color_type = color_type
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
    cam = frame_camera(scene, framing or objects, **view)
    scene.render.filepath = str(path)
    try:
        bpy.ops.render.render(write_still=True)
    finally:
        bpy.data.objects.remove(cam)
        for o in hidden:
            o.hide_render = False
    return path
