"""Hard case: a low-poly smooth mirror sphere has no black rim.

blend_scenes/hard/mirror_sphere.py builds a 12-segment (6-ring) smooth-shaded UV
sphere with a Sharp Glossy BSDF of colour 1 under a uniform white world (radiance 1).
The polyhedron is convex, so every reflection that leaves above the facet escapes to
the world: every pixel inside the silhouette must be 1, as on a 96-segment sphere
(the reference, rendered the same way). A reflection about the interpolated normal
can point below the facet near the silhouette; the path then ends and the pixel
turns black. Strata bends smooth normals by default as Cycles does (only where the
mirror reflection would go below the facet); its optional consistent normals
(Reshetov et al. 2010) prevent it too.

Inside = alpha >= 0.999 with a transparent film (pixels the sphere covers fully).
Near-black: luminance < 0.1; dimmed: luminance < 0.99 (a pixel some of whose samples
went black). Checks: near-black and dimmed fractions inside at most 0.1 % for the
low-poly sphere with either bending (tolerance) and for the reference; the inside
means within 1 % of 1. The same render with the interpolated normals unbent (the
core's RenderSettings.shading_normals = INTERPOLATED, forced as bench/compare_cycles.py
forces the sampler) is measured and must show the rim (dimmed fraction > 1 %), so the
scene is hard enough to catch the artefact. Measured (128 x 128, 16 spp): reference,
Cycles' bending and consistent normals 0 near-black, 0 dimmed, mean 1.0000;
interpolated normals 0.28 % near-black, 3.4 % dimmed, mean 0.988.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hard_mirror_sphere.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from mirror_sphere import build_mirror_sphere  # noqa: E402

NEAR_BLACK = 0.1
MAX_NEAR_BLACK_FRACTION = 0.001
MIN_RIM_WITHOUT_FIX = 0.01
MEAN_TOLERANCE = 0.01

U.require_strata()


def force_shading_normals(mode):
    """Every Strata render of this process gets RenderSettings(shading_normals=mode)."""
    import strata.engine as engine
    core = getattr(engine._core, "_wrapped", engine._core)

    class _Core:
        _wrapped = core

        def __getattr__(self, name):
            return getattr(core, name)

        @staticmethod
        def RenderSettings(*a, **kw):
            kw["shading_normals"] = mode
            return core.RenderSettings(*a, **kw)

    engine._core = _Core()


def measure(name, segments, mode="VALID_REFLECTION"):
    scene = bpy.context.scene
    build_mirror_sphere(scene, segments)
    U.matched_settings.apply(scene, samples=16, seed=0, resolution=(128, 128), threads=2)
    scene.render.film_transparent = True
    force_shading_normals(mode)
    image, seconds = U.render(scene, 'STRATA')
    U.check_finite(image, name)
    inside = image[..., 3] >= 0.999
    lum = U.rgb(image)[inside] @ np.array([0.2126, 0.7152, 0.0722])
    near_black = float(np.mean(lum < NEAR_BLACK))
    below = float(np.mean(lum < 0.99))
    mean = float(lum.mean())
    U.log(f"{name}: {inside.sum()} pixels inside, near-black (< {NEAR_BLACK}) {near_black:.4%}, "
          f"dimmed (< 0.99) {below:.4%}, mean {mean:.4f}, {seconds:.2f} s")
    return near_black, below, mean


if __name__ == "__main__":  # test_hard_glossy_furnace.py imports force_shading_normals
    checks = U.Checks()
    reference = measure("96-segment sphere (reference)", 96)
    bent = measure("12-segment sphere, normals bent as Cycles bends them", 12)
    consistent = measure("12-segment sphere, consistent normals", 12, "CONSISTENT")
    _, dimmed_off, _ = measure("12-segment sphere, interpolated normals", 12, "INTERPOLATED")
    force_shading_normals("VALID_REFLECTION")
    for what, (black, dimmed, mean) in (("reference", reference), ("12 segments, bent", bent),
                                        ("12 segments, consistent", consistent)):
        for kind, value in (("near-black", black), ("dimmed", dimmed)):
            if value > MAX_NEAR_BLACK_FRACTION:
                checks.fail(f"{what}: {kind} fraction {value:.4%} > {MAX_NEAR_BLACK_FRACTION:.1%}")
        if abs(mean - 1) > MEAN_TOLERANCE:
            checks.fail(f"{what}: mean inside {mean:.4f} not within {MEAN_TOLERANCE:.0%} of 1")
    if dimmed_off < MIN_RIM_WITHOUT_FIX:
        checks.fail(f"with the interpolated normals unbent the dimmed fraction is only {dimmed_off:.4%}: "
                    "the scene no longer shows the artefact it tests")
    checks.finish()
    U.log("passed")
