"""Hard case: an extreme normal map in a white furnace (blend_scenes/hard/
normalmap_furnace.py): a diffuse plane of albedo 1 with a procedural map of cones
tilting the normal up to 80 degrees, under a uniform white world of radiance 1.

Measured over the image (the plane fills it): the mean and the fraction of pixels
below 0.5, for the 80-degree map and, as a control, a 0-degree (flat) map that must
render 1, with Strata and with Cycles 3.4 (same settings, matched_settings.py).
Checks: flat map mean within 1 % of 1 (both engines); 80-degree map: no pixel below
0.5 (no black region), every pixel finite, and Strata's mean within 2 % of Cycles'
(a Lambertian lobe on a tilted normal cannot receive the sky below the horizon, and
Cycles' bump shadowing term darkens it further, so neither reaches 1; energy-
conserving microfacet normal mapping, Schussler et al. 2017, would). Measured (96 x
96, 64 spp): Strata mean 0.7638, Cycles 0.7639; below 0.5: 0 % (minimum 0.663);
flat 0.9999.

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

U.require_strata()


def measure(engine, tilt):
    scene = bpy.context.scene
    build_normalmap_furnace(scene, os.path.dirname(U.tmp_path("x")), tilt)
    U.matched_settings.apply(scene, samples=64, seed=0, resolution=(96, 96), threads=2)
    image, seconds = U.render(scene, engine)
    U.check_finite(image, f"{engine}, {tilt}-degree map")
    lum = U.rgb(image) @ np.array([0.2126, 0.7152, 0.0722])
    mean, dark, low = float(lum.mean()), float(np.mean(lum < DARK)), float(lum.min())
    U.log(f"{engine}, {tilt}-degree cones: mean {mean:.4f}, below {DARK} {dark:.4%}, "
          f"min {low:.3f}, {seconds:.2f} s")
    return mean, dark


failures = []
for engine in ("STRATA", "CYCLES"):
    flat_mean, _ = measure(engine, 0)
    if abs(flat_mean - 1) > FLAT_TOLERANCE:
        failures.append(f"{engine}, flat map: mean {flat_mean:.4f} not within {FLAT_TOLERANCE:.0%} of 1")
mean, dark = measure("STRATA", 80)
cycles_mean, _ = measure("CYCLES", 80)
if dark > 0:
    failures.append(f"80-degree map: {dark:.4%} of the pixels below {DARK}")
if abs(mean / cycles_mean - 1) > CYCLES_TOLERANCE:
    failures.append(f"80-degree map: mean {mean:.4f} against Cycles' {cycles_mean:.4f} "
                    f"(more than {CYCLES_TOLERANCE:.0%} apart)")
U.check(not failures, "; ".join(failures))
U.log("passed")
