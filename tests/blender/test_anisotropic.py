"""Anisotropic reflection follows Cycles' tangents and rotation (issue 5).

A smooth UV sphere (96 x 48, radius 0.4) fills most of a 64 x 64 frame under a sky
(0.6, 0.7, 0.9) x 0.3 and a 1 m square area lamp (300 W) up and to the left; its
material is one of CASES: a metallic Principled BSDF (roughness 0.3, Anisotropic
0.9) with its Tangent unlinked (Cycles' radial tangent around the object's Z axis
from the generated coordinates) at Anisotropic Rotation 0 and 0.25, and an
Anisotropic BSDF (GGX, roughness 0.3, Anisotropy 0.8, Rotation 0.1) fed by a Tangent
node (radial around X). Strata and Cycles render each at 512 samples (matched
settings, seed 0; about 20 s in all); the image is cut into 4 x 4 blocks of 16 x 16
pixels and each block's mean (R) must be within BLOCK_TOLERANCE (2 %) of Cycles'.

So that the check can fail when the rotation or the tangent is ignored, each case
names a WRONG variant (no anisotropy; rotation 0 instead of 0.25; Z instead of X),
rendered with Cycles: some block of it must differ from the case's Cycles image by
more than MIN_WRONG_DEVIATION.

Measured (seed 0): largest block deviation Strata / Cycles 0.19 % (Principled,
rotation 0), 0.60 % (rotation 0.25), 0.45 % (Anisotropic BSDF, tangent X); Cycles
against itself (seed 1: `-- CYCLES`) 0.61 / 0.49 / 0.95 %. The wrong variants'
most changed blocks are off by 52 %, 331 % and 341 %. Shown to fail: the rotation
not applied (bsdf.cpp add_reflection) gives 330 % and 87 % on the rotated cases;
the tangent ignored (the shading frame's own x axis, path_tracer.cpp) 23 / 39 / 122 %.

    blender -b --factory-startup --addons strata --python-exit-code 1 \\
        --python test_anisotropic.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
from scene_parts import aimed_area_lamp, aimed_camera  # noqa: E402

RESOLUTION = 64
BLOCKS = 4
SAMPLES = 512
BLOCK_TOLERANCE = 0.02
MIN_WRONG_DEVIATION = 0.3

# name: (node, inputs, tangent axis or None (unlinked)), and its wrong variant.
CASES = {
    "principled rotation 0": (('PRINCIPLED', 0.0, None), ('PRINCIPLED_ISO', 0.0, None)),
    "principled rotation 0.25": (('PRINCIPLED', 0.25, None), ('PRINCIPLED', 0.0, None)),
    "anisotropic bsdf tangent X": (('ANISOTROPIC', 0.1, 'X'), ('ANISOTROPIC', 0.1, 'Z')),
}


def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.6, 0.7, 0.9), 0.3)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.4, segments=96, ring_count=48, location=(0, 0, 0.4))
    sphere = bpy.context.object
    sphere.name = "Sphere"
    bpy.ops.object.shade_smooth()
    aimed_area_lamp(scene, (-1.0, -3.0, 3.0), (0, 0, 0.4), size=1.0, energy=300.0)
    aimed_camera(scene, (0.0, -3.0, 0.7), (0, 0, 0.4), lens=100.0)
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RESOLUTION, RESOLUTION), threads=2)
    return scene, sphere


def set_material(sphere, variant):
    node_kind, rotation, axis = variant
    mat = bpy.data.materials.new("Anisotropic")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    if node_kind.startswith('PRINCIPLED'):
        bsdf = nodes["Principled BSDF"]
        bsdf.distribution = 'GGX'
        bsdf.inputs["Base Color"].default_value = (0.9, 0.9, 0.9, 1)
        bsdf.inputs["Metallic"].default_value = 1.0
        bsdf.inputs["Roughness"].default_value = 0.3
        bsdf.inputs["Anisotropic"].default_value = 0.0 if node_kind == 'PRINCIPLED_ISO' else 0.9
        bsdf.inputs["Anisotropic Rotation"].default_value = rotation
    else:
        nodes.remove(nodes["Principled BSDF"])
        bsdf = nodes.new("ShaderNodeBsdfAnisotropic")
        bsdf.distribution = 'GGX'
        bsdf.inputs["Roughness"].default_value = 0.3
        bsdf.inputs["Anisotropy"].default_value = 0.8
        bsdf.inputs["Rotation"].default_value = rotation
        links.new(bsdf.outputs[0], nodes["Material Output"].inputs["Surface"])
    if axis is not None:
        tangent = nodes.new("ShaderNodeTangent")
        tangent.direction_type = 'RADIAL'
        tangent.axis = axis
        links.new(tangent.outputs["Tangent"], bsdf.inputs["Tangent"])
    sphere.data.materials.clear()
    sphere.data.materials.append(mat)


def blocks(pixels):
    return U.block_mean(U.rgb(pixels)[..., 0], RESOLUTION // BLOCKS)


U.require_strata()
engine = (U.args() or ["STRATA"])[0]
scene, sphere = build_scene()
U.log("settings: " + U.matched_settings.describe(scene))
checks = U.Checks()
for name, (case, wrong) in CASES.items():
    ratios, wrong_ratios = U.block_ratios_with_wrong_variant(
        scene, engine, blocks, lambda: set_material(sphere, case), lambda: set_material(sphere, wrong))
    deviation = np.abs(ratios - 1.0).max()
    wrong_deviation = np.abs(wrong_ratios - 1.0).max()
    U.log(f"{name}: largest block deviation {engine}/Cycles {deviation:.4f} (tolerance {BLOCK_TOLERANCE}); "
          f"the wrong variant's {wrong_deviation:.3f}; block ratios\n{ratios[::-1].round(3)}")
    U.check(wrong_deviation > MIN_WRONG_DEVIATION,
            f"{name}: the scene cannot tell the wrong variant apart ({wrong_deviation:.3f})")
    if deviation > BLOCK_TOLERANCE:
        checks.fail(f"{name}: {deviation:.4f}")
checks.finish(f"blocks outside {BLOCK_TOLERANCE:.0%} of Cycles': ", "; ")
U.log("passed")
