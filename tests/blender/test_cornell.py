"""The Cornell box (blend_scenes/cornell.blend) renders with Strata: every pixel
finite, the image not black, and laid out as the scene is (red wall on the left,
green on the right, the lamp bright at the top), at the file's own settings
scaled down to 128 x 128 pixels and 32 samples.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_cornell.py [-- ENGINE]

ENGINE (default STRATA) lets the test itself be checked against Cycles.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

engine = U.engine_arg()
scene = U.open_cornell()
U.matched_settings.apply(scene, samples=32, seed=0, resolution=(128, 128), threads=2)
a, seconds = U.render(scene, engine)
U.log(f"{engine}: {a.shape[1]}x{a.shape[0]} in {seconds:.2f} s, "
      f"channel means {U.channel_means(a).round(4)}")

U.check(a.shape == (128, 128, 4), f"result has shape {a.shape}, expected (128, 128, 4)")
U.check_finite(a, "Cornell box")
means = U.channel_means(a)
# Cycles gives means of about (0.51, 0.33, 0.16) here; "not black" is far below that.
U.check((means > 0.02).all(), f"the image is (nearly) black: channel means {means}")
# Alpha: the film is opaque (film_transparent off), so alpha is 1 wherever samples
# landed; the box fills the frame apart from a thin dark band at the edges.
U.check(abs(float(a[..., 3].mean()) - 1.0) < 1e-3, f"alpha mean {a[..., 3].mean()}, expected 1")

# Layout. Rows are bottom-up; the walls fill the outer columns at mid height.
mid = a[40:90]
left, right = mid[:, 4:20, :3].mean(axis=(0, 1)), mid[:, 108:124, :3].mean(axis=(0, 1))
U.check(left[0] > 2 * left[1] and left[0] > 2 * left[2],
        f"the left wall is not red: mean RGB {left}")
U.check(right[1] > 1.5 * right[0] and right[1] > 1.5 * right[2],
        f"the right wall is not green: mean RGB {right}")
# The lamp is seen directly near the top centre (rows 108-111 from the bottom at
# 128 px); it is the brightest thing in the image.
top = a[100:124, 48:80, :3].sum(axis=2)
U.check(top.max() > 0.9 * a[..., :3].sum(axis=2).max() and top.max() > 3.0,
        f"no lamp at the top centre: brightest there {top.max():.3f}, "
        f"in the image {a[..., :3].sum(axis=2).max():.3f}")
U.log("passed")
