"""A render stopped early keeps its partial image, and the render returns.

Under `blender -b`, test_break() is always False, so the partial-image path is
driven by scene.strata.time_limit: the Cornell box at 64 x 64 with 1,000,000
samples (hours of work) and a 1 s time limit must
- return from bpy.ops.render.render() within 60 s (a generous bound for start-up,
  BVH build and one round of samples; it is not a speed test: without the limit
  the render would not return for hours);
- give an image with no NaN/Inf that is not black;
- be normalized by the samples each pixel really received: its mean brightness is
  within 5 % of a complete 16-sample render of the same scene (a partial image
  divided by the requested sample count would be ~10^4 times too dark; one divided
  by the wrong count for some pixels shows up as a brightness error).

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_time_limit.py [-- ENGINE]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

RETURN_BOUND_S = 60.0
MEAN_TOLERANCE = 0.05

engine = U.engine_arg()
scene = U.open_cornell()

U.matched_settings.apply(scene, samples=16, seed=0, resolution=(64, 64), threads=2)
complete, _ = U.render(scene, engine)
lamp = complete[..., :3].max(axis=2) > 5.0
ref = U.rgb(complete)[~lamp].mean(axis=0)

U.matched_settings.apply(scene, samples=1_000_000, seed=0, resolution=(64, 64),
                         threads=2, time_limit=1.0)
partial, seconds = U.render(scene, engine)
U.log(f"time-limited render returned after {seconds:.2f} s")
U.check(seconds < RETURN_BOUND_S,
        f"the 1 s time-limited render took {seconds:.1f} s to return")
U.check_finite(partial, "time-limited render")
mean = U.rgb(partial)[~lamp].mean(axis=0)
U.log(f"mean RGB without the lamp: partial {mean.round(4)}, complete 16 spp {ref.round(4)}")
U.check((mean > 0.02).all(), f"the time-limited image is (nearly) black: {mean}")
ratio = mean / ref
U.check((abs(ratio - 1.0) < MEAN_TOLERANCE).all(),
        f"the time-limited image's brightness is off: partial / complete = {ratio.round(4)} "
        f"(tolerance {MEAN_TOLERANCE:.0%})")
U.log("passed")
