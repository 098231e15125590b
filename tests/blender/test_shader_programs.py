"""Materials whose node graphs vary over the surface, rendered through shading
programs, as Cycles renders them.

The scene (built here, 48 x 48 px, 256 samples, both engines matched): under an area
lamp, a floor whose Diffuse colour is a Combine XYZ of sines of its Object coordinates
(stripes), a sphere whose Mix Shader of Diffuse and Glossy takes its Fac from the
Normal coordinate's z through Math nodes, and a card whose Emission strength follows
its UV. And Texture Coordinate's Window on a plane filling a shifted, tilted camera's
view (perspective and orthographic): every pixel within 0.01 of Cycles'. Checks against Cycles at the same
settings: the image mean within 2 %, and every 8 x 8 block mean within 3 times Cycles
against itself at another seed (plus 1 % of the block).

Without programs (`-- --no-programs`: every linked input is its socket's own value,
with a warning, as before) the checks fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_shader_programs.py [-- --no-programs]
"""
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata.export.material as M  # noqa: E402

if "--no-programs" in U.args():
    M.MaterialTable._graph_material = lambda self, material: None

RES = 48
SAMPLES = 256


def math_node(nodes, links, op, a, b=None, value=None):
    n = nodes.new("ShaderNodeMath")
    n.operation = op
    links.new(a, n.inputs[0])
    if b is not None:
        links.new(b, n.inputs[1])
    if value is not None:
        n.inputs[1].default_value = value
    return n.outputs[0]


def striped_floor(nodes, links):
    coords = nodes.new("ShaderNodeTexCoord").outputs["Object"]
    sep = nodes.new("ShaderNodeSeparateXYZ")
    links.new(coords, sep.inputs[0])
    comb = nodes.new("ShaderNodeCombineXYZ")
    for k, axis in enumerate((0, 1, 0)):
        wave = math_node(nodes, links, "SINE", math_node(nodes, links, "MULTIPLY", sep.outputs[axis], value=4.0 + k))
        level = nodes.new("ShaderNodeMath")
        level.operation = "MULTIPLY_ADD"
        links.new(wave, level.inputs[0])
        level.inputs[1].default_value = 0.35
        level.inputs[2].default_value = 0.45
        links.new(level.outputs[0], comb.inputs[k])
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    links.new(comb.outputs[0], diffuse.inputs["Color"])
    return diffuse


def rim_sphere(nodes, links):
    normal = nodes.new("ShaderNodeTexCoord").outputs["Normal"]
    sep = nodes.new("ShaderNodeSeparateXYZ")
    links.new(normal, sep.inputs[0])
    fac = math_node(nodes, links, "POWER", math_node(nodes, links, "ABSOLUTE", sep.outputs[2]), value=2.0)
    mix = nodes.new("ShaderNodeMixShader")
    links.new(fac, mix.inputs["Fac"])
    glossy = nodes.new("ShaderNodeBsdfGlossy")
    glossy.inputs["Roughness"].default_value = 0.25
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (0.8, 0.2, 0.1, 1.0)
    links.new(glossy.outputs[0], mix.inputs[1])
    links.new(diffuse.outputs[0], mix.inputs[2])
    return mix


def glowing_card(nodes, links):
    uv = nodes.new("ShaderNodeTexCoord").outputs["UV"]
    sep = nodes.new("ShaderNodeSeparateXYZ")
    links.new(uv, sep.inputs[0])
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (1.0, 0.8, 0.4, 1.0)
    links.new(math_node(nodes, links, "MULTIPLY", sep.outputs[0], value=6.0), emission.inputs["Strength"])
    return emission


def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.05, 0.05, 0.06))
    U.add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", U.node_material("Stripes", striped_floor), size=8.0)
    U.add_mesh(bpy.ops.mesh.primitive_uv_sphere_add, "Sphere", U.node_material("Rim", rim_sphere),
               radius=0.8, location=(-0.6, 0.2, 0.8))
    bpy.ops.object.shade_smooth()
    U.add_mesh(bpy.ops.mesh.primitive_plane_add, "Card", U.node_material("Glow", glowing_card), size=1.0,
               location=(1.2, -0.6, 0.6), rotation=(math.radians(60), 0.0, math.radians(-30)))
    bpy.ops.object.light_add(type='AREA', location=(0.3, 0.2, 3.0))
    bpy.context.object.data.energy = 250.0
    U.camera_above(scene, 6.0, lens=24.0)
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RES, RES), threads=2)
    return scene


def window_scene(projection):
    """A plane filling a shifted, tilted camera's view, emitting its Window coordinates."""
    scene = U.empty_scene()
    U.world(scene, (0.0, 0.0, 0.0))

    def build(nodes, links):
        emission = nodes.new("ShaderNodeEmission")
        links.new(nodes.new("ShaderNodeTexCoord").outputs["Window"], emission.inputs["Color"])
        return emission
    U.add_mesh(bpy.ops.mesh.primitive_plane_add, "Screen", U.node_material("Window", build), size=20.0)
    cam = U.camera_above(scene, 6.0, lens=30.0)
    cam.rotation_euler = (0.3, 0.0, 0.4)
    cam.data.shift_x = 0.1
    cam.data.type = projection
    U.matched_settings.apply(scene, samples=16, seed=0, resolution=(64, 40), threads=2)
    return scene


def check_window(checks):
    """Texture Coordinate's Window, Cycles' normalised frame coordinates, per pixel."""
    for projection in ("PERSP", "ORTHO"):
        scene = window_scene(projection)
        cycles, strata = U.render_against_cycles(scene, 'STRATA')
        worst = float(np.abs(cycles[..., :3] - strata[..., :3]).max())
        checks.check(worst < 0.01, f"Window coordinates ({projection}): largest pixel difference {worst:.4f}")


def main():
    checks = U.Checks()
    check_window(checks)
    scene = build_scene()
    cycles, strata, cycles_other = U.render_with_cycles_noise(scene)
    ratio = strata[..., :3].mean() / cycles[..., :3].mean()
    checks.check(abs(ratio - 1) < 0.02, f"image mean Strata / Cycles {ratio:.4f}")
    U.compare_within_cycles_noise(checks, strata[..., :3], cycles[..., :3], cycles_other[..., :3])
    checks.finish("{count} shading program check(s) failed: ")
    U.log("shading programs: all checks passed")


if __name__ == "__main__":
    main()
