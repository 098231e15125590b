"""Every sphere of blend_scenes/materials.blend renders as bright in Strata as in
Cycles (same test, same process): one check per material kind (plastic smooth and
rough, metal at three roughnesses and with Multiscatter GGX, glass, clearcoat,
sheen, textured base colour).

Both engines get the file with matched settings (blend_scenes/matched_settings.py:
320 x 56 pixels, 256 samples, the file's bounces and pixel filter, 2 threads;
Cycles without denoising, adaptive sampling, filter glossy, clamping or light
threshold). Each sphere's pixels are its inner 85 % (strata_test_utils.
sphere_regions), about 250 pixels, split into a top and a bottom half (the lamp's
highlight and the sky's reflection are in the top half, the floor's in the bottom:
a wrong roughness moves light between them even where it keeps the sphere's total).
Per half and channel, mean(Strata) / mean(Cycles) must be within the sphere's tolerance of 1.

    blender -b --factory-startup --addons strata --python-exit-code 1 \\
        --python test_materials.py [-- ENGINE]

ENGINE (default STRATA) is the engine compared with Cycles; give CYCLES to check
the tolerance against Cycles' own noise (a second seed).

Tolerance 2 %, wider for two spheres and 1.5 % for two (PER_SPHERE_TOLERANCE), measured at seeds 0, 1
and 2 of Strata and again after the sampler's per-vertex dimension blocks (302adad):
Cycles against itself (second seed) deviates by at most 1.7 % (glass, top half:
caustic paths; plastic rough 1.5 %). Strata: metals 0.1 / 0.35 / 0.7 within 1.2 %;
plastic rough, sheen, textured within 0.5 %; plastic smooth -3.1 / -1.9 / -0.6 %, and
-3.8 % with the new sampler (its top half's green and blue are the lamp's image in a
delta lobe picked about one sample in eight: a skewed estimate whose typical value
at 256 samples lies below its mean; 4096 samples take a single such sphere to
-0.1 %), glass 1.9 % and 2.7 % (caustics), clearcoat 2.1 %; Multiscatter GGX, since
it is Cycles' random walk (bsdf/microfacet_walk.h), +0.3 / -0.5 % (top / bottom;
1.7 % with Kulla-Conty's compensation before), hence its 1.5 %. With smooth normals
bent as Cycles bends them and the shadow terminator's offset only towards the vertex
normals' side (seeds 0 / 1 / 2): plastic smooth -1.3 / -3.5 / +1.9 % (the skewed
highlight), glass +1.5 / +0.1 / -0.5 %, metal 0.1 +1.2 / -0.6 / -1.7 %, every other
sphere within 0.6 %; hence glass's 2.5 % (3.5 % before).

Shown to fail: Reshetov's consistent normals as the paper remaps them (every
reflection bent by ~alpha) made metal 0.1 / 0.35 top 1.037 / 1.038 (issue 5; fixed
in scene/consistent_normal.cpp); a roughness mapped as alpha = roughness instead of
roughness^2 (bsdf.cpp, distribution()) puts six spheres outside (metal 0.35 top 0.74,
metal 0.7 top 0.70, plastic rough 0.85, clearcoat 0.87, metal 0.1 0.95, textured
0.92); before Multiscatter GGX had its energy compensation its sphere gave
0.70-0.73, the clearcoat as plain GGX 0.95, and the sRGB texture interpolated after
linearising 1.05; the walk without Cycles' second factor of the throughput on later
bounces gives Multiscatter GGX top 1.029.
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

MATERIALS = os.path.join(U.SCENES, "materials.blend")
RESOLUTION = (320, 56)
SAMPLES = 256
MEAN_TOLERANCE = 0.02
PER_SPHERE_TOLERANCE = {"plastic smooth": 0.05, "metal 0.7 multiscatter": 0.015, "glass": 0.025,
                   "clearcoat": 0.015}

engine = U.engine_arg()
bpy.ops.wm.open_mainfile(filepath=MATERIALS)
scene = bpy.context.scene
U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=RESOLUTION, threads=2)
U.log("settings: " + U.matched_settings.describe(scene))
regions = U.sphere_regions(scene, *RESOLUTION)
U.check(len(regions) == 10, f"{MATERIALS}: {len(regions)} marked spheres, expected 10")
cycles, test = U.render_against_cycles(scene, engine)

rows = np.arange(RESOLUTION[1])[:, None] * np.ones((1, RESOLUTION[0]), bool)
checks, worst = U.Checks(), 0.0
for label, mask in regions.items():
    tolerance = PER_SPHERE_TOLERANCE.get(label, MEAN_TOLERANCE)
    centre_row = np.median(np.nonzero(mask)[0])
    for half, part in (("top", mask & (rows >= centre_row)), ("bottom", mask & (rows < centre_row))):
        mc = U.rgb(cycles)[part].mean(axis=0)
        mt = U.rgb(test)[part].mean(axis=0)
        ratio = mt / mc
        worst = max(worst, float(np.abs(ratio - 1.0).max()) / tolerance)
        U.log(f"{label:24s} {half:6s} ({int(part.sum())} px): Cycles {mc.round(4)}, "
              f"{engine} {mt.round(4)}, ratio {ratio.round(4)}")
        if (np.abs(ratio - 1.0) > tolerance).any():
            checks.fail(f"{label} ({half}): {engine}/Cycles = {ratio.round(4)}, tolerance {tolerance}")
U.log(f"largest deviation {worst:.2f} x its tolerance")
checks.finish("mean outside its tolerance of Cycles': ", "; ")
U.log("passed")
