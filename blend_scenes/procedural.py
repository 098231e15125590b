"""Builds procedural.blend next to this script: the node graphs users wire, each on its
own object, so that Strata's shading programs are compared with Cycles end to end
(tests/blender/test_procedural_scenes.py; bench/compare_cycles.py times it).

    BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \\
        --addons strata --python blend_scenes/procedural.py [-- OTHER_PATH.blend]

On a 10 m floor of a Checker Texture through a Mapping node (scaled and rotated), left
to right: a sphere whose Base Color is Noise -> Color Ramp; a sphere of Diffuse and
Glossy mixed by Layer Weight (Facing), bumped by a Noise height; a sphere whose
roughness is Voronoi -> Map Range on a metal; and behind them a Brick Texture wall.
Light: a grey world and a 3 x 2 m area lamp of 500 W. Camera 35 mm at (0, -9, 3)
looking at the row; 160 x 90 pixels, 64 samples. Engine STRATA. Deterministic.

build_scene(scene_parts-style helpers only) is importable: the test builds the same
scene in memory.
"""
import math
import os
import sys

import bpy
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scene_parts  # noqa: E402

RESOLUTION = (160, 90)
SAMPLES = 64


def node_material(name, build):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(build(nodes, links), out.inputs["Surface"])
    return mat


def checker_floor(nodes, links):
    coords = nodes.new("ShaderNodeTexCoord")
    mapping = nodes.new("ShaderNodeMapping")
    mapping.inputs["Scale"].default_value = (3.0, 3.0, 3.0)
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(30))
    links.new(coords.outputs["Object"], mapping.inputs["Vector"])
    checker = nodes.new("ShaderNodeTexChecker")
    checker.inputs["Color1"].default_value = (0.8, 0.8, 0.75, 1)
    checker.inputs["Color2"].default_value = (0.1, 0.12, 0.15, 1)
    links.new(mapping.outputs[0], checker.inputs["Vector"])
    bsdf = nodes.new("ShaderNodeBsdfPrincipled")
    bsdf.inputs["Roughness"].default_value = 0.6
    links.new(checker.outputs["Color"], bsdf.inputs["Base Color"])
    return bsdf.outputs[0]


def noise_ramp(nodes, links):
    noise = nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = 4.0
    noise.inputs["Detail"].default_value = 4.0
    ramp = nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].position = 0.35
    ramp.color_ramp.elements[0].color = (0.05, 0.2, 0.6, 1)
    ramp.color_ramp.elements[1].position = 0.65
    ramp.color_ramp.elements[1].color = (0.9, 0.6, 0.1, 1)
    links.new(noise.outputs["Fac"], ramp.inputs["Fac"])
    bsdf = nodes.new("ShaderNodeBsdfPrincipled")
    links.new(ramp.outputs["Color"], bsdf.inputs["Base Color"])
    return bsdf.outputs[0]


def bumped_layer_mix(nodes, links):
    noise = nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = 8.0
    bump = nodes.new("ShaderNodeBump")
    bump.inputs["Strength"].default_value = 0.6
    links.new(noise.outputs["Fac"], bump.inputs["Height"])
    weight = nodes.new("ShaderNodeLayerWeight")
    weight.inputs["Blend"].default_value = 0.4
    links.new(bump.outputs["Normal"], weight.inputs["Normal"])
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (0.7, 0.15, 0.1, 1)
    glossy = nodes.new("ShaderNodeBsdfGlossy")
    glossy.inputs["Roughness"].default_value = 0.15
    for bsdf in (diffuse, glossy):
        links.new(bump.outputs["Normal"], bsdf.inputs["Normal"])
    mix = nodes.new("ShaderNodeMixShader")
    links.new(weight.outputs["Facing"], mix.inputs["Fac"])
    links.new(diffuse.outputs[0], mix.inputs[1])
    links.new(glossy.outputs[0], mix.inputs[2])
    return mix.outputs[0]


def voronoi_roughness(nodes, links):
    voronoi = nodes.new("ShaderNodeTexVoronoi")
    voronoi.inputs["Scale"].default_value = 6.0
    remap = nodes.new("ShaderNodeMapRange")
    remap.inputs["To Min"].default_value = 0.05
    remap.inputs["To Max"].default_value = 0.6
    links.new(voronoi.outputs["Distance"], remap.inputs["Value"])
    bsdf = nodes.new("ShaderNodeBsdfPrincipled")
    bsdf.inputs["Base Color"].default_value = (0.9, 0.7, 0.4, 1)
    bsdf.inputs["Metallic"].default_value = 1.0
    links.new(remap.outputs["Result"], bsdf.inputs["Roughness"])
    return bsdf.outputs[0]


def brick_wall(nodes, links):
    brick = nodes.new("ShaderNodeTexBrick")
    brick.inputs["Scale"].default_value = 3.0
    brick.inputs["Color1"].default_value = (0.55, 0.2, 0.1, 1)
    brick.inputs["Color2"].default_value = (0.4, 0.15, 0.08, 1)
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    links.new(brick.outputs["Color"], bsdf.inputs["Color"])
    return bsdf.outputs[0]


def sphere(name, mat, x):
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.8, location=(x, 0.0, 0.8), segments=48, ring_count=24)
    ob = bpy.context.object
    ob.name = name
    ob.data.materials.append(mat)
    bpy.ops.object.shade_smooth()


def build_scene():
    scene_parts.clear_file()
    scene = bpy.context.scene
    scene_parts.world(scene, (0.3, 0.32, 0.35))
    bpy.ops.mesh.primitive_plane_add(size=10.0)
    bpy.context.object.name = "Floor"
    bpy.context.object.data.materials.append(node_material("CheckerFloor", checker_floor))
    sphere("NoiseRamp", node_material("NoiseRamp", noise_ramp), -2.0)
    sphere("BumpedMix", node_material("BumpedMix", bumped_layer_mix), 0.0)
    sphere("VoronoiMetal", node_material("VoronoiMetal", voronoi_roughness), 2.0)
    bpy.ops.mesh.primitive_plane_add(size=6.0, location=(0.0, 2.5, 3.0), rotation=(math.radians(90), 0, 0))
    bpy.context.object.name = "Wall"
    bpy.context.object.data.materials.append(node_material("BrickWall", brick_wall))
    bpy.ops.object.light_add(type='AREA', location=(1.5, -3.0, 5.0))
    lamp = bpy.context.object
    lamp.data.energy = 500.0
    lamp.data.shape = 'RECTANGLE'
    lamp.data.size, lamp.data.size_y = 3.0, 2.0
    lamp.rotation_euler = (math.radians(35), 0.0, math.radians(15))
    bpy.ops.object.camera_add(location=(0.0, -9.0, 3.0))
    cam = bpy.context.object
    cam.data.lens = 35.0
    direction = Vector((0.0, 0.0, 1.0)) - cam.location
    cam.rotation_euler = direction.to_track_quat('-Z', 'Y').to_euler()
    scene.camera = cam
    scene_parts.render_defaults(scene, RESOLUTION, SAMPLES)
    return scene


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    path = argv[0] if argv else os.path.join(HERE, "procedural.blend")
    build_scene()
    scene_parts.save(path)
