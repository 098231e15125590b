"""Analytic scenes converge to their closed-form values (pbrt-v4's furnace scenes).

1. pbrt-v4's furnace: the camera inside a diffuse sphere (radius 1, albedo 0.5) with
   a point light of intensity pi W/sr (4 pi^2 W in Blender) at its centre. With at
   most n diffuse bounces every pixel is 1 - 0.5^(n+1) (derivation in
   strata_test_utils.py), checked at n = 2 (0.875: tests light units and how
   bounces are counted, which must be as in Cycles) and n = 64 (1.0: unlimited).
2. White furnace: a convex albedo-1 diffuse sphere under a uniform world of radiance
   1: every pixel, sphere or background, is 1 (tests the world as a light, MIS with
   the world, and albedo-1 energy conservation).

Tolerances: the image mean within 1 % of the analytic value, and every 8 x 8 block
mean within 5 %. Cycles, with the same settings (check with `-- CYCLES`), gives means
within 0.2 % (the flat facets sit up to 2e-4 inside the unit sphere) and block
deviations below 1 %. One diffuse bounce fewer moves the first scene's value by
6 % (0.875 -> 0.75), half the light power by 50 %: both fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_furnace.py [-- ENGINE]
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

MEAN_TOLERANCE = 0.01
BLOCK_TOLERANCE = 0.05

engine = U.engine_arg()

checks = U.Checks()


def measure(name, scene, expected, samples, bounces):
    U.matched_settings.apply(scene, samples=samples, seed=0, resolution=(64, 64),
                             threads=2, filter_type='BOX', filter_width=1.0,
                             bounces=bounces)
    a, seconds = U.render(scene, engine)
    U.check_finite(a, name)
    mean = float(U.rgb(a).mean())
    blocks = U.block_mean(U.rgb(a), 8)
    worst = float(np.abs(blocks / expected - 1.0).max())
    U.log(f"{name}: mean {mean:.5f}, expected {expected:.5f} "
          f"(error {mean / expected - 1:+.3%}), worst 8x8 block {worst:.2%}, "
          f"{samples} spp, {seconds:.2f} s")
    if abs(mean / expected - 1.0) > MEAN_TOLERANCE:
        checks.fail(f"{name}: mean {mean:.5f} != {expected:.5f} within {MEAN_TOLERANCE:.0%}")
    if worst > BLOCK_TOLERANCE:
        checks.fail(f"{name}: an 8x8 block is off by {worst:.2%} (> {BLOCK_TOLERANCE:.0%})")


for n, samples in ((2, 64), (64, 128)):
    scene = U.build_furnace_point()
    measure(f"point-light furnace, {n} diffuse bounces", scene,
            U.furnace_point_expected(n), samples,
            dict(max_bounces=n, diffuse_bounces=n, glossy_bounces=n, transmission_bounces=n))

scene = U.build_white_furnace()
measure("white furnace", scene, 1.0, 64,
        dict(max_bounces=12, diffuse_bounces=4, glossy_bounces=4, transmission_bounces=12))

checks.finish()
U.log("passed")
