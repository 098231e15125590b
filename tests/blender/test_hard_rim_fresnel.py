"""Hard case of shading normals: the Fresnel rim of a smooth, glossy, 64-segment sphere.

blend_scenes/hard/mirror_sphere.py's scene (white world, camera at distance 4) with a
64 x 32 smooth UV sphere of Principled BSDF, red, roughness 0: at the silhouette the
view grazes the surface and the mirror lobe's Fresnel goes to 1, so the rim is
brighter than the inside. Near the silhouette the interpolated normal's reflection
can point below the facet; how the normal is bent there decides the rim's brightness.
Cycles bends it only where needed and only as far as needed (ensure_valid_reflection),
and so does Strata by default, which stays closer to the finely tessellated sphere
(white world, 160 px, the sphere's summed darkness 1 - L at 64 segments against 512:
0.23 % less with Cycles' bending, where the 64-gon's silhouette alone covers 0.16 %
less, and 0.35 % more with consistent normals).

Measured: the sum of luminance over the rim band (from 3 pixels inside the silhouette
to 1 outside, transparent film) and over the inside, against Cycles' render of the
same scene. Checks: both within RIM_TOLERANCE of Cycles'. Shown to fail: consistent
normals (Reshetov et al. 2010, RenderSettings.shading_normals = CONSISTENT) lean the
normal towards the viewer near the rim, the Fresnel falls, and the rim came out 6.0 %
darker than Cycles' (test logged; 1.0013 by default); the inside is the same.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hard_rim_fresnel.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from mirror_sphere import build_mirror_sphere  # noqa: E402
from test_hard_mirror_sphere import force_shading_normals  # noqa: E402

RESOLUTION = 128
RIM_TOLERANCE = 0.01
LUMINANCE = np.array([0.2126, 0.7152, 0.0722])

U.require_strata()


def build(scene):
    ob = build_mirror_sphere(scene, segments=64, rings=32)
    mat = bpy.data.materials.new("SmoothPlastic")
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (0.8, 0.05, 0.05, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.0
    ob.data.materials.clear()
    ob.data.materials.append(mat)
    U.matched_settings.apply(scene, samples=64, seed=0, resolution=(RESOLUTION, RESOLUTION), threads=2)
    scene.render.film_transparent = True


def bands(alpha):
    """Masks of the rim band and the inside, from the silhouette's radius in pixels."""
    h, w = alpha.shape
    ys, xs = np.mgrid[0:h, 0:w]
    cy, cx = (alpha * ys).sum() / alpha.sum(), (alpha * xs).sum() / alpha.sum()
    radius = np.sqrt(alpha.sum() / np.pi)
    d = np.hypot(ys - cy, xs - cx)
    return (d >= radius - 3) & (d <= radius + 1), d < radius - 3


def sums(image, rim, inside):
    lum = U.rgb(image) @ LUMINANCE
    return float(lum[rim].sum()), float(lum[inside].sum())


if __name__ == "__main__":
    scene = bpy.context.scene
    build(scene)
    cycles, _ = U.render(scene, 'CYCLES')
    rim, inside = bands(cycles[..., 3])
    reference = sums(cycles, rim, inside)
    checks = U.Checks()
    for mode in ("VALID_REFLECTION", "CONSISTENT"):
        force_shading_normals(mode)
        image, seconds = U.render(scene, 'STRATA')
        U.check_finite(image, mode)
        ratios = [s / r for s, r in zip(sums(image, rim, inside), reference)]
        U.log(f"{mode.lower().replace('_', ' ')} normals: rim {ratios[0]:.4f}, inside {ratios[1]:.4f} of Cycles' "
              f"({rim.sum()} / {inside.sum()} pixels, {seconds:.2f} s)")
        if mode == "VALID_REFLECTION":
            for what, ratio in zip(("rim", "inside"), ratios):
                if abs(ratio - 1) > RIM_TOLERANCE:
                    checks.fail(f"{what}: {ratio:.4f} of Cycles' (tolerance {RIM_TOLERANCE:.0%})")
        elif not ratios[0] < 1 - RIM_TOLERANCE:
            checks.fail(f"consistent normals' rim {ratios[0]:.4f} of Cycles': the scene no longer shows "
                        "how the normal's bending changes the rim")
    force_shading_normals("VALID_REFLECTION")
    checks.finish()
    U.log("passed")
