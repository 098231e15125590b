"""Hard case: coplanar overlapping faces (z-fighting), whose result must still be
deterministic: the same image bit for bit on every render with the same seed and
any thread count.

    build()

Seen from above at 45 degrees under a sun: a red and a green square as two objects
in the same plane, overlapping by half; a third object whose every triangle exists
twice on the same vertices positions (a duplicated face, blue in slot 0, yellow in
slot 1); and a grey floor 1e-7 below them all (nearly coplanar, inside float
resolution at these coordinates).

Used by tests/blender/test_hard_coplanar.py."""
import math

import bpy

from scene_parts import clear_file, diffuse_material, world


def _object(scene, name, vertices, triangles, materials, slots=None, location=(0, 0, 0)):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], triangles)
    for m in materials:
        mesh.materials.append(m)
    if slots is not None:
        mesh.polygons.foreach_set("material_index", slots)
    mesh.update()
    ob = bpy.data.objects.new(name, mesh)
    ob.location = location
    scene.collection.objects.link(ob)
    return ob


def _square(size, x=0.0, y=0.0, z=0.0):
    h = size / 2
    return [(x - h, y - h, z), (x + h, y - h, z), (x + h, y + h, z), (x - h, y + h, z)]


def build():
    clear_file()
    scene = bpy.context.scene
    scene.render.engine = 'STRATA'
    world(scene, (0.1, 0.1, 0.12))
    red, green = diffuse_material("Red", (0.8, 0.1, 0.1)), diffuse_material("Green", (0.1, 0.8, 0.1))
    blue, yellow = diffuse_material("Blue", (0.1, 0.1, 0.8)), diffuse_material("Yellow", (0.8, 0.8, 0.1))
    quad = [(0, 1, 2), (0, 2, 3)]
    _object(scene, "Floor", _square(6.0, z=-1e-7), quad, [diffuse_material("Grey", (0.5, 0.5, 0.5))])
    _object(scene, "RedSquare", _square(1.2, x=-0.3), quad, [red])
    _object(scene, "GreenSquare", _square(1.2, x=0.3), quad, [green])
    doubled = _square(1.0, y=1.2) + _square(1.0, y=1.2)
    _object(scene, "DoubledFaces", doubled, quad + [(4, 5, 6), (4, 6, 7)], [blue, yellow],
            slots=[0, 0, 1, 1])
    sun = bpy.data.lights.new("Sun", 'SUN')
    sun.energy = 3.0
    sun_ob = bpy.data.objects.new("Sun", sun)
    sun_ob.rotation_euler = (math.radians(30), 0, math.radians(20))
    scene.collection.objects.link(sun_ob)
    cam = bpy.data.cameras.new("Camera")
    cam.lens = 35
    cam_ob = bpy.data.objects.new("Camera", cam)
    cam_ob.location = (0, -3.0, 3.3)
    cam_ob.rotation_euler = (math.radians(45), 0, 0)
    scene.collection.objects.link(cam_ob)
    scene.camera = cam_ob
    return scene
