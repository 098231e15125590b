"""Shadow catchers as Cycles renders and composites them.

The scene (built here, 40 x 40 px, 128 samples, both engines matched): a white floor
marked Shadow Catcher, a red cube on it, a sun lamp, a grey world. Each configuration is
rendered by both engines, and by Cycles again at another seed for its own noise:
- Combined with the approximate shadow catcher (no Shadow Catcher pass), over a
  transparent film (the shadow in alpha) and over an opaque one (over the world);
- Combined and the Shadow Catcher pass, with the lamp not marked (the pass divides by
  the world's light alone) and marked Shadow Catcher (1 where the floor is lit);
and Cycles' Env pass (the world behind the catcher only on an opaque film);
checked as: each channel's image mean within 2 % (plus 0.002) of Cycles', and every
8 x 8 block mean within 3 times Cycles against itself (plus 1 % of the block).
Strata only: the default path-class passes sum to Combined also over an opaque film,
where Combined holds the world behind the catcher. (Cycles 3.4 writes the data passes
twice on a catcher's pixels, Normal (0, 0, 2) on a level floor: Strata once; not checked.)
Without shadow catchers (`-- --no-catcher`: the add-on exports no object as one) the
checks fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_shadow_catcher.py [-- --no-catcher]
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata.engine as strata_engine  # noqa: E402
import strata.export  # noqa: E402

RES = 40
SAMPLES = 128
if "--no-catcher" in U.args():
    strata.export.is_shadow_catcher = lambda ob, parent=None: False


def build_scene(lamp_catcher=False, catcher_pass=False, transparent=True):
    scene = U.empty_scene()
    U.world(scene, (0.2, 0.2, 0.2))
    bpy.ops.mesh.primitive_plane_add(size=10.0)
    floor = bpy.context.object
    floor.data.materials.append(U.diffuse_material("White", (0.8, 0.8, 0.8)))
    floor.is_shadow_catcher = True
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0.0, 0.0, 0.5))
    bpy.context.object.data.materials.append(U.diffuse_material("Red", (0.8, 0.1, 0.1)))
    bpy.ops.object.light_add(type='SUN', rotation=(0.5, 0.3, 0.0))
    sun = bpy.context.object
    sun.data.energy = 3.0
    sun.is_shadow_catcher = lamp_catcher
    bpy.ops.object.camera_add(location=(0.0, -6.0, 4.0), rotation=(0.98, 0.0, 0.0))
    scene.camera = bpy.context.object
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RES, RES), threads=2)
    scene.render.film_transparent = transparent
    layer = scene.view_layers[0]
    layer.cycles.use_pass_shadow_catcher = catcher_pass
    layer.use_pass_environment = True
    layer.strata.use_pass_path_classes = True
    return scene


checks = U.Checks()


def compare(name, what, strata, cycles, cycles_other):
    s, c = strata.mean(axis=(0, 1)), cycles.mean(axis=(0, 1))
    checks.check(bool(np.all(np.abs(s - c) <= 0.02 * np.abs(c) + 0.002)),
                 f"{what}: {name} mean {np.round(s, 4)} in Strata, {np.round(c, 4)} in Cycles")
    U.compare_within_cycles_noise(checks, strata, cycles, cycles_other, f"{what}: {name} ")


CASES = (
    ("approximate, transparent film", dict()),
    ("approximate, opaque film", dict(transparent=False)),
    ("Shadow Catcher pass", dict(catcher_pass=True)),
    ("Shadow Catcher pass, lamp marked", dict(catcher_pass=True, lamp_catcher=True)),
)
for what, options in CASES:
    scene = build_scene(**options)
    cycles, strata, cycles_other = U.render_with_cycles_noise(scene, multilayer=True)
    for name in ("Combined", "Shadow Catcher", "Env"):
        if name in cycles:
            compare(name, what, strata[name], cycles[name], cycles_other[name])
    total = sum(strata[name][..., :3] for name, _expression, _meaning in strata_engine.default_path_passes())
    gap = float(np.abs(total - strata["Combined"][..., :3]).max())
    checks.check(gap <= 1e-5 * max(1.0, float(strata["Combined"][..., :3].max())),
                 f"{what}: the path classes sum to Combined (largest difference {gap:.2e})")

checks.finish("{count} shadow catcher check(s) failed: ")
U.log("shadow catcher: all checks passed")
