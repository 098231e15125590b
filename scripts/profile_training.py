"""Training renders for profile-guided optimisation (scripts/setup.sh): run with the
instrumented add-on (a build with STRATA_PROFILE=generate) enabled, they write the
branch and call counts the optimised build is compiled with.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python scripts/profile_training.py

Every bench scene (blend_scenes/), small and with few samples: the counts need the
paths' proportions, not their precision. Each renders with its passes as saved, with
every pass Strata writes, and with Combined only, so the kernel variants those
choices select (integrator/kernel_variant.h) are all trained; the Cornell box once
more with adaptive sampling.
"""
import os
import sys

import bpy
from strata.engine import PASS_TOGGLES  # every Cycles-compatible pass Strata writes

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "blend_scenes"))
import matched_settings  # noqa: E402

SCENES = ("cornell", "caustic", "normalmap", "materials", "manylights")


def set_passes(layer, on):
    for toggle in PASS_TOGGLES:
        setattr(layer, toggle, on)
    layer.strata.use_pass_path_classes = on


def render(name, passes, adaptive=False):
    bpy.ops.wm.open_mainfile(filepath=os.path.join(ROOT, "blend_scenes", name + ".blend"))
    scene = bpy.context.scene
    matched_settings.apply(scene, samples=16, resolution=(48, 48), threads=0)
    scene.render.engine = 'STRATA'
    scene.render.use_compositing = False
    scene.strata.use_adaptive_sampling = adaptive
    if passes is not None:
        set_passes(bpy.context.view_layer, passes)
    result = bpy.ops.render.render()
    if result != {'FINISHED'}:
        raise RuntimeError(f"profile training: {name} returned {result}")


def main():
    for name in SCENES:
        for passes in (None, True, False):
            render(name, passes)
    render("cornell", None, adaptive=True)
    print(f"profile training: rendered {len(SCENES)} scenes")


main()
