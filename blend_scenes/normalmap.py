"""Builds normalmap.blend next to this script (issue 5): a normal-mapped plane and a
normal-mapped sphere under a low light, the scene that shows tangent-space normal
maps (MikkTSpace tangents, mirrored UVs on the sphere's seam side) against Cycles.

    BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \\
        --addons strata --python blend_scenes/normalmap.py [-- OTHER_PATH.blend]

The normal map is generated here (no random numbers): 8 x 8 hemispherical bumps
per tile, 256 x 256, written as tangent-space colours (OpenGL convention, green up),
saved as normalmap_bumps.png beside the .blend and referenced relative to it (//);
colour space Non-Color. Both objects use a Principled BSDF (base colour 0.7, roughness 0.35) with
an Image Texture -> Normal Map (tangent space, strength 1) on its Normal input.
- a 4 m plane on the ground, UVs scaled x2 (the map repeats);
- a UV sphere of radius 0.7 resting on the plane, smooth shaded;
- a sun 12 degrees above the horizon from +X (low light, long bump shadows) of
  strength 4, and a dim uniform world (0.02);
- a camera 35 mm at (0, -6, 2.2) looking at the sphere; 320 x 240, 64 samples.
"""
import math
import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scene_parts  # noqa: E402


def bump_normals(size=256, bumps=8):
    """Tangent-space normals of a grid of hemispherical bumps as RGBA in [0, 1]."""
    cell = size // bumps
    y, x = np.mgrid[0:size, 0:size].astype(np.float64)
    u = ((x + 0.5) % cell) / cell * 2 - 1
    v = ((y + 0.5) % cell) / cell * 2 - 1
    r2 = u * u + v * v
    inside = r2 < 0.8
    h = np.sqrt(np.clip(1.0 - r2, 0.0, 1.0))
    n = np.stack([np.where(inside, u, 0.0), np.where(inside, v, 0.0), np.where(inside, h, 1.0)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    rgba = np.ones((size, size, 4), np.float32)
    rgba[..., :3] = 0.5 * n + 0.5
    return rgba


def normal_map_image(blend_path):
    """The map saved as normalmap_bumps.png beside the .blend, referenced as //."""
    png = os.path.join(os.path.dirname(blend_path), "normalmap_bumps.png")
    return scene_parts.png_image("Bumps", bump_normals(), png, 'Non-Color')


def bumpy_material(name, image):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (0.7, 0.7, 0.7, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.35
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = 'Linear'
    nm = nodes.new("ShaderNodeNormalMap")
    nm.space = 'TANGENT'
    nm.inputs["Strength"].default_value = 1.0
    links.new(tex.outputs["Color"], nm.inputs["Color"])
    links.new(nm.outputs["Normal"], bsdf.inputs["Normal"])
    mat.diffuse_color = (0.7, 0.7, 0.7, 1.0)
    return mat


def build(blend_path):
    scene = bpy.context.scene
    scene_parts.clear_file()
    scene.name = "NormalMap"
    scene_parts.world(scene, (1.0, 1.0, 1.0), 0.02)
    image = normal_map_image(blend_path)
    mat = bumpy_material("Bumpy", image)

    bpy.ops.mesh.primitive_plane_add(size=4.0, location=(0, 0, 0))
    plane = bpy.context.object
    plane.name = "Plane"
    uv = plane.data.uv_layers.active.data
    coords = np.empty(len(uv) * 2, np.float32)
    uv.foreach_get("uv", coords)
    uv.foreach_set("uv", coords * 2.0)
    plane.data.materials.append(mat)

    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.7, segments=48, ring_count=24,
                                         location=(0.0, 0.0, 0.7))
    sphere = bpy.context.object
    sphere.name = "Sphere"
    bpy.ops.object.shade_smooth()
    sphere.data.materials.append(mat)

    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", 'SUN'))
    sun.data.energy = 4.0
    sun.data.angle = math.radians(1.0)
    sun.rotation_euler = (0.0, math.radians(90.0 - 12.0), 0.0)  # from +X, 12 degrees up
    scene.collection.objects.link(sun)

    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.lens = 35.0
    cam.location = (0.0, -6.0, 2.2)
    direction = np.array([0.0, 6.0, -1.5])
    pitch = math.atan2(math.hypot(direction[0], direction[1]), -direction[2])
    cam.rotation_euler = (pitch, 0.0, 0.0)
    scene.collection.objects.link(cam)
    scene.camera = cam

    scene_parts.render_defaults(scene, (320, 240), 64)
    return scene


if __name__ == "__main__":
    out = scene_parts.output_path(HERE, "normalmap.blend")
    build(out)
    scene_parts.save(out)
