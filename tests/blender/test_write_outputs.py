"""scripts/write_outputs.py (what the README's render command runs) writes a
multilayer float EXR and a colour-managed PNG, and fails loudly.

1. `blender -b cornell.blend -E STRATA --python-expr <32 x 32, 8 samples>
   --python scripts/write_outputs.py -- PREFIX` exits 0 and writes PREFIX.exr, a
   multilayer EXR (channels named <ViewLayer>.<Pass>.<Channel>)
   with ViewLayer.Combined.{R,G,B,A} stored as 32-bit float, and PREFIX.png, 32 x 32,
   whose pixels are the view transform's output: not the linear values (Filmic
   lifts the dark walls: the PNG's mean over the image is more than 1.3 x the
   mean of the linear values clipped to [0, 1]).
2. The same command on a file the core rejects (an object at a NaN location) exits non-zero and
   writes neither file.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_write_outputs.py
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

SCRIPT = os.path.join(U.REPO, "scripts", "write_outputs.py")
SETUP = ("import bpy; s = bpy.context.scene; s.render.resolution_x = 32; "
         "s.render.resolution_y = 32; s.strata.samples = 8")


def run(blend, prefix):
    return U.blender_subprocess(["--factory-startup", "--addons", "strata", blend,
                                 "-E", "STRATA", "--python-exit-code", "1",
                                 "--python-expr", SETUP, "--python", SCRIPT, "--", prefix])


U.require_strata()
prefix = U.tmp_path("out/cornell")
rc, output = run(U.CORNELL, prefix)
U.check(rc == 0, f"write_outputs.py exited with status {rc}:\n{output[-3000:]}")
for ext in (".exr", ".png"):
    U.check(os.path.isfile(prefix + ext), f"{prefix + ext} was not written:\n{output[-3000:]}")

channels = U.exr_channels(prefix + ".exr")
U.log(f"EXR channels: {channels}")
for c in "RGBA":
    name = f"ViewLayer.Combined.{c}"
    U.check(channels.get(name) == 2, f"{name} missing or not 32-bit float: {channels}")
for layer, passes in U.exr_layers(prefix + ".exr").items():
    U.check_finite_passes(passes, f"{prefix}.exr layer {layer}")

png = U.read_image(prefix + ".png")   # bpy loads any format; 8-bit: stored values / 255
U.check(png.shape == (32, 32, 4), f"the PNG is {png.shape[1]}x{png.shape[0]}, not 32x32")
# The linear image, from a render of the same settings in this process.
scene = U.open_cornell()
U.matched_settings.apply(scene, samples=8, seed=scene.strata.seed, resolution=(32, 32))
linear, _ = U.render(scene, "STRATA")
lin_mean = float(np.clip(U.rgb(linear), 0, 1).mean())
png_mean = float(U.rgb(png).mean())
U.log(f"PNG mean {png_mean:.4f}, linear clipped mean {lin_mean:.4f}")
U.check(png_mean > 1.3 * lin_mean,
        f"the PNG does not look colour-managed: mean {png_mean:.4f} vs linear {lin_mean:.4f}")

broken = U.tmp_path("broken.blend")
U.add_nan_location_object(scene, "NaNLocationObject")
U.save_blend(broken)
bad_prefix = U.tmp_path("out/broken")
rc, output = run(broken, bad_prefix)
U.log(f"broken scene: exit status {rc}")
U.check(rc != 0, f"write_outputs.py exited 0 on a broken scene:\n{output[-3000:]}")
U.check(not os.path.exists(bad_prefix + ".exr") and not os.path.exists(bad_prefix + ".png"),
        "write_outputs.py wrote files for a failed render")
U.log("passed")
