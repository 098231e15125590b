"""Builds materials.blend next to this script (issue 5): a row of spheres, one per
material kind, the scene on which each material is compared with Cycles
(bench/compare_cycles.py measures every sphere separately; tests/blender/
test_materials.py checks each sphere's mean).

    BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \\
        --addons strata --python blend_scenes/materials.py [-- OTHER_PATH.blend]

Ten UV spheres (radius 0.4, 64 x 32, smooth shaded) stand on a grey Lambertian floor
in a row along X, left to right (SPHERES below), each a Principled BSDF (Blender
3.4's v1) with one feature turned up; the distribution is GGX except where named:
plastic smooth (roughness 0) and rough (0.5); metal of roughness 0.1, 0.35, 0.7, and
0.7 again with Multiscatter GGX (Blender 3.4's default distribution); smooth glass
(transmission 1, IOR 1.45); clearcoat over a rough dark base; sheen on a rough
diffuse; and a base colour from an image texture (a generated 128 x 128 sRGB
checker of two colours, materials_checker.png beside the .blend, referenced as //).
Each sphere carries a custom property "bench_region" with its label: the bench and
the test find the spheres' pixels from it (see sphere_regions()).

Light: a uniform sky-blue world (0.6, 0.7, 0.9) x 0.5 and a 3 x 1.5 m rectangular
area lamp of 400 W above and in front of the row. Camera: 50 mm at (0, -14, 1.4)
looking at the row's middle; 640 x 112 pixels (wide: the row), 64 samples.
The file's engine is STRATA. Deterministic: no random numbers, no time.
"""
import os
import sys

import bpy
import numpy as np
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scene_parts  # noqa: E402

RADIUS = 0.4
SPACING = 0.95
TEXTURE_NAME = "materials_checker.png"
RESOLUTION = (640, 112)

# (label, Principled BSDF inputs, distribution, base colour from the texture)
SPHERES = [
    ("plastic smooth", {"Base Color": (0.8, 0.05, 0.05, 1), "Roughness": 0.0}, 'GGX', False),
    ("plastic rough", {"Base Color": (0.05, 0.2, 0.8, 1), "Roughness": 0.5}, 'GGX', False),
    ("metal 0.1", {"Base Color": (0.95, 0.65, 0.35, 1), "Metallic": 1.0, "Roughness": 0.1}, 'GGX', False),
    ("metal 0.35", {"Base Color": (0.9, 0.9, 0.9, 1), "Metallic": 1.0, "Roughness": 0.35}, 'GGX', False),
    ("metal 0.7", {"Base Color": (0.9, 0.9, 0.9, 1), "Metallic": 1.0, "Roughness": 0.7}, 'GGX', False),
    ("metal 0.7 multiscatter", {"Base Color": (0.9, 0.9, 0.9, 1), "Metallic": 1.0, "Roughness": 0.7},
     'MULTI_GGX', False),
    ("glass", {"Base Color": (1, 1, 1, 1), "Transmission": 1.0, "Roughness": 0.0, "IOR": 1.45}, 'GGX', False),
    ("clearcoat", {"Base Color": (0.05, 0.25, 0.05, 1), "Roughness": 0.6, "Clearcoat": 1.0,
                   "Clearcoat Roughness": 0.05}, 'GGX', False),
    ("sheen", {"Base Color": (0.35, 0.05, 0.3, 1), "Roughness": 0.9, "Sheen": 1.0, "Sheen Tint": 0.5,
               "Specular": 0.2}, 'GGX', False),
    ("textured", {"Roughness": 0.4}, 'GGX', True),
]


def sphere_centre(index):
    return Vector(((index - (len(SPHERES) - 1) / 2) * SPACING, 0.0, RADIUS))


def checker_pixels(size=128, cells=8):
    """RGBA in [0, 1], rows from the bottom: an orange / teal checker."""
    y, x = np.mgrid[0:size, 0:size]
    odd = ((x * cells // size) + (y * cells // size)) % 2 == 1
    rgba = np.ones((size, size, 4), np.float32)
    rgba[..., :3] = np.where(odd[..., None], (0.9, 0.55, 0.1), (0.1, 0.6, 0.55))
    return rgba


def checker_image(blend_path):
    png = os.path.join(os.path.dirname(blend_path), TEXTURE_NAME)
    return scene_parts.png_image("Checker", checker_pixels(), png, 'sRGB')


def principled_material(label, inputs, distribution, image):
    mat = bpy.data.materials.new(label)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes["Principled BSDF"]
    bsdf.distribution = distribution
    for socket, value in inputs.items():
        bsdf.inputs[socket].default_value = value
    if image is not None:
        tex = nodes.new("ShaderNodeTexImage")
        tex.image = image
        tex.interpolation = 'Linear'
        links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    mat.diffuse_color = tuple(inputs.get("Base Color", (0.5, 0.5, 0.5, 1.0)))
    return mat


def look_at(ob, target):
    direction = Vector(target) - ob.location
    ob.rotation_euler = direction.to_track_quat('-Z', 'Y').to_euler()


def build(blend_path):
    scene = bpy.context.scene
    scene_parts.clear_file()
    scene.name = "Materials"
    scene_parts.world(scene, (0.6, 0.7, 0.9), 0.5)
    image = checker_image(blend_path)

    bpy.ops.mesh.primitive_plane_add(size=1.0, location=(0, 0, 0))
    floor = bpy.context.object
    floor.name = "Floor"
    floor.scale = (40.0, 20.0, 1.0)
    floor.data.materials.append(scene_parts.diffuse_material("Floor", (0.5, 0.5, 0.5)))

    for i, (label, inputs, distribution, textured) in enumerate(SPHERES):
        bpy.ops.mesh.primitive_uv_sphere_add(radius=RADIUS, segments=64, ring_count=32,
                                             location=sphere_centre(i))
        sphere = bpy.context.object
        sphere.name = f"Sphere {i}: {label}"
        bpy.ops.object.shade_smooth()
        sphere.data.materials.append(
            principled_material(label, inputs, distribution, image if textured else None))
        sphere["bench_region"] = label
        sphere.pass_index = i + 1

    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", 'AREA'))
    lamp.data.shape = 'RECTANGLE'
    lamp.data.size, lamp.data.size_y = 3.0, 1.5
    lamp.data.energy = 400.0
    lamp.location = (-1.0, -3.0, 4.0)
    look_at(lamp, (0.0, 0.0, RADIUS))
    scene.collection.objects.link(lamp)

    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.lens = 50.0
    cam.location = (0.0, -14.0, 1.4)
    look_at(cam, (0.0, 0.0, RADIUS))
    scene.collection.objects.link(cam)
    scene.camera = cam

    scene_parts.render_defaults(scene, RESOLUTION, 64)
    return scene


if __name__ == "__main__":
    out = scene_parts.output_path(HERE, "materials.blend")
    build(out)
    scene_parts.save(out)
