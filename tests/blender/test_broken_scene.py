"""A scene Strata cannot render fails the render job with a message naming the object.

The test builds two files in a temporary folder from the Cornell box (32 x 32,
4 samples): broken.blend adds a mesh object "NaNLocationObject" whose location is
NaN (Blender keeps it; a NaN vertex is only a warning, test_hard_degenerate.py), and
control.blend is the same without it. Each is rendered in a fresh Blender, as a user
or farm would: `blender -b --factory-startup --addons strata FILE -E STRATA
-o OUT -f 1`. The control must exit 0 and write its frame (so a failure of the
broken file is caused by the NaN, not by the set-up); the broken file must exit
non-zero, write no frame, and name "NaNLocationObject" in its output.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_broken_scene.py
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

OBJECT_NAME = "NaNLocationObject"

U.require_strata()
scene = U.open_cornell()
U.matched_settings.apply(scene, samples=4, seed=0, resolution=(32, 32), threads=2)
scene.render.image_settings.file_format = 'PNG'
control = U.tmp_path("control.blend")
U.save_blend(control)

U.add_nan_location_object(scene, OBJECT_NAME)
broken = U.tmp_path("broken.blend")
U.save_blend(broken)


def render_file(path, out_name):
    out = U.tmp_path(out_name + "_")
    rc, output = U.blender_subprocess(["--factory-startup", "--addons", "strata", path,
                                       "-E", "STRATA", "-o", out + "#", "-f", "1"])
    written = os.path.exists(out + "1.png")
    U.log(f"{os.path.basename(path)}: exit status {rc}, frame written: {written}")
    return rc, output, written


rc, output, written = render_file(control, "control")
U.check(rc == 0 and written, f"the control file did not render (exit {rc}):\n{output[-3000:]}")

rc, output, written = render_file(broken, "broken")
lines = [line for line in output.splitlines() if OBJECT_NAME in line]
U.log("lines naming the object: " + (" | ".join(lines) if lines else "none"))
U.check(rc != 0, f"rendering the broken file exited with status 0:\n{output[-3000:]}")
U.check(not written, "the broken file wrote a frame")
U.check(lines, f"the output does not name {OBJECT_NAME!r}:\n{output[-3000:]}")
U.log("passed")
