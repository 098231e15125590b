"""Building blocks for the scene scripts in this folder and the scenes the tests
build (tests/blender/strata_test_utils.py): emptying a file, node materials made of
one shader, an image-textured plane seen from above, a uniform world. Deterministic: no random numbers, no time.

Run inside Blender.
"""
import os
import sys

import bpy
from mathutils import Vector


def clear_file():
    """Removes every object, mesh, lamp, camera, material and world of the file."""
    for coll in (bpy.data.objects, bpy.data.meshes, bpy.data.lights, bpy.data.cameras,
                 bpy.data.materials, bpy.data.worlds):
        for block in list(coll):
            coll.remove(block)


def _one_node_material(name, node_type, inputs, output_socket, viewport_colour):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    node = nodes.new(node_type)
    for socket, value in inputs.items():
        node.inputs[socket].default_value = value
    out = nodes.new("ShaderNodeOutputMaterial")
    out.target = 'ALL'
    mat.node_tree.links.new(node.outputs[output_socket], out.inputs["Surface"])
    mat.diffuse_color = (*viewport_colour, 1.0)   # the viewport's solid colour
    return mat


def diffuse_material(name, colour):
    """A Diffuse BSDF of roughness 0: Lambertian in Cycles as in Strata."""
    return _one_node_material(name, "ShaderNodeBsdfDiffuse",
                              {"Color": (*colour, 1.0), "Roughness": 0.0}, "BSDF", colour)


def image_plane(scene, width, u_tiles=1, name="Plane"):
    """A width x 2 plane in z = 0, UVs from (0, 0) to (u_tiles, 1), whose material is a
    Diffuse BSDF of roughness 0 with an Image Texture node (no image yet) on its
    Color, and an orthographic camera straight above that frames it: under a white
    world each pixel is the texture's albedo. Returns (texture node, UV layer)."""
    mat = diffuse_material(name, (0.8, 0.8, 0.8))
    nodes = mat.node_tree.nodes
    tex = nodes.new("ShaderNodeTexImage")
    mat.node_tree.links.new(tex.outputs["Color"], nodes["Diffuse BSDF"].inputs["Color"])
    half = 0.5 * width
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([(-half, -1, 0), (half, -1, 0), (half, 1, 0), (-half, 1, 0)], [], [(0, 1, 2, 3)])
    uv = mesh.uv_layers.new(name="UVMap")
    for loop, (u, v) in zip(uv.data, ((0, 0), (u_tiles, 0), (u_tiles, 1), (0, 1))):
        loop.uv = (u, v)
    mesh.materials.append(mat)
    scene.collection.objects.link(bpy.data.objects.new(name, mesh))
    cam = bpy.data.cameras.new("Camera")
    cam.type = 'ORTHO'
    cam.ortho_scale = width
    cam_ob = bpy.data.objects.new("Camera", cam)
    cam_ob.location = (0, 0, 5)
    scene.collection.objects.link(cam_ob)
    scene.camera = cam_ob
    return tex, uv


def emission_material(name, colour, strength):
    return _one_node_material(name, "ShaderNodeEmission",
                              {"Color": (*colour, 1.0), "Strength": strength}, "Emission",
                              colour)


def world(scene, colour, strength=1.0, name="World"):
    """A uniform world: a Background node of `colour` x `strength`."""
    w = bpy.data.worlds.new(name)
    w.use_nodes = True
    bg = w.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (*colour, 1.0)
    bg.inputs["Strength"].default_value = strength
    w.color = colour
    scene.world = w
    return w


def camera(scene, location, pitch, lens):
    """A camera at `location` looking along its -Z tilted up from straight down by
    `pitch` radians (no roll, facing +Y), made the scene's camera."""
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.lens = lens
    cam.location = location
    cam.rotation_euler = (pitch, 0.0, 0.0)
    scene.collection.objects.link(cam)
    scene.camera = cam
    return cam


def aimed_area_lamp(scene, location, target, size, energy, name="Lamp"):
    """A square area lamp at `location` facing `target` (its -Z towards it)."""
    lamp = bpy.data.objects.new(name, bpy.data.lights.new(name, 'AREA'))
    lamp.data.shape = 'SQUARE'
    lamp.data.size = size
    lamp.data.energy = energy
    lamp.location = location
    lamp.rotation_euler = (Vector(target) - lamp.location).to_track_quat('-Z', 'Y').to_euler()
    scene.collection.objects.link(lamp)
    return lamp


def aimed_camera(scene, location, target, lens):
    """A camera at `location` looking at `target` (+Y up), made the scene's camera."""
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.lens = lens
    cam.location = location
    cam.rotation_euler = (Vector(target) - cam.location).to_track_quat('-Z', 'Y').to_euler()
    scene.collection.objects.link(cam)
    scene.camera = cam
    return cam


def png_image(name, rgba, path, colorspace):
    """An image of `rgba` ((h, w, 4) in [0, 1], rows from the bottom, as v) saved as
    the PNG `path` and used from that file in `colorspace`."""
    image = bpy.data.images.new(name, rgba.shape[1], rgba.shape[0], alpha=False)
    image.pixels.foreach_set(rgba.ravel())
    image.filepath_raw = path
    image.file_format = 'PNG'
    image.save()
    image.source = 'FILE'
    image.colorspace_settings.name = colorspace
    return image


def render_defaults(scene, resolution, samples):
    """Resolution at 100 % and samples for both engines; the engine Strata when the
    add-on is enabled (the file then opens in Strata)."""
    r = scene.render
    r.resolution_x, r.resolution_y = resolution
    r.resolution_percentage = 100
    if hasattr(scene, "strata"):
        scene.strata.samples = samples
        r.engine = 'STRATA'
    scene.cycles.samples = samples


def output_path(folder, default_name):
    """The .blend a scene script writes: the path after `--`, else default_name in folder."""
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return os.path.abspath(args[0]) if args else os.path.join(folder, default_name)


def save(path):
    """Saves the file compressed, paths relative to it, without a .blend1 backup."""
    bpy.context.preferences.filepaths.save_version = 0
    bpy.ops.wm.save_as_mainfile(filepath=path, compress=True, relative_remap=True)
    print(f"wrote {path}")
