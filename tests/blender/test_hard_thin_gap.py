"""Hard case: a gap of 4e-5 between two surfaces near the origin lets no light
through (blend_scenes/hard/thin_gap.py: a closed box with a translucent ceiling under
a lid 4e-5 above it, lit from above the lid).

32 x 32, 16 samples, the camera inside the box looking up at the ceiling: every
pixel of every pass must be black within 1e-6 (there is no light path into the box,
so the exact image is 0; a leak through the gap shows the lit lid's light, of order
0.1). The same box without the lid must be lit (mean above 0.01), so the case shows
light wherever a path exists. Strata's origin offsets there are ~1e-6 (the offset
statistics of tests/cpp/accel/robustness_test.cpp); a fixed 1e-4 would leak."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
import thin_gap  # noqa: E402

BLACK_TOLERANCE = 1e-6
OPEN_MEAN_MIN = 0.01

U.require_strata()


def render(lid):
    return U.render_all_passes(thin_gap.build(lid), samples=16, resolution=(32, 32))


closed = render(lid=True)
light_passes = {n: a for n, a in closed.items()
                if n not in {"Depth", "Normal", "UV", "IndexOB", "IndexMA", "Denoising Normal",
                             "Denoising Albedo", "DiffCol", "GlossCol", "TransCol"}}
brightest = {n: float(np.abs(a[..., :3]).max()) for n, a in light_passes.items()}
U.log(f"with the lid, the brightest value of each light pass: {brightest}")
open_mean = float(U.rgb(render(lid=False)["Combined"]).mean())
U.log(f"without the lid: mean {open_mean:.4f}")
U.check(open_mean > OPEN_MEAN_MIN, f"the box without its lid is not lit (mean {open_mean:.4g})")
leaks = {n: v for n, v in brightest.items() if v > BLACK_TOLERANCE}
U.check(not leaks, f"light leaks through the 4e-5 gap: {leaks}")
U.log("passed")
