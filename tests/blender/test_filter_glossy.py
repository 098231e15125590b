"""Cycles' Filter Glossy: a sun through a low-poly mirror renders as Cycles renders it
with Blender's default settings.

The scene: a 10-segment, 6-ring smooth UV sphere with a mirror (Glossy BSDF, GGX,
roughness 0) beside a diffuse sphere of the same mesh (albedo 0.8), on a diffuse
ground (0.5), a sun of angle 2 degrees at 10 degrees elevation behind the camera, a
blue-grey world. Blender's Filter Glossy is 1 by default: after a diffuse bounce
Cycles renders the mirror as GGX of alpha >= 0.5 sqrt(1 - pdf), so the light a
diffuse surface gets from the sun through the mirror is a soft, dim glow. Without it
the same path is a sharp caustic of the 2-degree sun: single samples of ~2500 /
samples on the diffuse sphere, where Cycles' image is below 1.

Both engines render 96 x 96 pixels, SAMPLES samples, matched settings with Filter
Glossy back at its default 1 (Strata's scene.strata.blur_glossy, Cycles'
scene.cycles.blur_glossy); Cycles twice (seeds 0 and 1) for its own noise. Region:
the pixels whose camera ray passes within 0.85 radii of the diffuse sphere's centre,
shrunk by 2 pixels (strata_test_utils.sphere_regions).
Checks: on the diffuse sphere, Strata's brightest pixel at most 1.5 x the brightest
of either Cycles render, and its mean within 3 x the Cycles-vs-Cycles difference +
0.5 %; the image mean within 0.5 %. Measured at 256 samples: Cycles' brightest 0.995,
Strata's 0.995 (5.83 without Filter Glossy); sphere mean Strata / Cycles 1.0002 (1.0038
without), Cycles / Cycles 1.0001; image mean 1.0000 (1.0215 without).

    blender -b --factory-startup --addons strata --python-exit-code 1 \\
        --python test_filter_glossy.py
"""
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
from scene_parts import aimed_camera  # noqa: E402

SAMPLES = 256
RESOLUTION = 96
BLENDER_DEFAULT_FILTER_GLOSSY = 1.0
MAX_PEAK_RATIO = 1.5
IMAGE_MEAN_TOLERANCE = 0.005

U.require_strata()


def uv_sphere(name, location, material):
    return U.uv_sphere(name, location, material, radius=1.0, u_segments=10, v_segments=6)


def mirror_material():
    return U.bsdf_material("Mirror", "ShaderNodeBsdfGlossy", Color=(1.0, 1.0, 1.0, 1.0), Roughness=0.0)


def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.25, 0.3, 0.4))
    ground = bpy.data.meshes.new("Ground")
    ground.from_pydata([(-20, -20, 0), (20, -20, 0), (20, 20, 0), (-20, 20, 0)], [], [(0, 1, 2, 3)])
    ground.materials.append(U.diffuse_material("Ground", (0.5, 0.5, 0.5)))
    scene.collection.objects.link(bpy.data.objects.new("Ground", ground))
    uv_sphere("Mirror", (-1.1, 0.0, 1.0), mirror_material())
    diffuse = uv_sphere("Diffuse", (1.1, 0.0, 1.0), U.diffuse_material("White", (0.8, 0.8, 0.8)))
    diffuse["bench_region"] = "diffuse"
    sun = bpy.data.lights.new("Sun", 'SUN')
    sun.energy = 3.0
    sun.angle = math.radians(2.0)
    sun_ob = bpy.data.objects.new("Sun", sun)
    sun_ob.rotation_euler = (math.radians(80.0), 0.0, 0.0)  # 10 degrees up, behind the camera
    scene.collection.objects.link(sun_ob)
    aimed_camera(scene, (0.0, -5.5, 4.0), (0.0, 0.0, 0.7), 40)
    return scene


def render(scene, engine, seed):
    U.matched_settings.apply(scene, samples=SAMPLES, seed=seed, resolution=(RESOLUTION, RESOLUTION), threads=2)
    U.set_filter_glossy(scene, BLENDER_DEFAULT_FILTER_GLOSSY)
    image, seconds = U.render(scene, engine)
    U.log(f"{engine} seed {seed}: {seconds:.2f} s")
    return U.rgb(image).mean(axis=-1)


def main():
    scene = build_scene()
    cycles = render(scene, 'CYCLES', 0)
    cycles_1 = render(scene, 'CYCLES', 1)
    strata = render(scene, 'STRATA', 0)
    region = U.sphere_regions(scene, RESOLUTION, RESOLUTION)["diffuse"]
    U.check(region.sum() > 300, f"the diffuse sphere covers only {region.sum()} pixels")

    peak_cycles = max(cycles[region].max(), cycles_1[region].max())
    peak_strata = strata[region].max()
    mean_ratio = strata[region].mean() / cycles[region].mean()
    noise = abs(cycles_1[region].mean() / cycles[region].mean() - 1)
    image_ratio = strata.mean() / cycles.mean()
    U.log(f"diffuse sphere ({region.sum()} pixels): brightest Cycles {peak_cycles:.3f}, "
          f"Strata {peak_strata:.3f}; mean Strata / Cycles {mean_ratio:.4f}, Cycles seed 1 / seed 0 "
          f"{1 + noise:.4f}; image mean Strata / Cycles {image_ratio:.4f}")
    checks = U.Checks()
    if peak_strata > MAX_PEAK_RATIO * peak_cycles:
        checks.fail(f"a diffuse-sphere pixel of {peak_strata:.2f} where Cycles' brightest is "
                    f"{peak_cycles:.2f}: the mirror was not blurred after the diffuse bounce")
    if abs(mean_ratio - 1) > 3 * noise + 0.005:
        checks.fail(f"diffuse sphere mean ratio {mean_ratio:.4f} (Cycles against itself {1 + noise:.4f})")
    if abs(image_ratio - 1) > IMAGE_MEAN_TOLERANCE:
        checks.fail(f"image mean ratio {image_ratio:.4f}")
    checks.finish()
    U.log("OK")


if __name__ == "__main__":  # bench/converged_agreement.py imports the scene
    main()
