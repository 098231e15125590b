"""Hard case of shading normals: a smooth-shaded low-poly mirror sphere under a uniform
white world. A mirror of colour 1 reflects the world, so every pixel inside the
silhouette must be 1; reflections of the interpolated normal that go below the facets
end the path and leave a black rim near the silhouette instead.

    build_mirror_sphere(scene, segments=12)

Used by tests/blender/test_hard_mirror_sphere.py (built on the fly: nothing to keep in
sync). Run inside Blender."""
import math

import bmesh
import bpy

from scene_parts import clear_file, world


def mirror_material(name="Mirror"):
    """A Glossy BSDF, Sharp, colour 1 (no Fresnel in Blender's Glossy BSDF)."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    glossy = nodes.new("ShaderNodeBsdfGlossy")
    glossy.distribution = 'SHARP'
    glossy.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    out = nodes.new("ShaderNodeOutputMaterial")
    mat.node_tree.links.new(glossy.outputs["BSDF"], out.inputs["Surface"])
    return mat


def uv_sphere_object(name, segments, rings, radius=1.0, smooth=True):
    """A UV sphere mesh object (bmesh), faces shaded smooth or flat."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=segments, v_segments=rings, radius=radius)
    bm.to_mesh(mesh)
    bm.free()
    for poly in mesh.polygons:
        poly.use_smooth = smooth
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def build_mirror_sphere(scene, segments=12, rings=None, world_strength=1.0):
    """Empties the file and builds the scene: the sphere of radius 1 at the origin,
    a camera at distance 4 whose view the sphere nearly fills, the white world."""
    clear_file()
    ob = uv_sphere_object("MirrorSphere", segments, rings or max(segments // 2, 3))
    ob.data.materials.append(mirror_material())
    cam_data = bpy.data.cameras.new("Camera")
    cam_data.lens = 50
    cam = bpy.data.objects.new("Camera", cam_data)
    scene.collection.objects.link(cam)
    # A view from above the equator, so the poles' fans are seen too.
    cam.location = (0.0, -4.0 * math.cos(0.35), 4.0 * math.sin(0.35))
    cam.rotation_euler = (math.pi / 2 - 0.35, 0.0, 0.0)
    scene.camera = cam
    world(scene, (1.0, 1.0, 1.0), world_strength)
    return ob
