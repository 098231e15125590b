"""Node graphs as users wire them, rendered through shading programs as Cycles renders
them: the procedural-materials scene (blend_scenes/procedural.py: Checker through
Mapping, Noise -> Color Ramp, Noise -> Bump on Diffuse and Glossy mixed by Layer
Weight, Voronoi -> Map Range roughness, a Brick wall) and the node-math scene
(blend_scenes/node_math.py: Object Info random colours, Fresnel-mixed glass and glossy,
a Light Path camera-only emitter, a Gradient-driven emission strength).

Each scene (built here at 80 x 45 px, 256 samples, both engines matched) against
Cycles: the image mean within 2 %, and every 8 x 8 block mean within 3 times Cycles
against itself at another seed (plus 2 % of the block). Without shading programs
(`-- --no-programs`: every linked input is its socket's own value) both fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \\
        --python test_procedural_scenes.py [-- --no-programs]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata.export.material as M  # noqa: E402
import node_math  # noqa: E402  (blend_scenes/, on the path through strata_test_utils)
import procedural  # noqa: E402

RES = (80, 45)
SAMPLES = 256
if "--no-programs" in U.args():
    M.MaterialTable._graph_material = lambda self, material: None


def check_scene(checks, name, build):
    scene = build()
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=RES, threads=2)
    cycles, strata, cycles_other = U.render_with_cycles_noise(scene)
    ratio = strata[..., :3].mean() / cycles[..., :3].mean()
    checks.check(abs(ratio - 1) < 0.02, f"{name}: image mean Strata / Cycles {ratio:.4f}")
    U.compare_within_cycles_noise(checks, strata[..., :3], cycles[..., :3], cycles_other[..., :3],
                                  what=f"{name}: ", relative=0.02)


def main():
    checks = U.Checks()
    check_scene(checks, "procedural materials", procedural.build_scene)
    check_scene(checks, "node maths", node_math.build_scene)
    checks.finish("{count} procedural scene check(s) failed: ")
    U.log("procedural scenes: all checks passed")


main()
