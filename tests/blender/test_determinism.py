"""Same seed, samples and scene give the same image bit for bit, whatever the
thread count (render farms merge frames and tiles from many machines);
a different seed gives a different image.

The Cornell box at 64 x 64, 16 samples, rendered with threads_mode FIXED and 2
threads, again with 2 threads, with 1 thread, and with seed 1. Pixels are compared
as raw float bits (no tolerance: any difference is a determinism bug). A different
seed must change most pixels (noise is independent per pixel: with 16 samples
virtually every lit pixel changes; required: > 50 % of them).

Then the caustic scene (smooth glass and mirror spheres), opened afresh four times
and rendered at 64 x 64, 8 samples, with 2, 1, 2 and 1 threads: the same bits every
time. Blender's own vertex normals change in their last bits from one load of a
file to the next (it sums them on several threads); rendered from them, two loads
differed in 84 of caustic.blend's pixels about half the time (this check, with them:
failed in 3 of 4 runs). The exporter's
normals are checked on every load by addon_export; this checks the image.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_determinism.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

engine = U.engine_arg()
scene = U.open_cornell()


def render(threads, seed):
    U.matched_settings.apply(scene, samples=16, seed=seed, resolution=(64, 64),
                             threads=threads)
    a, seconds = U.render(scene, engine)
    U.check_finite(a, f"threads {threads}, seed {seed}")
    U.log(f"threads {threads}, seed {seed}: {seconds:.2f} s, mean {U.rgb(a).mean():.5f}")
    return a


def differing(a, b):
    return int(np.count_nonzero((a.view(np.uint32) != b.view(np.uint32)).any(axis=2)))


two = render(2, 0)
two_again = render(2, 0)
one = render(1, 0)
other_seed = render(2, 1)

n = two.shape[0] * two.shape[1]
checks = U.Checks()
d = differing(two, two_again)
if d:
    checks.fail(f"the same render twice differs in {d} of {n} pixels")
d = differing(two, one)
if d:
    checks.fail(f"2 threads and 1 thread differ in {d} of {n} pixels "
                f"(max abs difference {np.abs(two - one).max():.3e})")
d = differing(two, other_seed)
U.log(f"seed 0 and seed 1 differ in {d} of {n} pixels")
if d <= n // 2:
    checks.fail(f"seeds 0 and 1 differ in only {d} of {n} pixels")

caustic_loads = []
for threads in (2, 1, 2, 1):
    bpy.ops.wm.open_mainfile(filepath=os.path.join(U.SCENES, "caustic.blend"))
    scene = bpy.context.scene
    U.matched_settings.apply(scene, samples=8, seed=0, resolution=(64, 64), threads=threads)
    a, _ = U.render(scene, engine)
    caustic_loads.append(a)
for k, a in enumerate(caustic_loads[1:], start=2):
    d = differing(caustic_loads[0], a)
    if d:
        checks.fail(f"caustic.blend's load {k} renders {d} of {n} pixels unlike its first load")
checks.finish()
U.log("passed")
