"""Rough glass renders as Cycles 3.4 builds it (issue 5): Multiscatter GGX glass as
Cycles' dielectric random walk, the Principled BSDF's GGX glass as two closures.

A smooth UV sphere (64 x 32, radius 0.4) fills most of a 64 x 64 frame, standing on
a grey floor (2 m square) before a red square (0.8 m, 0.5 m behind it) under a sky
(0.6, 0.7, 0.9) x 0.5 and a 1 m square area lamp (300 W) behind and above it, so
that the sphere shows the floor, the square and the sky through itself and the
lamp's light refracted and reflected. Its
material is one of CASES:
  - Glass BSDF, Multiscatter GGX, roughness 0.6, IOR 1.45, colour (0.9, 0.8, 0.7);
  - Principled BSDF, Multiscatter GGX (Blender's default), transmission 1,
    roughness 0.6, IOR 1.45, base colour (0.8, 0.9, 1.0);
  - Principled BSDF, GGX, transmission 1, roughness 0.3, Transmission Roughness 0.5,
    IOR 1.45 (Cycles: a reflection closure of roughness 0.3 and weight Fresnel(N.I),
    a refraction closure of roughness 1 - (1 - 0.3)(1 - 0.5) and weight 1 - that).
Strata and Cycles render each at SAMPLES (matched settings, seed 0, about 35 s in
all on 2 cores); the image is cut into 4 x 4 blocks of 16 x 16 pixels and each
block's mean (all channels) must be within the case's tolerance of Cycles'.

So that the check can fail, each case names a WRONG variant rendered with Cycles
(single-scattering GGX glass for the walks; for the Principled GGX glass the Glass
BSDF's GGX of the refraction's roughness, i.e. its reflection as rough as its
refraction): some block of it must differ from the case's Cycles image by more
than MIN_WRONG_DEVIATION (walks) or MIN_WRONG_DEVIATION_GGX.

Measured (seed 0): largest block deviation Strata / Cycles 3.6 % (Glass BSDF) and
4.1 % (Principled); Cycles against itself (`-- CYCLES`) 2.8 / 5.1 %. Hence the
tolerance of 10 % (BLOCK_TOLERANCE).

Last, the lamp's light alone at the camera vertex (sky black, every bounce limit 0,
HIGHLIGHT_SAMPLES): the Glass BSDF sphere's upper half (a disc of 0.34 of the frame)
shows the lamp's highlight through next-event estimation only; its sum must be within
HIGHLIGHT_TOLERANCE (3 %) of Cycles'. Measured 0.9955 (Cycles against itself 0.9963).
Shown to fail: shadow rays to light on the far side of the glass surface starting on
the lifted smooth surface of the shadow-terminator offset (they could pass outside
the closed sphere instead of crossing it) gave 1.333, and block deviations of 5.4 /
5.9 % above. The walk is Cycles' (lobes_test.cpp, its eval
integrals against Cycles' mf_eval_glass) and draws its random numbers as Cycles'
does: one LCG stream per path vertex, seeded 16 apart from vertex to vertex
(bsdf/microfacet_walk.h, WalkRandom), which correlates the walks along a path.
Shown to fail: walks seeded from their own inputs instead (independent along the
path) give 16.5 % and 20.0 % (main before this seeding, with PCG numbers: 12.8 and
16.4 %, Strata brighter where the floor is seen through the sphere); single-
scattering GGX glass in Strata's place (what main rendered before the walk) 35.0 %
and 50.4 %.
Principled GGX glass: largest block 3.6 % (Cycles against itself 3.6 %), hence
BLOCK_TOLERANCE_GGX 6 %. Shown to fail: Strata's one microfacet dielectric of the
combined roughness with the facets' Fresnel (before the split) 62.9 % (its highlight
block 0.371); the split with its refraction evaluated only through facets facing
both directions (physically right, but not Cycles 3.4's eval_transmit) 31.6 % (the
blocks that see the lamp through the sphere 0.68-0.71); Transmission Roughness
ignored 27.9 % (measured with the lamp off).

    blender -b --factory-startup --addons strata --python-exit-code 1 \\
        --python test_rough_glass.py [-- CYCLES]

(CYCLES: Cycles against itself, a second seed.) Measured figures: docs/accuracy.md.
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
SAMPLES = 256
BLOCK_TOLERANCE = 0.1
MIN_WRONG_DEVIATION = 0.25
BLOCK_TOLERANCE_GGX = 0.06
MIN_WRONG_DEVIATION_GGX = 0.3
HIGHLIGHT_SAMPLES = 1024
HIGHLIGHT_TOLERANCE = 0.03

# name: (material, wrong variant); a material is (node, distribution, inputs).
GLASS = {"Color": (0.9, 0.8, 0.7, 1), "Roughness": 0.6, "IOR": 1.45}
PRINCIPLED_MULTI = {"Base Color": (0.8, 0.9, 1.0, 1), "Transmission": 1.0, "Roughness": 0.6, "IOR": 1.45}
PRINCIPLED_GGX = {"Base Color": (1, 1, 1, 1), "Transmission": 1.0, "Roughness": 0.3,
                  "Transmission Roughness": 0.5, "IOR": 1.45}
CASES = {
    "glass bsdf multiscatter": (('GLASS', 'MULTI_GGX', GLASS), ('GLASS', 'GGX', GLASS)),
    "principled multiscatter": (('PRINCIPLED', 'MULTI_GGX', PRINCIPLED_MULTI),
                                ('PRINCIPLED', 'GGX', dict(PRINCIPLED_MULTI, **{"Transmission Roughness": 0.0}))),
    "principled ggx": (('PRINCIPLED', 'GGX', PRINCIPLED_GGX),
                       ('GLASS', 'GGX', {"Color": (1, 1, 1, 1), "Roughness": 1 - 0.7 * 0.5, "IOR": 1.45})),
}



def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.6, 0.7, 0.9), 0.5)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.4, segments=64, ring_count=32, location=(0, 0, 0.4))
    sphere = bpy.context.object
    sphere.name = "Sphere"
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(0, 0, 0))
    bpy.context.object.data.materials.append(U.diffuse_material("Floor", (0.5, 0.5, 0.5)))
    bpy.ops.mesh.primitive_plane_add(size=0.8, location=(0, 0.9, 0.4), rotation=(1.5708, 0, 0))
    bpy.context.object.data.materials.append(U.diffuse_material("Backdrop", (0.8, 0.2, 0.1)))
    aimed_area_lamp(scene, (0.8, 2.0, 2.0), (0, 0, 0.4), size=1.0, energy=300.0)
    aimed_camera(scene, (0.0, -3.0, 0.9), (0, 0, 0.4), lens=100.0)
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RESOLUTION, RESOLUTION), threads=2)
    return scene, sphere


def set_material(sphere, material):
    node_kind, distribution, inputs = material
    mat = bpy.data.materials.new(node_kind)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    if node_kind == 'PRINCIPLED':
        bsdf = nodes["Principled BSDF"]
    else:
        nodes.remove(nodes["Principled BSDF"])
        bsdf = nodes.new("ShaderNodeBsdfGlass")
        links.new(bsdf.outputs[0], nodes["Material Output"].inputs["Surface"])
    bsdf.distribution = distribution
    for name, value in inputs.items():
        bsdf.inputs[name].default_value = value
    sphere.data.materials.clear()
    sphere.data.materials.append(mat)


def blocks(pixels):
    return U.block_mean(U.rgb(pixels).mean(axis=2), RESOLUTION // BLOCKS)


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
    U.log(f"{name}: largest block deviation {engine}/Cycles {deviation:.4f}; "
          f"the wrong variant's {wrong_deviation:.3f}; block ratios\n{ratios[::-1].round(3)}\n"
          f"wrong variant's\n{wrong_ratios[::-1].round(3)}")
    walk = case[1] == 'MULTI_GGX'
    tolerance = BLOCK_TOLERANCE if walk else BLOCK_TOLERANCE_GGX
    U.check(wrong_deviation > (MIN_WRONG_DEVIATION if walk else MIN_WRONG_DEVIATION_GGX),
            f"{name}: the scene cannot tell the wrong variant apart ({wrong_deviation:.3f})")
    if deviation > tolerance:
        checks.fail(f"{name}: {deviation:.4f}")

# The lamp's light alone at the camera vertex (sky black, every bounce limit 0): the
# sphere shows the lamp's highlight through next-event estimation only, and the
# shadow rays of light on the far side of the glass surface must cross the sphere.
set_material(sphere, CASES["glass bsdf multiscatter"][0])
U.world(scene, (0.6, 0.7, 0.9), 0.0)
U.matched_settings.apply(scene, samples=HIGHLIGHT_SAMPLES, bounces=dict(max_bounces=0, diffuse_bounces=0,
                                                                      glossy_bounces=0, transmission_bounces=0))
scene.cycles.seed = 0
cycles, test = U.render_against_cycles(scene, engine)
ys, xs = np.mgrid[0:RESOLUTION, 0:RESOLUTION] + 0.5
upper_sphere = (np.hypot(ys - RESOLUTION / 2, xs - RESOLUTION / 2) < 0.34 * RESOLUTION) & (ys > RESOLUTION / 2)
ratio = U.rgb(test)[upper_sphere].sum() / U.rgb(cycles)[upper_sphere].sum()
U.log(f"the lamp's highlight alone (bounces 0, sky black), upper half of the sphere: {engine}/Cycles {ratio:.4f}")
if abs(ratio - 1) > HIGHLIGHT_TOLERANCE:
    checks.fail(f"the lamp's highlight alone: {ratio:.4f}")
checks.finish("outside their tolerance of Cycles': ", "; ")
U.log("passed")
