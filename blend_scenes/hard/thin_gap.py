"""Hard case: two parallel surfaces 4e-5 apart near the origin; no light may leak
through the gap.

    build(lid=True)    # the case
    build(lid=False)   # the same without the lid: the box's ceiling is lit

A closed box (x, y in [-1, 1], z in [-2, 0], one mesh so its edges are watertight):
diffuse floor and walls, and a ceiling at z = 0 of Translucent BSDF, which passes
light on to the other side. A diffuse lid, a 4 x 4 square at z = GAP = 4e-5, covers
it; a point light 1.5 m above lights the lid; the world is black. Nothing inside the
box can see light except through the lid, so the correct image from the camera
inside (looking up at the ceiling) is black. A leak needs a ray origin pushed past
the lid: the ceiling's transmitted rays and its shadow rays towards the light leave
from its upper side, 4e-5 below the lid, so an origin offset of more than the gap
(a fixed 1e-4, say) sends them straight to the light.

Used by tests/blender/test_hard_thin_gap.py."""
import math

import bpy

from scene_parts import clear_file, diffuse_material, world

GAP = 4e-5


def _translucent_material(name, colour):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    bsdf = nodes.new("ShaderNodeBsdfTranslucent")
    bsdf.inputs["Color"].default_value = (*colour, 1.0)
    out = nodes.new("ShaderNodeOutputMaterial")
    mat.node_tree.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return mat


def _box():
    """The closed box, faces wound outwards; the ceiling (slot 1) is the last face."""
    v = [(x, y, z) for z in (-2.0, 0.0) for y in (-1.0, 1.0) for x in (-1.0, 1.0)]
    # v[0..3] bottom (z = -2), v[4..7] top (z = 0); index = 4 * top + 2 * (y > 0) + (x > 0)
    faces = [(0, 2, 3, 1), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6), (4, 5, 7, 6)]
    mesh = bpy.data.meshes.new("Box")
    mesh.from_pydata(v, [], faces)
    mesh.materials.append(diffuse_material("BoxWalls", (0.8, 0.8, 0.8)))
    mesh.materials.append(_translucent_material("Ceiling", (0.9, 0.9, 0.9)))
    mesh.polygons.foreach_set("material_index", [0, 0, 0, 0, 0, 1])
    mesh.update()
    return mesh


def build(lid=True):
    clear_file()
    scene = bpy.context.scene
    scene.render.engine = 'STRATA'
    world(scene, (0.0, 0.0, 0.0))
    box = bpy.data.objects.new("Box", _box())
    scene.collection.objects.link(box)
    if lid:
        mesh = bpy.data.meshes.new("Lid")
        mesh.from_pydata([(-2, -2, GAP), (2, -2, GAP), (2, 2, GAP), (-2, 2, GAP)], [], [(0, 1, 2, 3)])
        mesh.materials.append(diffuse_material("Lid", (0.8, 0.8, 0.8)))
        scene.collection.objects.link(bpy.data.objects.new("Lid", mesh))
    light = bpy.data.lights.new("Lamp", 'POINT')
    light.energy = 1000.0
    light.shadow_soft_size = 0.1
    lamp = bpy.data.objects.new("Lamp", light)
    lamp.location = (0.2, 0.1, 1.5)
    scene.collection.objects.link(lamp)
    cam = bpy.data.cameras.new("Camera")
    cam.lens = 20
    cam.clip_start = 0.01
    cam_ob = bpy.data.objects.new("Camera", cam)
    cam_ob.location = (0.0, 0.0, -1.8)
    cam_ob.rotation_euler = (math.pi, 0.0, 0.0)  # looking up, at the ceiling
    scene.collection.objects.link(cam_ob)
    scene.camera = cam_ob
    return scene
