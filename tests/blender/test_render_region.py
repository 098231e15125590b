"""Render region (use_border) with and without crop.

The Cornell box at 80 x 60 (not square, so rows and columns cannot be swapped
unnoticed), 16 samples, Blackman-Harris 1.5 px, rendered in full, then with the
border x 0.25-0.625, y 0.5-0.9 (pixels x 20-49, y 30-53 from the lower left):
- with use_crop_to_border the result is 30 x 24 pixels and equals the same
  rectangle of the full render bit for bit;
- without crop the result is the full 80 x 60 frame: the rectangle equals the full
  render bit for bit and every pixel outside it is 0 (RGBA).
Exact equality is required because a sample's random numbers depend only on
(pixel, sample index, seed) and the filter must not depend on the
region: a region is one tile of a farm render, and tiles must merge seamlessly.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_render_region.py [-- ENGINE]
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

W, H = 80, 60
BORDER = dict(min_x=0.25, max_x=0.625, min_y=0.5, max_y=0.9)
X0, X1, Y0, Y1 = 20, 50, 30, 54   # BORDER times the resolution

engine = U.engine_arg()
scene = U.open_cornell()
U.matched_settings.apply(scene, samples=16, seed=0, resolution=(W, H), threads=2)
r = scene.render

r.use_border = False
full, _ = U.render(scene, engine)
U.check(full.shape == (H, W, 4), f"full render has shape {full.shape}")
expected = full[Y0:Y1, X0:X1]

for name, value in BORDER.items():
    setattr(r, "border_" + name, value)
r.use_border = True


def compare(what, region):
    bits = region.view(np.uint32) != expected.view(np.uint32)
    bad = bits.any(axis=2)
    if bad.any():
        ys, xs = np.nonzero(bad)
        edge = ((xs < 2) | (xs >= X1 - X0 - 2) | (ys < 2) | (ys >= Y1 - Y0 - 2)).sum()
        return [f"{what}: {int(bad.sum())} of {bad.size} region pixels differ from the "
                f"full render ({int(edge)} of them within 2 px of the region's edge; "
                f"max abs difference {np.abs(region - expected).max():.3e})"]
    return []


checks = U.Checks()
r.use_crop_to_border = True
crop, _ = U.render(scene, engine)
U.log(f"cropped result {crop.shape[1]}x{crop.shape[0]}")
if crop.shape != expected.shape:
    checks.fail(f"cropped result is {crop.shape[1]}x{crop.shape[0]}, "
                f"expected {X1 - X0}x{Y1 - Y0}")
else:
    checks.fail(*compare("crop", crop))

r.use_crop_to_border = False
pasted, _ = U.render(scene, engine)
U.log(f"uncropped result {pasted.shape[1]}x{pasted.shape[0]}")
if pasted.shape != full.shape:
    checks.fail(f"uncropped result is {pasted.shape[1]}x{pasted.shape[0]}, expected {W}x{H}")
else:
    checks.fail(*compare("no crop", pasted[Y0:Y1, X0:X1]))
    outside = pasted.copy()
    outside[Y0:Y1, X0:X1] = 0.0
    n = int(np.count_nonzero(outside.any(axis=2)))
    if n:
        checks.fail(f"no crop: {n} pixels outside the region are not empty")
    if not pasted[Y0:Y1, X0:X1, :3].any():
        checks.fail("no crop: the region is empty")
checks.finish()
U.log("passed")
