"""Hard cases: the same image far from the origin and at any scale.

The Cornell box is rendered at the origin, then moved by 1e5 units, then shrunk to
1e-4 and grown to 1e4 (blend_scenes/hard/scale.py keeps every radiance unchanged).
Strata renders camera-relative with meshes stored around their centre and offsets
that scale with the coordinates, so each must match the origin's image within noise:
mean per channel within 1 %, 4x4-block relMSE below 1e-3 (two seeds at the origin
differ by ~4e-4 at these settings). The earlier Wächter–Binder offset, whose fixed
2^-16 step near the origin is 3 % of a 1e-4-sized box, failed it: mean 0.87-0.89,
block relMSE 9.7e-2. Every image must be finite."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from scale import transform_scene  # noqa: E402

MEAN_TOLERANCE = 0.01
BLOCK_RELMSE_TOLERANCE = 1e-3

U.require_strata()


def render(scale=1.0, offset=(0.0, 0.0, 0.0), seed=0):
    scene = U.open_cornell()
    U.matched_settings.apply(scene, samples=128, seed=seed, resolution=(64, 64), threads=2)
    transform_scene(scene, scale, offset)
    image, _ = U.render(scene, 'STRATA')
    U.check_finite(image, f"scale {scale}, offset {offset}")
    return image


reference = render()
noise = U.rel_mse(U.block_mean(render(seed=1), 4), U.block_mean(reference, 4))
U.log(f"two seeds at the origin: block relMSE {noise:.2e}")
checks = U.Checks()
for name, scale, offset in (("moved to 1e5", 1.0, (1e5, -1e5, 1e5)), ("scale 1e-4", 1e-4, (0, 0, 0)),
                            ("scale 1e4", 1e4, (0, 0, 0)), ("scale 1e-4 at 1e3", 1e-4, (1e3, 0, 0))):
    checks.fail(*U.same_within_noise(render(scale, offset), reference, name, MEAN_TOLERANCE,
                                      BLOCK_RELMSE_TOLERANCE))
checks.finish()
U.log("passed")
