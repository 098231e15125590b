"""Builds caustic.blend, a box with a glass sphere and a mirror sphere, next to this
script (issue 4: the scene that shows Strata's Caustic pass).

    BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \
        --addons strata --python blend_scenes/caustic.py [-- OTHER_PATH.blend]

Run it with the add-on enabled so the file stores the view layer's Strata passes
(without it the file is the same but Strata's pass settings are left at their
defaults, and the script says so).

The room is the Cornell box's (cornell.py: measured walls, red left, green right,
white floor, ceiling and back wall) without its two blocks.
In it:
- a smooth glass sphere (Glass BSDF, Sharp, IOR 1.5, white) of radius 0.8 resting
  on the floor left of centre;
- a mirror sphere (Glossy BSDF, Sharp, colour 0.9) of radius 0.75 resting on the
  floor right of centre, further back;
- one square area lamp (1.2 m, 300 W, warm white) high on the left, turned to face
  the glass sphere's centre from 53 degrees above the horizontal.
The lamp is placed to the side, not at the ceiling's centre, so that the camera can
see the caustic: a glass sphere of IOR 1.5 focuses light 1.5 radii from its centre,
so light from straight above would focus under the sphere, hidden by the sphere
itself from any camera looking at the box from the front. From 53 degrees up and
to the left the focus falls on the floor just right of the sphere
(CAUSTIC_CENTRE below, 0.6 m from the sphere's centre), inside the sphere's
shadow, where Diffuse Direct is dark and the Caustic pass is bright.
The camera is the Cornell box's moved closer (Y = -3.5, 2.3 m up) and tilted 12
degrees down, so the spheres fill the frame.

Passes enabled on the view layer: Strata's default path-class passes (Emission,
Environment, Diffuse Direct, Diffuse Indirect, Caustic, Glossy Direct, Glossy
Indirect) and, for both engines, Blender's Cycles-compatible light passes
(Diffuse / Glossy / Transmission x Direct / Indirect / Color, Emission,
Environment), so Strata and Cycles render the same pass names.

The file's engine is STRATA; Cycles' settings are matched (matched_settings.py:
caustics on, filter glossy 0, no clamping, no denoising, no adaptive sampling).
Deterministic: no random numbers, no time.
"""
import math
import os
import sys

import bpy
import bmesh
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cornell  # noqa: E402  (the room, camera and engine id)
import matched_settings  # noqa: E402
from scene_parts import clear_file, world  # noqa: E402

GLASS_CENTRE = Vector((-0.9, 2.4, 0.8))
GLASS_RADIUS = 0.8
MIRROR_CENTRE = Vector((1.35, 3.6, 0.75))
MIRROR_RADIUS = 0.75
LAMP_CENTRE = Vector((-2.1, 2.4, 2.4))
LAMP_SIZE = 1.2          # m, square
LAMP_POWER = 300.0       # W
LAMP_COLOUR = (1.0, 0.85, 0.7)
MIRROR_COLOUR = (0.9, 0.9, 0.9)
# The Cornell camera moved closer and tilted down, so the spheres fill more of the
# frame: 35 mm lens on 25 mm film, looking along +Y and 12 degrees down.
CAMERA_LOCATION = Vector((0.0, -3.5, 2.3))
CAMERA_TILT_DEG = 12.0


def _floor_hit_through_centre():
    """Where the ray from the lamp's centre through the glass sphere's centre meets
    the floor (z = 0): the middle of the caustic, to first order."""
    d = (GLASS_CENTRE - LAMP_CENTRE).normalized()
    t = -GLASS_CENTRE.z / d.z
    return GLASS_CENTRE + d * t


# The caustic's middle on the floor (world coordinates), for tests that look for it.
CAUSTIC_CENTRE = _floor_hit_through_centre()

# Blender's Cycles-compatible light pass toggles, enabled for both engines.
CYCLES_LIGHT_PASS_TOGGLES = (
    "use_pass_diffuse_direct", "use_pass_diffuse_indirect", "use_pass_diffuse_color",
    "use_pass_glossy_direct", "use_pass_glossy_indirect", "use_pass_glossy_color",
    "use_pass_transmission_direct", "use_pass_transmission_indirect",
    "use_pass_transmission_color", "use_pass_emit", "use_pass_environment",
)


def enable_passes(view_layer):
    """Turns on the Cycles-compatible light passes and, when the add-on is enabled,
    Strata's default path-class passes. Returns False when Strata's settings were not
    there to set."""
    for toggle in CYCLES_LIGHT_PASS_TOGGLES:
        setattr(view_layer, toggle, True)
    if not hasattr(view_layer, "strata"):
        return False
    view_layer.strata.use_pass_path_classes = True
    return True


def smooth_sphere(name, radius, centre, material, subdivisions=5):
    """An ico sphere with smooth shading (interpolated vertex normals): 20480 faces at
    subdivision 5, whose vertex normals are exact radial directions."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=subdivisions, radius=radius)
    for f in bm.faces:
        f.smooth = True
    bm.to_mesh(mesh)
    bm.free()
    mesh.materials.append(material)
    ob = bpy.data.objects.new(name, mesh)
    ob.location = centre
    bpy.context.scene.collection.objects.link(ob)
    return ob


def _material(name, node_type, inputs, viewport_colour, distribution=None):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    node = nodes.new(node_type)
    if distribution is not None:
        node.distribution = distribution
    for socket, value in inputs.items():
        node.inputs[socket].default_value = value
    out = nodes.new("ShaderNodeOutputMaterial")
    out.target = 'ALL'
    mat.node_tree.links.new(node.outputs["BSDF"], out.inputs["Surface"])
    mat.diffuse_color = (*viewport_colour, 1.0)
    return mat


def glass_material():
    return _material("Glass", "ShaderNodeBsdfGlass",
                     {"Color": (1.0, 1.0, 1.0, 1.0), "Roughness": 0.0, "IOR": 1.5},
                     (0.8, 0.9, 1.0), distribution='SHARP')


def mirror_material():
    return _material("Mirror", "ShaderNodeBsdfGlossy",
                     {"Color": (*MIRROR_COLOUR, 1.0), "Roughness": 0.0},
                     MIRROR_COLOUR, distribution='SHARP')


def build():
    clear_file()
    scene = bpy.context.scene
    scene.name = "Caustic"
    cornell.build_walls(cornell.room_materials())
    smooth_sphere("GlassSphere", GLASS_RADIUS, GLASS_CENTRE, glass_material())
    smooth_sphere("MirrorSphere", MIRROR_RADIUS, MIRROR_CENTRE, mirror_material())

    lamp = bpy.data.lights.new("SideLamp", 'AREA')
    lamp.shape = 'SQUARE'
    lamp.size = LAMP_SIZE
    lamp.energy = LAMP_POWER
    lamp.color = LAMP_COLOUR
    lamp.cycles.use_multiple_importance_sampling = True
    lamp_ob = bpy.data.objects.new("SideLamp", lamp)
    lamp_ob.location = LAMP_CENTRE
    # Lamps emit along their -Z: point it at the glass sphere's centre.
    lamp_ob.rotation_euler = (GLASS_CENTRE - LAMP_CENTRE).to_track_quat('-Z', 'Y').to_euler()
    lamp_ob.visible_camera = True
    scene.collection.objects.link(lamp_ob)

    cam_ob = cornell.build_camera(scene)
    cam_ob.location = CAMERA_LOCATION
    cam_ob.rotation_euler = (math.radians(90.0 - CAMERA_TILT_DEG), 0.0, 0.0)
    world(scene, (0.0, 0.0, 0.0), name="Black")

    scene.frame_set(1)
    cornell.set_engine_strata(scene)
    scene.view_settings.view_transform = 'Filmic'
    scene.view_settings.look = 'None'
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.image_settings.file_format = 'PNG'
    matched_settings.apply(scene, samples=256, seed=0, resolution=(512, 512), threads=0,
                           filter_type='BLACKMAN_HARRIS', filter_width=1.5,
                           bounces=matched_settings.DEFAULT_BOUNCES)
    if not enable_passes(scene.view_layers[0]):
        print("caustic.py: the Strata add-on is not enabled; the file has Blender's "
              "light passes but not Strata's path-class passes (run with --addons strata)")
    return scene


def save(path):
    bpy.context.preferences.filepaths.save_version = 0   # no .blend1
    bpy.ops.wm.save_as_mainfile(filepath=path, compress=True, relative_remap=False)
    print(f"wrote {path}")


if __name__ == "__main__":
    build()
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    save(os.path.abspath(args[0]) if args else os.path.join(HERE, "caustic.blend"))
