"""blend_scenes/compositing.blend renders through `blender -b ... -f 1` (as a user or
a farm runs it) and its compositor relights the image from Strata's passes as the
file says: Composite = Combined + Caustic + Diffuse Indirect x (tint - 1), i.e. the
caustic doubled and the indirect light tinted (compositing.py).

The file is rendered in a fresh Blender at 64 x 64 pixels, 64 samples, 2 threads,
into a 32-bit multilayer EXR, which holds both the view layer's passes and the
composite (layer "Composite"). Checks:
- per pixel and channel, the composite equals Emission + Environment + Diffuse
  Direct + Diffuse Indirect x tint + 2 x Caustic + Glossy Direct + Glossy Indirect
  computed here from the passes in the same file, within 1e-5 relative + 1e-6 (the
  compositor adds in float, in its own order);
- over the caustic spot (floor within 0.3 m of caustic.CAUSTIC_CENTRE, clear of the
  spheres) the composite is brighter than Combined by more than 50 % (the caustic is
  most of the light there; measured +98 %); over the back wall, where the light is
  mostly indirect, the composite's blue channel is darker than Combined's (tint
  blue 0.5).
Checked by hand with a wrong expectation: `-- --expect-gain 1` (caustic not
doubled) fails the per-pixel check.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_compositing.py [-- --expect-gain 1]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
import caustic  # noqa: E402
import compositing  # noqa: E402  (blend_scenes/compositing.py: the tint and gain)

RES = 64
p = argparse.ArgumentParser(prog="test_compositing.py")
p.add_argument("--expect-gain", type=float, default=compositing.CAUSTIC_GAIN)
opts = p.parse_args(U.args())
U.require_strata()

blend = os.path.join(U.SCENES, "compositing.blend")
out = U.tmp_path("relit_")
settings = ("import bpy; s = bpy.context.scene; "
            f"s.render.resolution_x = s.render.resolution_y = {RES}; "
            "s.render.resolution_percentage = 100; s.strata.samples = 64; "
            "s.render.threads_mode = 'FIXED'; s.render.threads = 2; "
            "f = s.render.image_settings; f.file_format = 'OPEN_EXR_MULTILAYER'; "
            "f.color_depth = '32'; f.exr_codec = 'ZIP'")
status, output = U.blender_subprocess(["--factory-startup", "--addons", "strata", blend,
                                       "--python-expr", settings, "-o", out, "-f", "1"])
U.check(status == 0, f"`blender -b compositing.blend -f 1` exited {status}:\n{output[-2000:]}")
path = out + "0001.exr"
U.check(os.path.exists(path), f"no {path}:\n{output[-2000:]}")
layers = U.exr_layers(path)
U.check("Composite" in layers, f"{path} has no Composite layer: {sorted(layers)}")
passes = layers["ViewLayer"]
composite = layers["Composite"]["Combined"][..., :3].astype(np.float64)
combined = passes["Combined"][..., :3].astype(np.float64)
for name, a in list(passes.items()) + [("Composite", composite)]:
    U.check_finite(a, name)

P = {n: passes[n].astype(np.float64) for n in compositing.PATH_PASSES}
tint = np.array(compositing.INDIRECT_TINT)
expected = (P["Emission"] + P["Environment"] + P["Diffuse Direct"] + P["Diffuse Indirect"] * tint
            + opts.expect_gain * P["Caustic"] + P["Glossy Direct"] + P["Glossy Indirect"])
err = np.abs(composite - expected)
bad = err > 1e-5 * (np.abs(composite) + np.abs(expected)) + 1e-6
U.log(f"composite against the relighting formula (caustic x {opts.expect_gain:g}): largest "
      f"difference {err.max():.3g}, {int(bad.sum())} pixel channels out of tolerance")
checks = U.Checks()
if bad.any():
    y, x, c = (int(i) for i in np.argwhere(bad)[0])
    checks.fail(f"composite differs from the relighting formula at {int(bad.sum())} pixel "
                f"channels, first x={x} y={y}: {composite[y, x, c]:.6g} against "
                f"{expected[y, x, c]:.6g}")

# Regions from the geometry (see test_caustic.py).
import bpy  # noqa: E402
bpy.ops.wm.open_mainfile(filepath=blend)
scene = bpy.context.scene
scene.render.resolution_x = scene.render.resolution_y = RES
scene.render.resolution_percentage = 100
origin, dirs = U.camera_rays(scene, RES, RES)
glass = U.ray_sphere_distance(origin, dirs, caustic.GLASS_CENTRE) / caustic.GLASS_RADIUS
mirror = U.ray_sphere_distance(origin, dirs, caustic.MIRROR_CENTRE) / caustic.MIRROR_RADIUS
floor_pts, t_floor = U.ray_plane_hit(origin, dirs, 2, 0.0)
back_pts, t_back = U.ray_plane_hit(origin, dirs, 1, 5.592)
clear = (glass > 1.05) & (mirror > 1.05)
spot = clear & (np.linalg.norm(floor_pts - np.array(caustic.CAUSTIC_CENTRE), axis=-1) < 0.3)
back = U.erode(clear & (t_back < t_floor) & (np.abs(back_pts[..., 0]) < 2.0), 2)
U.check(spot.sum() >= 8 and back.sum() >= 50, f"regions too small: spot {spot.sum()}, "
        f"back wall {back.sum()}")
spot_ratio = composite[spot].mean(axis=0) / combined[spot].mean(axis=0)
back_ratio = composite[back].mean(axis=0) / combined[back].mean(axis=0)
U.log(f"composite / Combined: caustic spot {spot_ratio.round(3)} ({int(spot.sum())} px), back "
      f"wall {back_ratio.round(3)} ({int(back.sum())} px)")
if not (spot_ratio > 1.5).all():
    checks.fail(f"the caustic spot is not brighter by > 50 % in the composite: {spot_ratio}")
if not back_ratio[2] < 1.0:
    checks.fail(f"the back wall's blue is not darker in the composite: {back_ratio}")
checks.finish(separator="\n")
U.log("passed")
