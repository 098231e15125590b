"""Hard case: an extreme normal map in a white furnace (blend_scenes/hard/
normalmap_furnace.py): a diffuse plane of albedo 1 with a procedural map of cones
tilting the normal up to 80 degrees, under a uniform white world of radiance 1.

Measured over the image (the plane fills it): the mean and the fraction of pixels
below 0.5, for the 80-degree map and, as a control, a 0-degree (flat) map that must
render 1, with Strata and with Cycles 3.4 (same settings, matched_settings.py).
Checks: flat map mean within 1 % of 1 (both engines); 80-degree map: no pixel below
0.5 (no black region), every pixel finite, and Strata's mean within 2 % of Cycles'
(a Lambertian lobe on a tilted normal cannot receive the sky below the horizon, and
Cycles' bump shadowing term darkens it further, so neither reaches 1). Measured (96 x
96, 64 spp): Strata mean 0.7638, Cycles 0.7639; below 0.5: 0 % (minimum 0.663);
flat 0.9999. With scene.strata.normal_map_mode = 'MICROFACET' (Schussler et al.
2017, bsdf/microfacet_normal_map.h) the 80-degree map must render a mean >= 0.97
with no pixel below 0.9 (512 spp: mean 1.0000, minimum 0.932; 256 spp: 1.0001,
0.905-0.909 as the random numbers go; without the multiple-scattering term 0.480 /
0.137), strength 0 the same image as no map
(largest difference 0), and under a 60-degree-wide sun (next-event estimation and
MIS at work) the same image as the plane without the map, as the model says for a
white Lambertian: mean within 1 %, 4 x 4 blocks within 5 % (ratio 1.0000, blocks
0.98 %; NEE's MIS weight with a wrong bsdf pdf, x3: 0.942, 7.6 %).

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hard_normalmap_furnace.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from normalmap_furnace import build_normalmap_furnace  # noqa: E402

FLAT_TOLERANCE = 0.01
CYCLES_TOLERANCE = 0.02
DARK = 0.5
MICROFACET_MEAN = 0.97
MICROFACET_MIN = 0.9
LIT_TOLERANCE = 0.01
LIT_BLOCK_TOLERANCE = 0.05
MICROFACET_SAMPLES = 512  # the minimum over 9216 pixels is a 4-sigma noise excursion: 0.81 at 64 spp, 0.905 at 256

U.require_strata()


def prepare(tilt, mode='CYCLES', strength=1.0, mapped=True, samples=64):
    scene = bpy.context.scene
    build_normalmap_furnace(scene, os.path.dirname(U.tmp_path("x")), tilt)
    U.matched_settings.apply(scene, samples=samples, seed=0, resolution=(96, 96), threads=2)
    scene.strata.normal_map_mode = mode
    tree = bpy.data.materials["WhiteBumps"].node_tree
    normal_map = next(n for n in tree.nodes if n.type == 'NORMAL_MAP')
    normal_map.inputs["Strength"].default_value = strength
    if not mapped:
        for link in list(normal_map.outputs["Normal"].links):
            tree.links.remove(link)
    return scene


def luminance(image):
    return U.rgb(image) @ np.array([0.2126, 0.7152, 0.0722])


def measure(engine, tilt, mode='CYCLES', samples=64):
    scene = prepare(tilt, mode, samples=samples)
    image, seconds = U.render(scene, engine)
    U.check_finite(image, f"{engine}, {tilt}-degree map")
    lum = luminance(image)
    mean, dark, low = float(lum.mean()), float(np.mean(lum < DARK)), float(lum.min())
    label = engine if engine == "CYCLES" else f"{engine} {mode}"
    U.log(f"{label}, {tilt}-degree cones: mean {mean:.4f}, below {DARK} {dark:.4%}, "
          f"min {low:.3f}, {seconds:.2f} s")
    return mean, dark, low


checks = U.Checks()
for engine in ("STRATA", "CYCLES"):
    flat_mean, _, _ = measure(engine, 0)
    if abs(flat_mean - 1) > FLAT_TOLERANCE:
        checks.fail(f"{engine}, flat map: mean {flat_mean:.4f} not within {FLAT_TOLERANCE:.0%} of 1")
mean, dark, _ = measure("STRATA", 80)
cycles_mean, _, _ = measure("CYCLES", 80)
if dark > 0:
    checks.fail(f"80-degree map: {dark:.4%} of the pixels below {DARK}")
if abs(mean / cycles_mean - 1) > CYCLES_TOLERANCE:
    checks.fail(f"80-degree map: mean {mean:.4f} against Cycles' {cycles_mean:.4f} "
                f"(more than {CYCLES_TOLERANCE:.0%} apart)")

# Microfacet normal mapping (scene.strata.normal_map_mode = 'MICROFACET') conserves
# energy: close to 1 everywhere.
mf_mean, _, mf_low = measure("STRATA", 80, 'MICROFACET', MICROFACET_SAMPLES)
if mf_mean < MICROFACET_MEAN:
    checks.fail(f"microfacet, 80-degree map: mean {mf_mean:.4f} below {MICROFACET_MEAN}")
if mf_low < MICROFACET_MIN:
    checks.fail(f"microfacet, 80-degree map: a pixel at {mf_low:.3f}, below {MICROFACET_MIN}")
# At strength 0 the microsurface is the plain surface: the same image as without the map.
zero, _ = U.render(prepare(80, 'MICROFACET', strength=0.0), "STRATA")
plain, _ = U.render(prepare(80, 'MICROFACET', mapped=False), "STRATA")
difference = float(np.abs(U.rgb(zero) - U.rgb(plain)).max())
U.log(f"microfacet, strength 0 against no map: largest difference {difference:.2e}")
if difference > 1e-6:
    checks.fail(f"microfacet, strength 0: differs from the render without the map by {difference:.2e}")
# Under a sun the white Lambertian microsurface is a white Lambertian around the
# unmapped normal (bsdf/microfacet_normal_map.h): the same image as the flat plane,
# through next-event estimation and MIS as well as BSDF sampling.
def add_sun(scene):
    import math
    sun_data = bpy.data.lights.new("Sun", 'SUN')
    sun_data.energy = 3.0
    sun_data.angle = math.radians(60.0)  # wide: NEE and BSDF sampling both matter, MIS weights too
    sun = bpy.data.objects.new("Sun", sun_data)
    sun.rotation_euler = (math.radians(50.0), 0.0, math.radians(30.0))
    scene.collection.objects.link(sun)
    return scene


lit, _ = U.render(add_sun(prepare(80, 'MICROFACET', samples=MICROFACET_SAMPLES)), "STRATA")
lit_plain, _ = U.render(add_sun(prepare(80, 'MICROFACET', mapped=False, samples=MICROFACET_SAMPLES)), "STRATA")
lit_ratio = float(luminance(lit).mean() / luminance(lit_plain).mean())
block_error = float(np.abs(U.block_mean(luminance(lit), 4) / U.block_mean(luminance(lit_plain), 4) - 1).max())
U.log(f"microfacet, 80-degree map under a sun: mean {luminance(lit).mean():.4f} against the plain plane's "
      f"{luminance(lit_plain).mean():.4f} (ratio {lit_ratio:.4f}), largest 4 x 4-block deviation {block_error:.2%}")
if abs(lit_ratio - 1) > LIT_TOLERANCE or block_error > LIT_BLOCK_TOLERANCE:
    checks.fail(f"microfacet under a sun: ratio {lit_ratio:.4f}, block deviation {block_error:.2%} "
                f"(tolerances {LIT_TOLERANCE:.0%}, {LIT_BLOCK_TOLERANCE:.0%})")
checks.finish()
U.log("passed")
