"""Hard case: the shadow terminator's Shading Offset (Cycles' per-object
`shadow_terminator_offset`, scene/shadow_terminator.cpp terminator_shading_factor)
against Cycles 3.4, on blend_scenes/hard/terminator.py's 12-segment smooth white
sphere under a grazing sun (radiance = cos of the angle to the sun, black world),
Geometry Offset at its default 0.1.

Each engine renders the sphere with Shading Offset 0 and with OFFSETS; pixels the
sphere covers fully (alpha >= 0.999) are binned by their expected radiance cos(theta)
(the interpolated normal where the camera ray meets the mesh, as test_hard_terminator
computes it). Per bin, the offset's effect is the ratio of the bin's mean with the
offset to its mean without; Cycles' shift_cos_in moves the terminator towards the
light (at offset 0.5 a normal 67.5 degrees from the sun is dark, at 1.0 one at 45).
Checks, per bin holding at least MIN_PIXELS pixels: Strata's ratio within RATIO_TOLERANCE
(absolute) of Cycles', and Strata's mean with the offset within MEAN_TOLERANCE of
Cycles' (relative, plus MEAN_FLOOR absolute); that the test can fail: with the factor
ignored Strata's ratio would be 1, which Cycles' differs from by more than
RATIO_TOLERANCE in at least MIN_CHANGED_BINS bins per offset.
Measured (160 x 160, 64 spp; bins of expected cos 0.02-0.8, 66-886 pixels each):
largest ratio difference 0.0009 (offset 0.5) and 0.0014 (offset 1.0), largest bin
mean difference 0.16 % and 0.42 %; Cycles' offset changes all 8 bins. With the factor
ignored in Strata (terminator_shading_factor returning 1) the test fails: Strata's
ratio is 1.000 in every bin against Cycles' 0.000-0.723 (offset 0.5), bin means up
to 137 % (0.5) and 258 % (1.0) from Cycles'.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hard_terminator_shading.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from terminator import build_terminator  # noqa: E402
from test_hard_terminator import SIZE, bin_means, expected_radiance  # noqa: E402

OFFSETS = (0.5, 1.0)
BINS = np.array([0.02, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
MIN_PIXELS = 40
RATIO_TOLERANCE = 0.02
MEAN_TOLERANCE = 0.02
MEAN_FLOOR = 0.005
MIN_CHANGED_BINS = 3

U.require_strata()


def binned_means(engine, shading_offset):
    scene = bpy.context.scene
    ob = build_terminator(scene, 12, geometry_offset=0.1, shading_offset=shading_offset)
    U.matched_settings.apply(scene, samples=64, seed=0, resolution=(SIZE, SIZE), threads=2)
    scene.render.film_transparent = True
    image, seconds = U.render(scene, engine)
    U.check_finite(image, f"{engine}, shading offset {shading_offset}")
    expected = expected_radiance(scene, ob)
    means, counts = bin_means(image, expected, BINS)
    U.log(f"{engine}, shading offset {shading_offset}: bin means "
          + " ".join(f"{m:.4f}" for m in means) + f" ({seconds:.2f} s)")
    return means, counts


checks = U.Checks()
base = {engine: binned_means(engine, 0.0) for engine in ("STRATA", "CYCLES")}
counts = base["CYCLES"][1]
used = counts >= MIN_PIXELS
U.log("bins (expected cos): " + " ".join(f"[{lo:.2f},{hi:.2f}):{n}" for lo, hi, n in zip(BINS[:-1], BINS[1:], counts)))
for offset in OFFSETS:
    strata, _ = binned_means("STRATA", offset)
    cycles, _ = binned_means("CYCLES", offset)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio_s = strata / base["STRATA"][0]
        ratio_c = cycles / base["CYCLES"][0]
    ok = used & np.isfinite(ratio_s) & np.isfinite(ratio_c)
    ratio_error = np.abs(ratio_s - ratio_c)[ok]
    mean_error = (np.abs(strata - cycles) / (cycles + MEAN_FLOOR / MEAN_TOLERANCE))[ok]  # |S - C| <= tol C + floor
    changed = int(np.sum(np.abs(ratio_c[ok] - 1) > RATIO_TOLERANCE))
    U.log(f"shading offset {offset}: ratio Strata " + " ".join(f"{r:.3f}" for r in ratio_s[ok])
          + " / Cycles " + " ".join(f"{r:.3f}" for r in ratio_c[ok])
          + f"; largest ratio difference {ratio_error.max():.4f}, largest mean difference "
          f"{mean_error.max():.2%}; bins the offset changes (Cycles): {changed}")
    if ratio_error.max() > RATIO_TOLERANCE:
        checks.fail(f"offset {offset}: Strata's change differs from Cycles' by {ratio_error.max():.4f} "
                    f"> {RATIO_TOLERANCE}")
    if mean_error.max() > MEAN_TOLERANCE:
        checks.fail(f"offset {offset}: a bin mean {mean_error.max():.2%} from Cycles'")
    if changed < MIN_CHANGED_BINS:
        checks.fail(f"offset {offset}: Cycles' image changes in only {changed} bins: the test could not "
                    "tell an ignored offset")
checks.finish()
U.log("passed")
