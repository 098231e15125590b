"""Hard case: rough glossy reflection on low-poly smooth spheres in a white furnace.

blend_scenes/hard/mirror_sphere.py's sphere (8 and 12 segments, and 96 as the
reference) with a white Multiscatter GGX Glossy BSDF (energy-conserving in both
engines) of roughness 0.6 and 1.0 under a uniform white world: every pixel inside the
silhouette would be 1, but a rough lobe around a smooth normal sends some samples
below the facet (2.9 % of GGX 0.6 samples on 8 segments, ConsistentNormal tests),
where the surface is opaque: both engines end such paths (Cycles' closures return
nothing below Ng too), and their light is lost.

Measured: the mean luminance inside (alpha >= 0.999, 96 x 96, 64 spp). Checks: the
96-segment reference within REFERENCE_TOLERANCE of 1 (the lobe conserves energy);
on the low-poly spheres Strata loses no more than Cycles 3.4 does on the same scene
(mean at least Cycles' - CYCLES_MARGIN), with its default normals (bent as Cycles
bends them) and with consistent normals; with consistent normals Strata loses less on
8 segments than with its default (the scene shows what the consistent normals save).
The figures are in docs/accuracy.md (shading normals on low-poly meshes).

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hard_glossy_furnace.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from mirror_sphere import build_mirror_sphere  # noqa: E402
from test_hard_mirror_sphere import force_shading_normals  # noqa: E402

ROUGHNESS = (0.6, 1.0)
REFERENCE_TOLERANCE = 0.005
CYCLES_MARGIN = 0.003

U.require_strata()


def mean_inside(engine, segments, roughness, mode="VALID_REFLECTION"):
    scene = bpy.context.scene
    ob = build_mirror_sphere(scene, segments)
    glossy = next(n for n in ob.data.materials[0].node_tree.nodes if n.type == 'BSDF_GLOSSY')
    glossy.distribution = 'MULTI_GGX'
    glossy.inputs["Roughness"].default_value = roughness
    U.matched_settings.apply(scene, samples=64, seed=0, resolution=(96, 96), threads=2)
    scene.render.film_transparent = True
    force_shading_normals(mode)
    image, seconds = U.render(scene, engine)
    force_shading_normals("VALID_REFLECTION")
    U.check_finite(image, f"{engine}, {segments} segments, roughness {roughness}")
    inside = image[..., 3] >= 0.999
    lum = U.rgb(image)[inside] @ np.array([0.2126, 0.7152, 0.0722])
    label = engine if engine == "CYCLES" else f"{engine}, {mode.lower().replace('_', ' ')} normals"
    U.log(f"{label}, {segments} segments, Multiscatter GGX {roughness}: mean {lum.mean():.4f} "
          f"(lost {1 - lum.mean():.2%}), min {lum.min():.3f}, {seconds:.2f} s")
    return float(lum.mean())


if __name__ == "__main__":
    checks = U.Checks()
    for roughness in ROUGHNESS:
        reference = mean_inside("STRATA", 96, roughness)
        if abs(reference - 1) > REFERENCE_TOLERANCE:
            checks.fail(f"96 segments, roughness {roughness}: mean {reference:.4f} not within "
                        f"{REFERENCE_TOLERANCE} of 1")
        for segments in (8, 12):
            cycles = mean_inside("CYCLES", segments, roughness)
            for mode in ("VALID_REFLECTION", "CONSISTENT"):
                strata = mean_inside("STRATA", segments, roughness, mode)
                if strata < cycles - CYCLES_MARGIN:
                    checks.fail(f"{segments} segments, roughness {roughness}, {mode}: Strata {strata:.4f} "
                                f"loses more than Cycles ({cycles:.4f})")
                if (segments, roughness, mode) == (8, 0.6, "VALID_REFLECTION"):
                    bent = strata
                if (segments, roughness, mode) == (8, 0.6, "CONSISTENT"):
                    consistent = strata
    if not bent < consistent - 0.002:
        checks.fail(f"8 segments, roughness 0.6: bent normals {bent:.4f} against consistent "
                    f"{consistent:.4f}: the scene no longer shows the light the consistent normals keep")
    checks.finish()
    U.log("passed")
