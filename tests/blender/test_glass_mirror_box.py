"""A glass and a mirror sphere in a Cornell box render as Cycles renders them with
Blender's default settings (Filter Glossy 1).

The box: diffuse walls (white, red, green), a 1 m square area lamp just under the
ceiling, a smooth Glass BSDF sphere (GGX, roughness 0, IOR 1.5) and a mirror sphere
(Glossy BSDF, GGX, roughness 0), 32 x 16 smooth UV spheres; Blender's default bounce
limits (12 / 4 / 4 / 12). With Filter Glossy Cycles blurs both spheres after a
diffuse bounce, so the caustics on the walls (diffuse -> glass / mirror -> lamp) are
dimmer than the sharp ones, and so is what the spheres show of the walls after a
bounce there. Without it Strata's indirect light was brighter than Cycles' by the
light of the sharp caustics.

Both engines render 64 x 64 pixels, SAMPLES samples, matched settings with Filter
Glossy back at its default 1 (scene.strata.blur_glossy, scene.cycles.blur_glossy);
Cycles twice (seeds 0 and 1). Compared: the means of DiffInd x DiffCol, GlossInd x
GlossCol, TransInd x TransCol (the light after a first bounce of each kind, as
Cycles' compositor adds it) and of the image. Checks: each within 1.5 % + 3 x the
Cycles-vs-Cycles difference. Measured at 256 samples: Strata / Cycles 1.0013, 1.0025,
0.9942, image 1.0000; Cycles against itself 1.0019, 1.0096, 1.0036, 1.0008; without
Filter Glossy 1.2740, 1.1436, 1.0730, image 1.0775.

    blender -b --factory-startup --addons strata --python-exit-code 1 \\
        --python test_glass_mirror_box.py
"""
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
from scene_parts import aimed_camera  # noqa: E402

SAMPLES = 256
RESOLUTION = 64
BLENDER_DEFAULT_FILTER_GLOSSY = 1.0
TOLERANCE = 0.015
LIGHT = (("DiffInd", "DiffCol"), ("GlossInd", "GlossCol"), ("TransInd", "TransCol"))

U.require_strata()


def sphere(name, location, material):
    U.uv_sphere(name, location, material, radius=0.8, u_segments=32, v_segments=16)


def wall(name, location, rotation, material, half=2.0):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([(-half, -half, 0), (half, -half, 0), (half, half, 0), (-half, half, 0)], [], [(0, 1, 2, 3)])
    mesh.materials.append(material)
    ob = bpy.data.objects.new(name, mesh)
    ob.location = location
    ob.rotation_euler = rotation
    bpy.context.scene.collection.objects.link(ob)


def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.0, 0.0, 0.0))
    white = U.diffuse_material("White", (0.73, 0.71, 0.68))
    wall("Floor", (0, 0, 0), (0, 0, 0), white)
    wall("Ceiling", (0, 0, 4), (math.pi, 0, 0), white)
    wall("Back", (0, 2, 2), (math.pi / 2, 0, 0), white)
    wall("Left", (-2, 0, 2), (0, math.pi / 2, 0), U.diffuse_material("Red", (0.63, 0.065, 0.05)))
    wall("Right", (2, 0, 2), (0, -math.pi / 2, 0), U.diffuse_material("Green", (0.14, 0.45, 0.09)))
    lamp = bpy.data.lights.new("Lamp", 'AREA')
    lamp.size = 1.0
    lamp.energy = 300.0
    lamp_ob = bpy.data.objects.new("Lamp", lamp)
    lamp_ob.location = (0, 0, 3.99)
    scene.collection.objects.link(lamp_ob)
    sphere("Glass", (-0.9, 0.2, 0.8),
           U.bsdf_material("Glass", "ShaderNodeBsdfGlass", Roughness=0.0, IOR=1.5))
    sphere("Mirror", (0.9, 0.8, 0.8),
           U.bsdf_material("Mirror", "ShaderNodeBsdfGlossy", Roughness=0.0, Color=(1.0, 1.0, 1.0, 1.0)))
    # Looking slightly down: the lamp itself is out of view.
    aimed_camera(scene, (0, -7.0, 2.0), (0, 0, 1.2), 50)
    return scene


def render(scene, engine, seed):
    U.matched_settings.apply(scene, samples=SAMPLES, seed=seed, resolution=(RESOLUTION, RESOLUTION), threads=2,
                             bounces=U.matched_settings.DEFAULT_BOUNCES)
    U.set_filter_glossy(scene, BLENDER_DEFAULT_FILTER_GLOSSY)
    scene.render.use_compositing = False
    layer = bpy.context.view_layer
    for name in ("diffuse", "glossy", "transmission"):
        for kind in ("indirect", "color"):
            setattr(layer, f"use_pass_{name}_{kind}", True)
    passes, seconds, _ = U.render_multilayer(scene, engine)
    U.log(f"{engine} seed {seed}: {seconds:.2f} s")
    means = {light: float((U.rgb(passes[light]) * U.rgb(passes[colour])).mean()) for light, colour in LIGHT}
    means["image"] = float(U.rgb(passes["Combined"]).mean())
    return means


def main():
    scene = build_scene()
    cycles = render(scene, 'CYCLES', 0)
    cycles_1 = render(scene, 'CYCLES', 1)
    strata = render(scene, 'STRATA', 0)
    checks = U.Checks()
    for key in cycles:
        ratio = strata[key] / cycles[key]
        noise = cycles_1[key] / cycles[key]
        U.log(f"{key}: Strata {strata[key]:.5f}, Cycles {cycles[key]:.5f}: ratio {ratio:.4f} "
              f"(Cycles against itself {noise:.4f})")
        if abs(ratio - 1) > TOLERANCE + 3 * abs(noise - 1):
            checks.fail(f"{key} Strata / Cycles {ratio:.4f} (Cycles against itself {noise:.4f})")
    checks.finish()
    U.log("OK")


if __name__ == "__main__":  # bench/converged_agreement.py imports the scene
    main()
