"""Hard case of normal maps: a white furnace. A diffuse plane of albedo 1 with an
extreme tangent-space normal map (cones whose normals tilt from 0 at their centre
to 80 degrees at their rim, in every direction) under a uniform white world of
radiance 1, seen from above. A flat plane there is exactly 1; a mapped normal must
not send light below the surface nor turn any region black.

    build_normalmap_furnace(scene, image_dir, max_tilt_deg=80)

The map is generated here (numpy) and saved as a PNG into `image_dir`. Used by
tests/blender/test_hard_normalmap_furnace.py. Run inside Blender."""
import math
import os

import bpy
import numpy as np

from scene_parts import clear_file, world

SIZE = 256
CELLS = 4  # cones per side of the map


def cone_normals(max_tilt_deg, size=SIZE, cells=CELLS):
    """RGBA rows from the bottom: per cell the normal tilts radially outwards by
    max_tilt * r / r_max (r_max: the cell's inscribed radius; the same tilt beyond)."""
    t = (np.arange(size) + 0.5) / size * cells
    u, v = np.meshgrid(t % 1.0 - 0.5, t % 1.0 - 0.5)
    r = np.hypot(u, v)
    tilt = np.radians(max_tilt_deg) * np.minimum(r / 0.5, 1.0)
    phi = np.arctan2(v, u)
    n = np.stack([np.sin(tilt) * np.cos(phi), np.sin(tilt) * np.sin(phi), np.cos(tilt)], -1)
    rgba = np.ones((size, size, 4), np.float32)
    rgba[..., :3] = 0.5 * n + 0.5
    return rgba


def cone_map_image(name, png, max_tilt_deg):
    """The cones' normal map saved as the PNG `png` and used from that file, Non-Color."""
    image = bpy.data.images.new(name, SIZE, SIZE, alpha=False)
    image.pixels.foreach_set(cone_normals(max_tilt_deg).ravel())
    image.filepath_raw = png
    image.file_format = 'PNG'
    image.save()
    image.source = 'FILE'
    image.colorspace_settings.name = 'Non-Color'
    return image


def tangent_normal_map(tree, image, shader, interpolation):
    """Image Texture (`image`, `interpolation`) -> tangent-space Normal Map -> the
    Normal input of the node `shader`, in the node tree `tree`."""
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = interpolation
    nm = tree.nodes.new("ShaderNodeNormalMap")
    nm.space = 'TANGENT'
    tree.links.new(tex.outputs["Color"], nm.inputs["Color"])
    tree.links.new(nm.outputs["Normal"], shader.inputs["Normal"])
    return nm


def build_normalmap_furnace(scene, image_dir, max_tilt_deg=80.0):
    clear_file()
    image = cone_map_image("Cones", os.path.join(image_dir, f"cones_{int(max_tilt_deg)}.png"), max_tilt_deg)

    mat = bpy.data.materials.new("WhiteBumps")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    diffuse.inputs["Roughness"].default_value = 0.0
    tangent_normal_map(mat.node_tree, image, diffuse, 'Closest')
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(diffuse.outputs["BSDF"], out.inputs["Surface"])

    bpy.ops.mesh.primitive_plane_add(size=4.0, location=(0, 0, 0))
    plane = bpy.context.object
    plane.name = "BumpyPlane"
    plane.data.materials.append(mat)

    cam_data = bpy.data.cameras.new("Camera")
    cam_data.type = 'ORTHO'
    cam_data.ortho_scale = 2.0
    cam = bpy.data.objects.new("Camera", cam_data)
    cam.location = (0.0, 0.0, 3.0)
    scene.collection.objects.link(cam)
    scene.camera = cam
    world(scene, (1.0, 1.0, 1.0))
    return plane
