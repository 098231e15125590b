"""Builds cornell.blend, the Cornell box, next to this script.

    blender -b --factory-startup --python blend_scenes/cornell.py [-- OTHER_PATH.blend]

Geometry is the measured data published by the Cornell Program of Computer Graphics
(www.graphics.cornell.edu/online/box/data.html), in millimetres with Y up; here it
is scaled to 1 unit = 10 mm (a 5.5 m box) and turned to Blender's Z up
(X = 278 - x, Y = z, Z = y: a rotation, so the red wall stays on the left).
The lamp is a rectangular AREA light of the measured size just below the ceiling,
facing down; the camera is the measured pinhole (35 mm lens, 25 mm square film).

Materials are Diffuse BSDF with roughness 0 (Lambertian in Cycles as in Strata),
reflectances as in the pbrt/Mitsuba versions of the box. The world is black.
The file's engine is STRATA; Cycles' settings are matched for a fair comparison
(matched_settings.py). The output is deterministic: no random numbers, no time.
"""
import math
import os
import sys

import bpy
import bmesh
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import matched_settings  # noqa: E402
from scene_parts import clear_file, diffuse_material, world  # noqa: E402

MM = 0.01  # Blender units per millimetre of the measured data

WHITE = (0.725, 0.71, 0.68)
RED = (0.63, 0.065, 0.05)
GREEN = (0.14, 0.45, 0.091)
LIGHT_COLOUR = (1.0, 0.78, 0.54)   # warm, as the measured lamp's spectrum
LIGHT_POWER = 500.0                # watts; a well exposed image with Filmic

# Quads in the measured data's coordinates (mm, Y up).
WALLS = {
    "Floor": ("White", [(552.8, 0, 0), (0, 0, 0), (0, 0, 559.2), (549.6, 0, 559.2)]),
    "Ceiling": ("White", [(556, 548.8, 0), (556, 548.8, 559.2), (0, 548.8, 559.2), (0, 548.8, 0)]),
    "BackWall": ("White", [(549.6, 0, 559.2), (0, 0, 559.2), (0, 548.8, 559.2), (556, 548.8, 559.2)]),
    "RightWall": ("Green", [(0, 0, 559.2), (0, 0, 0), (0, 548.8, 0), (0, 548.8, 559.2)]),
    "LeftWall": ("Red", [(552.8, 0, 0), (549.6, 0, 559.2), (556, 548.8, 559.2), (556, 548.8, 0)]),
}
BLOCKS = {
    "ShortBlock": [
        [(130, 165, 65), (82, 165, 225), (240, 165, 272), (290, 165, 114)],
        [(290, 0, 114), (290, 165, 114), (240, 165, 272), (240, 0, 272)],
        [(130, 0, 65), (130, 165, 65), (290, 165, 114), (290, 0, 114)],
        [(82, 0, 225), (82, 165, 225), (130, 165, 65), (130, 0, 65)],
        [(240, 0, 272), (240, 165, 272), (82, 165, 225), (82, 0, 225)],
    ],
    "TallBlock": [
        [(423, 330, 247), (265, 330, 296), (314, 330, 456), (472, 330, 406)],
        [(423, 0, 247), (423, 330, 247), (472, 330, 406), (472, 0, 406)],
        [(472, 0, 406), (472, 330, 406), (314, 330, 456), (314, 0, 456)],
        [(314, 0, 456), (314, 330, 456), (265, 330, 296), (265, 0, 296)],
        [(265, 0, 296), (265, 330, 296), (423, 330, 247), (423, 0, 247)],
    ],
}
LIGHT_CENTRE_MM = (278.0, 548.8 - 1.0, 279.5)   # 1 mm below the ceiling
LIGHT_SIZE_MM = (130.0, 105.0)                   # along x, along z
CAMERA_MM = (278.0, 273.0, -800.0)


def to_blender(p):
    x, y, z = p
    return Vector(((278.0 - x) * MM, z * MM, y * MM))


def mesh_object(name, quads, material, inward_to=None):
    """A flat-shaded mesh of quads. Faces point towards `inward_to` (walls, seen from
    inside the room) or away from the mesh's centre (blocks)."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    for quad in quads:
        verts = [bm.verts.new(to_blender(p)) for p in quad]
        bm.faces.new(verts)
    bmesh.ops.remove_doubles(bm, verts=bm.verts, dist=1e-6)
    centre = sum((v.co for v in bm.verts), Vector()) / len(bm.verts)
    for f in bm.faces:
        f.normal_update()
        target = inward_to if inward_to is not None else centre
        towards = (target - f.calc_center_median()).dot(f.normal) > 0
        if towards == (inward_to is None):   # blocks: outward; walls: inward
            f.normal_flip()
    bm.to_mesh(mesh)
    bm.free()
    mesh.materials.append(material)
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def set_engine_strata(scene):
    """Stores the engine id STRATA in the file. Blender accepts only a registered
    engine id; without the add-on, a stand-in class with that id is registered for
    the assignment (the .blend keeps only the id string) and removed again."""
    try:
        scene.render.engine = 'STRATA'
        return
    except TypeError:
        pass

    class StandIn(bpy.types.RenderEngine):
        bl_idname = 'STRATA'
        bl_label = "Strata"

    bpy.utils.register_class(StandIn)
    try:
        scene.render.engine = 'STRATA'
    finally:
        bpy.utils.unregister_class(StandIn)


def room_materials():
    return {"White": diffuse_material("White", WHITE), "Red": diffuse_material("Red", RED),
            "Green": diffuse_material("Green", GREEN)}


def build_walls(mats):
    """The five walls of the box (open towards the camera), faces pointing inwards."""
    room_centre = to_blender((278.0, 274.4, 279.6))
    for name, (mat, quad) in WALLS.items():
        mesh_object(name, [quad], mats[mat], inward_to=room_centre)


def build_camera(scene):
    """The measured pinhole camera: 35 mm lens, 25 mm film, looking along +Y."""
    cam = bpy.data.cameras.new("Camera")
    cam.type = 'PERSP'
    cam.lens = 35.0
    cam.sensor_fit = 'AUTO'
    cam.sensor_width = 25.0
    cam.clip_start = 0.1
    cam.clip_end = 100.0
    cam_ob = bpy.data.objects.new("Camera", cam)
    cam_ob.location = to_blender(CAMERA_MM)
    cam_ob.rotation_euler = (math.pi / 2, 0.0, 0.0)   # looks along +Y, Z up
    scene.collection.objects.link(cam_ob)
    scene.camera = cam_ob
    return cam_ob


def build():
    clear_file()
    scene = bpy.context.scene
    scene.name = "Cornell"
    mats = room_materials()
    build_walls(mats)
    for name, quads in BLOCKS.items():
        mesh_object(name, quads, mats["White"])

    light = bpy.data.lights.new("CeilingLight", 'AREA')
    light.shape = 'RECTANGLE'
    light.size = LIGHT_SIZE_MM[0] * MM     # local X = world -x of the data: along x
    light.size_y = LIGHT_SIZE_MM[1] * MM
    light.energy = LIGHT_POWER
    light.color = LIGHT_COLOUR
    light.cycles.use_multiple_importance_sampling = True
    light_ob = bpy.data.objects.new("CeilingLight", light)
    light_ob.location = to_blender(LIGHT_CENTRE_MM)   # no rotation: emits along -Z
    light_ob.visible_camera = True   # Blender's default for lights is False; show the lamp
    scene.collection.objects.link(light_ob)

    build_camera(scene)

    world(scene, (0.0, 0.0, 0.0), name="Black")

    scene.frame_set(1)
    set_engine_strata(scene)
    scene.view_settings.view_transform = 'Filmic'
    scene.view_settings.look = 'None'
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.image_settings.file_format = 'PNG'
    matched_settings.apply(scene, samples=128, seed=0, resolution=(512, 512), threads=0,
                           filter_type='BLACKMAN_HARRIS', filter_width=1.5,
                           bounces=matched_settings.DEFAULT_BOUNCES)
    return scene


if __name__ == "__main__":
    build()
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    path = os.path.abspath(args[0]) if args else os.path.join(HERE, "cornell.blend")
    bpy.context.preferences.filepaths.save_version = 0   # no cornell.blend1
    bpy.ops.wm.save_as_mainfile(filepath=path, compress=True, relative_remap=False)
    print(f"cornell.py: wrote {path}")
