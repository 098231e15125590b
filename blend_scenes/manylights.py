"""Builds manylights.blend next to this script (issue 7, many lights): a town square
at night lit by 104 lamps of every type and a glowing ring of about 10k emissive
triangles, the scene where choosing lights by power alone (Cycles 3.4) wastes most
shadow rays on lamps far from the shading point.

    BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \\
        --addons strata --python blend_scenes/manylights.py [-- OTHER_PATH.blend]

Deterministic (a seeded random.Random, no time):
- a 40 m floor (diffuse 0.5) with 16 objects on a 4 x 4 grid: boxes and spheres,
  diffuse in several colours, two of them a rough Principled (roughness 0.3);
- 48 point lamps (half with a 0.1 m radius), 24 spots and 30 area lamps (square,
  rectangle, disk, ellipse) of 5-150 W, 0.4-3 m above the floor over 30 x 30 m, in
  warm and cold colours, all visible to the camera as in Strata;
- 2 suns: a dim bluish moon (0.02 W/m^2, 0.5 degrees) and a dimmer one from
  another side (0.01, delta);
- a torus of 160 x 32 segments (10240 triangles) lying on the floor in the middle,
  emission strength 4 (warm white);
- a near-black world (0.005); a 40 mm camera 14 m up and 22 m back looking at the
  square's near half; 256 x 256, 64 samples.
"""
import math
import os
import random
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scene_parts  # noqa: E402

COLOURS = [(1.0, 0.75, 0.45), (1.0, 0.9, 0.8), (0.7, 0.8, 1.0), (1.0, 0.5, 0.3), (0.6, 1.0, 0.7)]


def principled(name, colour, roughness):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    mat.diffuse_color = (*colour, 1.0)
    return mat


def add_lamp(scene, name, kind, location, rotation, energy, colour, **data):
    lamp = bpy.data.lights.new(name, kind)
    lamp.energy = energy
    lamp.color = colour
    for key, value in data.items():
        setattr(lamp, key, value)
    ob = bpy.data.objects.new(name, lamp)
    ob.location = location
    ob.rotation_euler = rotation
    ob.visible_camera = True   # Blender's default for lamps is False: these are meant to be seen
    scene.collection.objects.link(ob)
    return ob


def lamps(scene, rng):
    count = 0
    def spot_xy():
        return rng.uniform(-15, 15), rng.uniform(-15, 15)
    for i in range(48):
        x, y = spot_xy()
        add_lamp(scene, f"Point.{i:03d}", 'POINT', (x, y, rng.uniform(0.4, 3.0)), (0, 0, 0),
                 rng.uniform(5, 150), rng.choice(COLOURS),
                 shadow_soft_size=0.1 if i % 2 else 0.0)
        count += 1
    for i in range(24):
        x, y = spot_xy()
        tilt = (rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 0)
        add_lamp(scene, f"Spot.{i:03d}", 'SPOT', (x, y, rng.uniform(1.5, 3.0)), tilt,
                 rng.uniform(20, 150), rng.choice(COLOURS), shadow_soft_size=0.05 * (i % 3),
                 spot_size=math.radians(rng.uniform(30, 90)), spot_blend=rng.uniform(0.0, 0.5))
        count += 1
    shapes = ('SQUARE', 'RECTANGLE', 'DISK', 'ELLIPSE')
    for i in range(30):
        x, y = spot_xy()
        tilt = (rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(0, math.pi))
        add_lamp(scene, f"Area.{i:03d}", 'AREA', (x, y, rng.uniform(1.0, 3.0)), tilt,
                 rng.uniform(10, 120), rng.choice(COLOURS), shape=shapes[i % 4],
                 size=rng.uniform(0.3, 1.0), size_y=rng.uniform(0.2, 0.6))
        count += 1
    add_lamp(scene, "Moon", 'SUN', (0, 0, 20), (math.radians(50), 0, math.radians(30)), 0.02,
             (0.7, 0.8, 1.0), angle=math.radians(0.5))
    add_lamp(scene, "Glow", 'SUN', (0, 0, 20), (math.radians(-35), math.radians(20), 0), 0.01,
             (1.0, 0.8, 0.6), angle=0.0)
    return count + 2


def build(blend_path):
    scene = bpy.context.scene
    scene_parts.clear_file()
    scene.name = "ManyLights"
    scene_parts.world(scene, (1.0, 1.0, 1.0), 0.005)
    rng = random.Random(7)

    bpy.ops.mesh.primitive_plane_add(size=40.0, location=(0, 0, 0))
    floor = bpy.context.object
    floor.name = "Floor"
    floor.data.materials.append(scene_parts.diffuse_material("Floor", (0.5, 0.5, 0.5)))

    mats = [scene_parts.diffuse_material(f"Diffuse.{i}", c) for i, c in
            enumerate([(0.8, 0.2, 0.2), (0.2, 0.6, 0.8), (0.8, 0.8, 0.8), (0.3, 0.7, 0.3)])]
    mats += [principled("Rough", (0.9, 0.6, 0.3), 0.3), principled("Rough.Grey", (0.6, 0.6, 0.6), 0.3)]
    for i in range(16):
        x, y = -12 + 8 * (i % 4), -12 + 8 * (i // 4)
        if i % 2:
            bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=32, ring_count=16, location=(x, y, 1.0))
            bpy.ops.object.shade_smooth()
        else:
            size = rng.uniform(1.0, 2.5)
            bpy.ops.mesh.primitive_cube_add(size=size, location=(x, y, size / 2),
                                            rotation=(0, 0, rng.uniform(0, math.pi)))
        ob = bpy.context.object
        ob.name = f"Object.{i:02d}"
        ob.data.materials.append(mats[i % len(mats)])

    bpy.ops.mesh.primitive_torus_add(major_segments=160, minor_segments=32, major_radius=3.0,
                                     minor_radius=0.15, location=(0, 0, 0.15))
    ring = bpy.context.object
    ring.name = "NeonRing"
    ring.data.materials.append(scene_parts.emission_material("Neon", (1.0, 0.85, 0.6), 4.0))

    count = lamps(scene, rng)

    scene_parts.camera(scene, (0.0, -22.0, 14.0), math.atan2(20.0, 14.0), 40.0)  # looks at (0, -2, 0)
    scene_parts.render_defaults(scene, (256, 256), 64)
    print(f"manylights: {count} lamps, {len(ring.data.polygons) * 2} emissive triangles")
    return scene


if __name__ == "__main__":
    out = scene_parts.output_path(HERE, "manylights.blend")
    build(out)
    scene_parts.save(out)
