"""A file saved with Strata as its engine renders with Strata under a plain
`blender -b FILE -f 1`, as a render farm (Flamenco) runs it: no -E, no script.

The test saves pbrt-v4's point-light furnace (strata_test_utils.build_furnace_point,
2 diffuse bounces, analytic value 0.875) with engine STRATA, its output path and
format (32-bit EXR) in the file, into a temporary folder, then runs
`blender -b --factory-startup --addons strata FILE -f 1` in a fresh process
(--addons stands for the preferences that scripts/setup.sh saves; the test must
not depend on the user's preferences). The process must exit 0 without Blender's
"Engine 'STRATA' not available" fallback warning, and the frame it writes must
have the analytic mean within 1 %, which only a correct path tracer gives (Blender's
fallback, EEVEE, would not).

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_plain_render.py
"""
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
scene = U.build_furnace_point()
U.matched_settings.apply(scene, samples=32, seed=0, resolution=(32, 32), threads=2,
                         filter_type='BOX', filter_width=1.0,
                         bounces=dict(max_bounces=2, diffuse_bounces=2, glossy_bounces=2,
                                      transmission_bounces=2))
scene.render.engine = 'STRATA'
settings = scene.render.image_settings
settings.file_format = 'OPEN_EXR'
settings.color_depth = '32'
settings.color_mode = 'RGBA'
out = U.tmp_path("plain_")
scene.render.filepath = out + "#"
scene.render.use_file_extension = True
path = U.tmp_path("plain.blend")
U.save_blend(path)

rc, output = U.blender_subprocess(["--factory-startup", "--addons", "strata", path,
                                   "-f", "1"])
frame = out + "1.exr"
U.log(f"exit status {rc}; frame written: {os.path.exists(frame)}")
U.check(rc == 0, f"the plain render exited with status {rc}:\n{output[-3000:]}")
U.check("not available" not in output,
        f"Blender did not find the STRATA engine:\n{output[-3000:]}")
U.check(os.path.exists(frame), f"the plain render wrote no {frame}:\n{output[-3000:]}")
a = U.read_image(frame)
U.check_finite(a, f"the plain render's frame {frame}")
mean = float(U.rgb(a).mean())
expected = U.furnace_point_expected(2)
U.log(f"frame mean {mean:.5f}, analytic {expected:.5f}")
U.check(abs(mean / expected - 1.0) < 0.01,
        f"the plain render's mean {mean:.5f} is not the analytic {expected:.5f}: "
        "not rendered by Strata?")
U.log("passed")
