"""Hard case: a large plane seen edge-on and a mirror floor at grazing view, which
must show no stripes or moire: both have a closed-form image.

    build("plane")   # diffuse plane under a low sun, black world
    build("mirror")  # perfect mirror of colour 0.5 under a white world
    build(kind, telephoto=True)  # a 400 mm lens 1 degree down: only grazing rows

A 20 km x 20 km plane (two triangles, so hit points 10 km away carry the error of
1e4-sized coordinates), tilted by a fraction of a degree and turned by 23 degrees
about Z at a height of -0.37 (so its hit points are not exactly representable and
carry rounding error across it), the camera at z = 1 looking 6 degrees down, so
the horizon crosses the upper part of the frame and the rows below it meet the plane
at incidences from about 24 degrees down to a fraction of a degree; with the
telephoto view (400 mm, 1 degree down) every row is within 3 degrees of grazing and
the plane pixels lie up to several hundred metres away.
  plane:  Lambertian, albedo 0.8, under a sun of strength 3 at 10 degrees elevation
          (angle 0) and a black world: every point of it has radiance
          0.8 * 3 * cos(sun, plane normal) / pi, the sky 0;
  mirror: Glossy BSDF, Sharp, colour 0.5, under a white world of strength 1: every
          point of it has radiance 0.5, the sky 1.
Shadow acne, a re-hit of the plane by its own reflection ray, or hit points off the
plane show up as darker rows or bands.

Used by tests/blender/test_hard_grazing.py."""
import math

import bpy
from mathutils import Vector

from scene_parts import clear_file, diffuse_material, world

SIZE = 2e4
CAMERA_HEIGHT = 1.0
CAMERA_PITCH_DOWN = math.radians(6.0)
TELEPHOTO_PITCH_DOWN, TELEPHOTO_LENS = math.radians(1.0), 400.0
SUN_ELEVATION = math.radians(10.0)
ALBEDO, SUN_STRENGTH = 0.8, 3.0
MIRROR_COLOUR = 0.5


GROUND_TILT = (math.radians(0.15), math.radians(-0.1), math.radians(23.0))
GROUND_HEIGHT = -0.37


def ground_plane(scene):
    """(a point, the unit normal) of the ground plane in world space."""
    m = scene.objects["Ground"].matrix_world
    return m.translation.copy(), (m.to_3x3() @ Vector((0, 0, 1))).normalized()


def expected(kind, scene):
    """(radiance of the plane, radiance of the sky) of the scene build() made."""
    if kind == "plane":
        to_sun = scene.objects["Sun"].matrix_world.to_3x3() @ Vector((0, 0, 1))
        cos = ground_plane(scene)[1].dot(to_sun.normalized())
        return ALBEDO * SUN_STRENGTH * cos / math.pi, 0.0
    return MIRROR_COLOUR, 1.0


def _mirror_material():
    mat = bpy.data.materials.new("Mirror")
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    glossy = nodes.new("ShaderNodeBsdfGlossy")
    glossy.distribution = 'SHARP'
    glossy.inputs["Color"].default_value = (MIRROR_COLOUR,) * 3 + (1.0,)
    glossy.inputs["Roughness"].default_value = 0.0
    out = nodes.new("ShaderNodeOutputMaterial")
    mat.node_tree.links.new(glossy.outputs["BSDF"], out.inputs["Surface"])
    return mat


def build(kind, telephoto=False):
    clear_file()
    scene = bpy.context.scene
    scene.render.engine = 'STRATA'
    h = SIZE / 2
    mesh = bpy.data.meshes.new("Ground")
    mesh.from_pydata([(-h, -h, 0), (h, -h, 0), (h, h, 0), (-h, h, 0)], [], [(0, 1, 2), (0, 2, 3)])
    if kind == "plane":
        world(scene, (0.0, 0.0, 0.0))
        mesh.materials.append(diffuse_material("Ground", (ALBEDO,) * 3))
        sun = bpy.data.lights.new("Sun", 'SUN')
        sun.energy = SUN_STRENGTH
        sun.angle = 0.0
        sun_ob = bpy.data.objects.new("Sun", sun)
        # Light travels along the sun's -Z: tilt it to come from 10 degrees elevation.
        sun_ob.rotation_euler = (math.pi / 2 - SUN_ELEVATION, 0.0, math.radians(150))
        scene.collection.objects.link(sun_ob)
    else:
        world(scene, (1.0, 1.0, 1.0))
        mesh.materials.append(_mirror_material())
    ground = bpy.data.objects.new("Ground", mesh)
    ground.rotation_euler = GROUND_TILT
    ground.location = (0.3, 0.2, GROUND_HEIGHT)
    scene.collection.objects.link(ground)
    cam = bpy.data.cameras.new("Camera")
    cam.lens = TELEPHOTO_LENS if telephoto else 35.0
    cam.clip_start = 0.01
    cam.clip_end = 1e5
    cam_ob = bpy.data.objects.new("Camera", cam)
    cam_ob.location = (0.0, 0.0, CAMERA_HEIGHT)
    pitch = TELEPHOTO_PITCH_DOWN if telephoto else CAMERA_PITCH_DOWN
    cam_ob.rotation_euler = (math.pi / 2 - pitch, 0.0, 0.0)
    scene.collection.objects.link(cam_ob)
    scene.camera = cam_ob
    return scene
