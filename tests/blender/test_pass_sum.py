"""On every scene in blend_scenes/, Strata's default path-class passes sum to
Combined per pixel, and no pass holds NaN or Inf.

Each .blend is opened, scaled to 64 x 64 pixels and 16 samples (2 threads), given
the default path-class passes plus Blender's Cycles-compatible light passes and
the data passes (Depth, Normal, UV, object and material index, denoising data),
rendered through the render operator into a 32-bit multilayer EXR, and read back
from that file (tests/blender/strata_test_utils.read_exr), as a compositor or a
farm would get them. The compositor is switched off: the check is on the render
layer, not on a scene's composite.

Tolerance, per pixel and channel:
    |sum of the 7 default passes - Combined| <= 1e-6 * (|Combined| + sum |pass|) + 1e-7
The film accumulates every pass and Combined from the same float contributions and
stores floats, so they differ by a few float roundings: the largest relative
difference measured is 6.4e-8 (cornell and caustic), printed per scene. Checked by
hand with deliberately wrong sums: `-- --drop Caustic` (leave the Caustic pass out)
fails on caustic.blend at 309 of 12288 pixel channels (at 16 samples the caustic is
sampled in few pixels) and passes on cornell.blend, which has no caustic;
`-- --drop "Diffuse Indirect"` fails on every scene.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_pass_sum.py [-- --drop PASS] [--scenes cornell,caustic]
"""
import argparse
import glob
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

REL_TOLERANCE = 1e-6
ABS_TOLERANCE = 1e-7

p = argparse.ArgumentParser(prog="test_pass_sum.py")
p.add_argument("--drop", default="", help="leave this pass out of the sum (a wrong case)")
p.add_argument("--scenes", default="", help="comma-separated scene names (default: all)")
opts = p.parse_args(U.args())

U.require_strata()
import strata.engine as strata_engine  # noqa: E402  (the add-on's list of default passes)

DEFAULT_PASSES = [name for name, _, _ in strata_engine.default_path_passes()]
U.check(len(DEFAULT_PASSES) == 7, f"default path passes {DEFAULT_PASSES}")
DATA_TOGGLES = ("use_pass_z", "use_pass_normal", "use_pass_uv", "use_pass_object_index",
                "use_pass_material_index")
LIGHT_TOGGLES = ("use_pass_diffuse_direct", "use_pass_diffuse_indirect",
                 "use_pass_diffuse_color", "use_pass_glossy_direct",
                 "use_pass_glossy_indirect", "use_pass_glossy_color",
                 "use_pass_transmission_direct", "use_pass_transmission_indirect",
                 "use_pass_transmission_color", "use_pass_emit", "use_pass_environment")

scenes = sorted(glob.glob(os.path.join(U.SCENES, "*.blend")))
if opts.scenes:
    scenes = [s for s in scenes if os.path.basename(s)[:-6] in opts.scenes.split(",")]
U.check(len(scenes) >= 2, f"expected cornell.blend, caustic.blend ... in {U.SCENES}: {scenes}")

checks = U.Checks()
for path in scenes:
    name = os.path.basename(path)[:-6]
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    U.check(scene.render.engine == 'STRATA', f"{name}.blend has engine {scene.render.engine}")
    U.matched_settings.apply(scene, samples=16, seed=0, resolution=(64, 64), threads=2)
    scene.render.use_compositing = False
    layer = bpy.context.view_layer
    for toggle in DATA_TOGGLES + LIGHT_TOGGLES:
        setattr(layer, toggle, True)
    layer.strata.use_pass_path_classes = True
    layer.strata.use_pass_denoising_data = True
    passes, seconds, exr = U.render_multilayer(scene)
    U.log(f"{name}: {len(passes)} passes in {seconds:.2f} s: {sorted(passes)}")

    missing = [n for n in DEFAULT_PASSES + ["Combined", "DiffDir", "Depth", "Denoising Albedo"]
               if n not in passes]
    if missing:
        checks.fail(f"{name}: passes missing from {exr}: {missing}")
        continue
    for pass_name, a in sorted(passes.items()):
        bad = ~np.isfinite(a)
        if bad.any():
            checks.fail(f"{name}: pass '{pass_name}' has {int(bad.sum())} NaN/Inf values "
                        f"(first at row, column, channel {tuple(np.argwhere(bad)[0])})")

    combined = passes["Combined"][..., :3].astype(np.float64)
    parts = [passes[n].astype(np.float64) for n in DEFAULT_PASSES if n != opts.drop]
    total = np.sum(parts, axis=0)
    magnitude = np.abs(combined) + np.sum(np.abs(parts), axis=0)
    err = np.abs(total - combined)
    allowed = REL_TOLERANCE * magnitude + ABS_TOLERANCE
    worst = float((err / np.maximum(magnitude, 1e-30)).max())
    share = {n: float(passes[n].mean() / max(combined.mean(), 1e-30)) for n in DEFAULT_PASSES}
    U.log(f"{name}: Combined mean {combined.mean():.4f}; share of each pass "
          + ", ".join(f"{n} {v:.4f}" for n, v in share.items())
          + f"; largest |sum - Combined| / magnitude {worst:.2e}")
    if (err > allowed).any():
        y, x, c = (int(i) for i in np.argwhere(err > allowed)[0])
        checks.fail(
            f"{name}: the default passes{' without ' + opts.drop if opts.drop else ''} do not "
            f"sum to Combined at {int((err > allowed).sum())} pixel channels; first at x={x} "
            f"y={y} channel {'RGB'[c]}: sum {total[y, x, c]:.7g}, Combined {combined[y, x, c]:.7g}")
    if combined.mean() <= 0.0:
        checks.fail(f"{name}: Combined is black")

checks.finish(separator="\n")
U.log("passed")
