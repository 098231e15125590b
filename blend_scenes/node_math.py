"""Builds node_math.blend next to this script: node tricks that read the object and the
path rather than a texture, compared with Cycles end to end
(tests/blender/test_procedural_scenes.py).

    BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \\
        --addons strata --python blend_scenes/node_math.py [-- OTHER_PATH.blend]

Five cubes in a row share one material whose colour is Object Info Random through a
Color Ramp; a sphere mixes Glass and Glossy by a Fresnel; a card behind them emits
only for camera rays (Light Path Is Camera Ray into the Emission strength: seen, but
lighting nothing); a second card's emission strength follows a Gradient Texture over
its UVs. A grey floor, a dim world and an area lamp of 300 W. Camera 35 mm at
(0, -8, 3); 160 x 90 pixels, 64 samples. Engine STRATA. Deterministic.
"""
import math
import os
import sys

import bpy
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scene_parts  # noqa: E402
from procedural import node_material  # noqa: E402

RESOLUTION = (160, 90)
SAMPLES = 64


def random_colours(nodes, links):
    info = nodes.new("ShaderNodeObjectInfo")
    ramp = nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].color = (0.9, 0.2, 0.1, 1)
    ramp.color_ramp.elements[1].color = (0.1, 0.4, 0.9, 1)
    links.new(info.outputs["Random"], ramp.inputs["Fac"])
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    links.new(ramp.outputs["Color"], bsdf.inputs["Color"])
    return bsdf.outputs[0]


def fresnel_glass(nodes, links):
    fresnel = nodes.new("ShaderNodeFresnel")
    fresnel.inputs["IOR"].default_value = 1.5
    glass = nodes.new("ShaderNodeBsdfGlass")
    glossy = nodes.new("ShaderNodeBsdfGlossy")
    glossy.inputs["Roughness"].default_value = 0.05
    mix = nodes.new("ShaderNodeMixShader")
    links.new(fresnel.outputs["Fac"], mix.inputs["Fac"])
    links.new(glass.outputs[0], mix.inputs[1])
    links.new(glossy.outputs[0], mix.inputs[2])
    return mix.outputs[0]


def camera_only_emitter(nodes, links):
    path = nodes.new("ShaderNodeLightPath")
    strength = nodes.new("ShaderNodeMath")
    strength.operation = 'MULTIPLY'
    strength.inputs[1].default_value = 4.0
    links.new(path.outputs["Is Camera Ray"], strength.inputs[0])
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (0.2, 1.0, 0.3, 1)
    links.new(strength.outputs[0], emission.inputs["Strength"])
    return emission.outputs[0]


def gradient_emitter(nodes, links):
    coords = nodes.new("ShaderNodeTexCoord")
    gradient = nodes.new("ShaderNodeTexGradient")
    links.new(coords.outputs["UV"], gradient.inputs["Vector"])
    strength = nodes.new("ShaderNodeMath")
    strength.operation = 'MULTIPLY'
    strength.inputs[1].default_value = 8.0
    links.new(gradient.outputs["Fac"], strength.inputs[0])
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (1.0, 0.7, 0.3, 1)
    links.new(strength.outputs[0], emission.inputs["Strength"])
    return emission.outputs[0]


def card(name, mat, location, rotation):
    bpy.ops.mesh.primitive_plane_add(size=1.6, location=location, rotation=rotation)
    ob = bpy.context.object
    ob.name = name
    ob.data.materials.append(mat)


def build_scene():
    scene_parts.clear_file()
    scene = bpy.context.scene
    scene_parts.world(scene, (0.08, 0.08, 0.1))
    bpy.ops.mesh.primitive_plane_add(size=12.0)
    bpy.context.object.data.materials.append(scene_parts.diffuse_material("Floor", (0.6, 0.6, 0.6)))
    random = node_material("RandomColours", random_colours)
    for k in range(5):
        bpy.ops.mesh.primitive_cube_add(size=0.6, location=(-2.4 + 1.2 * k, -1.0, 0.3))
        bpy.context.object.name = f"Cube{k}"
        bpy.context.object.data.materials.append(random)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.7, location=(0.0, 0.6, 0.7), segments=48, ring_count=24)
    bpy.context.object.data.materials.append(node_material("FresnelGlass", fresnel_glass))
    bpy.ops.object.shade_smooth()
    card("CameraOnly", node_material("CameraOnly", camera_only_emitter), (-2.0, 2.0, 1.2),
         (math.radians(90), 0, 0))
    card("Gradient", node_material("GradientGlow", gradient_emitter), (2.0, 2.0, 1.2), (math.radians(90), 0, 0))
    bpy.ops.object.light_add(type='AREA', location=(-1.0, -3.0, 4.0))
    lamp = bpy.context.object
    lamp.data.energy = 300.0
    lamp.data.size = 2.0
    lamp.rotation_euler = (math.radians(35), 0.0, math.radians(-15))
    bpy.ops.object.camera_add(location=(0.0, -8.0, 3.0))
    cam = bpy.context.object
    cam.data.lens = 35.0
    cam.rotation_euler = (Vector((0.0, 0.5, 0.8)) - cam.location).to_track_quat('-Z', 'Y').to_euler()
    scene.camera = cam
    scene_parts.render_defaults(scene, RESOLUTION, SAMPLES)
    return scene


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    path = argv[0] if argv else os.path.join(HERE, "node_math.blend")
    build_scene()
    scene_parts.save(path)
