"""Hard case of the shadow terminator: a smooth-shaded low-poly white diffuse sphere
under a sun that grazes it, in a black world. The facets hide the sun from points
whose smooth normal still faces it, so without a remedy the lit side ends in dark
facet-shaped steps instead of the smooth cos falloff.

    build_terminator(scene, segments=12, geometry_offset=0.1, shading_offset=0.0)

The sun's strength is pi, so a point of the sphere whose normal makes angle theta with
the sun has radiance cos(theta) (albedo 1). The offsets are Cycles' per-object Shadow
Terminator settings, which Strata reads (addon/strata/export/object.py). Used by
tests/blender/test_hard_terminator.py. Run inside Blender."""
import math

import bpy
from mathutils import Vector

from mirror_sphere import uv_sphere_object
from scene_parts import clear_file, diffuse_material, world

# Towards the sun: behind-right of the sphere as the camera sees it, slightly above,
# so the terminator crosses the visible disk obliquely, across the facets.
SUN_DIRECTION = Vector((1.0, 0.25, 0.35)).normalized()


def build_terminator(scene, segments=12, rings=None, geometry_offset=0.1, shading_offset=0.0):
    clear_file()
    ob = uv_sphere_object("LowPolySphere", segments, rings or max(segments // 2, 3))
    ob.data.materials.append(diffuse_material("White", (1.0, 1.0, 1.0)))
    if hasattr(ob, "cycles"):
        ob.cycles.shadow_terminator_geometry_offset = geometry_offset
        ob.cycles.shadow_terminator_offset = shading_offset
    sun_data = bpy.data.lights.new("Sun", 'SUN')
    sun_data.energy = math.pi
    sun_data.angle = math.radians(0.5)
    sun = bpy.data.objects.new("Sun", sun_data)
    sun.rotation_euler = SUN_DIRECTION.to_track_quat('Z', 'Y').to_euler()  # shines along -Z
    scene.collection.objects.link(sun)
    cam_data = bpy.data.cameras.new("Camera")
    cam_data.lens = 60
    cam = bpy.data.objects.new("Camera", cam_data)
    cam.location = (0.0, -4.0, 0.0)
    cam.rotation_euler = (math.pi / 2, 0.0, 0.0)
    scene.collection.objects.link(cam)
    scene.camera = cam
    world(scene, (0.0, 0.0, 0.0))
    return ob
