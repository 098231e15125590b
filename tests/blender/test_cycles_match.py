"""Strata and Cycles render the Cornell box alike (same test, same process).

Both engines get the file's scene with matched settings (blend_scenes/
matched_settings.py: 128 x 128, 512 samples, bounces 12/4/4/12, Blackman-Harris
1.5 px, 2 threads; Cycles without denoising, adaptive sampling, filter glossy,
clamping or light threshold). Two measures, with these tolerances:

- Mean brightness per channel within 3 %, over the whole image and over the pixels
  that do not see the lamp directly (the lamp is ~0.5 % of the pixels but half of the
  image's mean, so the whole-image mean alone would mostly test the lamp's radiance).
  Noise moves these means by < 0.1 % (two Cycles seeds: ratios 1.0002-1.0004).
  Checked by hand with Cycles against itself: half the lamp power gives a ratio of
  0.50; one diffuse bounce fewer (3 instead of 4) gives 0.965 / 0.972 / 0.985
  without the lamp, so it fails (just) on the red channel.
- relMSE = mean((s - c)^2 / (c^2 + 0.01)) on 4 x 4 pixel block means, below 5e-4.
  Blocks keep every bias but cut the noise: measured between two Cycles seeds at
  these settings, 1.06e-4; with diffuse bounces 3 instead of 4, 1.07e-3 (fails),
  with half the lamp power 0.167 (fails). Per-pixel relMSE (1.6e-3 between seeds)
  is printed, not asserted. A Strata twice as noisy as Cycles would still pass
  (about 1.6e-4).

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_cycles_match.py [-- ENGINE]

ENGINE (default STRATA) is the engine compared with Cycles; give CYCLES to check
the tolerances against Cycles' own noise (a second seed).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

MEAN_TOLERANCE = 0.03
BLOCK_RELMSE_TOLERANCE = 5e-4

engine = U.engine_arg()
scene = U.open_cornell()
U.matched_settings.apply(scene, samples=512, seed=0, resolution=(128, 128), threads=2)
U.log("settings: " + U.matched_settings.describe(scene))
cycles, test = U.render_against_cycles(scene, engine)

lamp = cycles[..., :3].max(axis=2) > 5.0   # the lamp seen directly (radiance ~90)
U.log(f"{int(lamp.sum())} lamp pixels")
checks = U.Checks()
for what, mask in (("whole image", np.ones_like(lamp)), ("without the lamp", ~lamp)):
    mc = U.rgb(cycles)[mask].mean(axis=0)
    mt = U.rgb(test)[mask].mean(axis=0)
    ratio = mt / mc
    U.log(f"mean RGB {what}: Cycles {mc.round(4)}, {engine} {mt.round(4)}, "
          f"ratio {ratio.round(4)}")
    if (np.abs(ratio - 1.0) > MEAN_TOLERANCE).any():
        checks.fail(f"mean brightness {what}: {engine}/Cycles = {ratio.round(4)} "
                    f"(tolerance {MEAN_TOLERANCE:.0%})")

block = U.rel_mse(U.block_mean(test, 4), U.block_mean(cycles, 4))
U.log(f"relMSE per pixel {U.rel_mse(test, cycles):.3e}, on 4x4 blocks {block:.3e} "
      f"(tolerance {BLOCK_RELMSE_TOLERANCE:.1e})")
if block > BLOCK_RELMSE_TOLERANCE:
    checks.fail(f"relMSE on 4x4 blocks {block:.3e} > {BLOCK_RELMSE_TOLERANCE:.1e}")
checks.finish()
U.log("passed")
