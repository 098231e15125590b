"""Hard case: coplanar overlapping faces render deterministically (blend_scenes/hard/
coplanar.py). Which of two faces at the same depth a ray hits is decided by the BVH's
traversal, so it must not depend on timing or on the thread count, as every Strata
image must not (README: same scene + seed + samples, the same image bit for bit).

64 x 64, 16 samples: rendered with 2 threads, again with 2 threads, and with 1 thread;
pixels compared as raw float bits (no tolerance). The overlap must really be a tie, else the case tests nothing:
there both red and green must show (each channel's mean over the overlap at least
a quarter of the other's). Every pass is finite (checked by render())."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
import coplanar  # noqa: E402

U.require_strata()
scene = coplanar.build()


def render(threads):
    U.matched_settings.apply(scene, samples=16, seed=0, resolution=(64, 64), threads=threads)
    image, seconds = U.render(scene, 'STRATA')
    U.log(f"threads {threads}: {seconds:.2f} s, mean {U.rgb(image).mean():.5f}")
    return image


def differing(a, b):
    return int(np.count_nonzero((a.view(np.uint32) != b.view(np.uint32)).any(axis=2)))


two = render(2)
checks = U.Checks()
for name, other in (("the same render twice", render(2)), ("2 threads and 1 thread", render(1))):
    d = differing(two, other)
    U.log(f"{name}: {d} differing pixels")
    if d:
        checks.fail(f"{name} differ in {d} of {two.shape[0] * two.shape[1]} pixels")

# Pixels inside the red/green overlap (x in [-0.1, 0.1] on the plane z = 0).
origin, dirs = U.camera_rays(scene, 64, 64)
points, t = U.ray_plane_hit(origin, dirs, 2, 0.0)
overlap = np.isfinite(t) & (np.abs(points[..., 0]) < 0.08) & (np.abs(points[..., 1]) < 0.5)
r, g = U.rgb(two)[overlap][:, :2].mean(axis=0)
U.log(f"overlap: {int(overlap.sum())} pixels, mean red {r:.4f}, mean green {g:.4f}")
U.check(min(r, g) > 0.25 * max(r, g), f"the overlap is not a tie: red {r:.4f}, green {g:.4f}")
U.check(overlap.sum() > 20, "the overlap is not in view")
checks.finish()
U.log("passed")
