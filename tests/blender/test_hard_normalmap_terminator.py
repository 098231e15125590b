"""Hard case: a normal map on a low-poly smooth sphere near the shadow terminator
(blend_scenes/hard/normalmap_terminator.py: 12 segments, cones tilting up to 30
degrees, grazing sun, black world), against Cycles 3.4.

Cycles scales diffuse closures on mapped normals by its bump shadowing term measured
against the interpolated normal (sd->N), not the facet's: on this sphere the two are
up to 15 degrees apart, which is where the lit side fades into the terminator.
Pixels the sphere covers fully are binned by the interpolated normal's cos to the sun
(test_hard_terminator's expected_radiance, without the map); per bin holding at least
MIN_PIXELS pixels Strata's mean must be within MEAN_TOLERANCE of Cycles' (relative,
plus MEAN_FLOOR absolute).
Measured (160 x 160, 128 spp; 8 bins of cos 0.02-0.8, 60-886 pixels each): Strata /
Cycles 0.994-1.001, largest difference 0.05 %. With the term measured against the
facet's normal instead (as Strata did before) the test fails: 0.926-0.989 from cos
0.1 up, 2.18 in the dimmest bin, largest difference 5.5 %.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hard_normalmap_terminator.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from normalmap_terminator import build_normalmap_terminator  # noqa: E402
from test_hard_terminator import SIZE, bin_means, expected_radiance  # noqa: E402

BINS = np.array([0.02, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
MIN_PIXELS = 40
MEAN_TOLERANCE = 0.02
MEAN_FLOOR = 0.005
SAMPLES = 128

U.require_strata()


def binned_means(engine):
    scene = bpy.context.scene
    ob = build_normalmap_terminator(scene, os.path.dirname(U.tmp_path("x")))
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(SIZE, SIZE), threads=2)
    scene.render.film_transparent = True
    image, seconds = U.render(scene, engine)
    U.check_finite(image, engine)
    expected = expected_radiance(scene, ob)
    means, counts = bin_means(image, expected, BINS)
    U.log(f"{engine}: bin means " + " ".join(f"{m:.4f}" for m in means) + f" ({seconds:.2f} s)")
    return means, counts


strata, _ = binned_means("STRATA")
cycles, counts = binned_means("CYCLES")
U.log("bins (cos of the interpolated normal): "
      + " ".join(f"[{lo:.2f},{hi:.2f}):{n}" for lo, hi, n in zip(BINS[:-1], BINS[1:], counts)))
ok = (counts >= MIN_PIXELS) & np.isfinite(strata) & np.isfinite(cycles)
error = (np.abs(strata - cycles) / (cycles + MEAN_FLOOR / MEAN_TOLERANCE))[ok]  # |S - C| <= tol C + floor
U.log("Strata / Cycles per bin: " + " ".join(f"{r:.4f}" for r in (strata / cycles)[ok])
      + f"; largest difference {error.max():.2%}")
U.check(error.max() <= MEAN_TOLERANCE,
        f"a bin mean {error.max():.2%} from Cycles' (tolerance {MEAN_TOLERANCE:.0%} + {MEAN_FLOOR})")
U.log("passed")
