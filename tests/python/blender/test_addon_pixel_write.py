"""The fast pixel write into a real RenderPass (its pointer path) against the
`rect = ndarray` path. With `-- --timing` at 1920 x 1080, five times each, and the
times printed on a STRATA_TIMING line."""
import time

import bpy
import numpy as np
from mathutils import Matrix

from harness import (AddonTestCase, add_camera, check, core, reset, saved_render_result, section,
                     timing)


class _PixelWriteEngine(bpy.types.RenderEngine):
    """Renders a small core scene and writes it into its RenderResult through one
    path ('pointer' or 'rect', from `mode`), timing the write. The caller verifies
    what Blender ended up with by saving the Render Result."""
    bl_idname = 'STRATA_PIXEL_WRITE_CHECK'
    bl_label = "Strata pixel write check"
    mode = 'pointer'
    repeats = 1
    outcome = {}

    def render(self, depsgraph):
        scene = depsgraph.scene_eval
        w, h = scene.render.resolution_x, scene.render.resolution_y
        # A lit quad seen at an angle: every pixel differs, so a misplaced or
        # flipped copy cannot pass the comparison.
        desc = core.SceneDesc()
        quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
        mesh = desc.add_mesh("quad", quad, np.array([0, 1, 2, 0, 2, 3], np.int32))
        desc.add_instance("quad", mesh, Matrix.Rotation(0.4, 4, 'X') @ Matrix.Rotation(0.3, 4, 'Y'))
        desc.add_light("lamp", 'POINT', Matrix.Translation((0.5, 0.3, 1.0)), (50.0, 40.0, 30.0))
        desc.set_camera(projection='PERSP', matrix=Matrix.Translation((0, 0, 4)),
                        half_width=0.2, half_height=0.2 * h / w)
        desc.set_world(background=(0.25, 0.5, 0.75))
        session = core.Session(desc, core.RenderSettings(samples=1), core.FilmDesc(w, h))
        session.start()
        session.wait(120.0)
        out = _PixelWriteEngine.outcome
        out.clear()
        out["expected"] = session.read_pass("Combined")
        result = self.begin_result(0, 0, w, h, layer=depsgraph.view_layer.name)
        try:
            rpass = result.layers[0].passes.find_by_name("Combined", "")
            # A header that is off by a few bytes must be refused.
            out["shifted"] = session.write_render_pass("Combined", rpass.as_pointer() + 8, w, h, 4)
            # The first write touches freshly allocated pages; later ones show the
            # copy itself. Both are reported.
            out["seconds"] = []
            for _ in range(_PixelWriteEngine.repeats):
                t0 = time.perf_counter()
                if _PixelWriteEngine.mode == 'pointer':
                    out["accepted"] = session.write_render_pass("Combined", rpass.as_pointer(), w, h, 4)
                else:
                    rpass.rect = session.read_pass("Combined").reshape(-1, 4)
                    out["accepted"] = True
                out["seconds"].append(time.perf_counter() - t0)
        finally:
            self.end_result(result)


class PixelWriteTest(AddonTestCase):
    """Pixels written into Blender's own RenderPass."""

    def test_pointer_and_rect_paths(self):
        """Both paths write exactly the session's pixels (read back from the saved Render
        Result); Blender's RenderPass is accepted, an address 8 bytes off refused.
        """
        timing_run = timing()
        width, height = (1920, 1080) if timing_run else (320, 180)
        section(f"pixel write into a real {width}x{height} RenderPass")
        bpy.utils.register_class(_PixelWriteEngine)
        try:
            scene = reset()
            scene.render.engine = _PixelWriteEngine.bl_idname
            scene.render.resolution_x, scene.render.resolution_y = width, height
            add_camera(scene)
            times = {}
            _PixelWriteEngine.repeats = 5 if timing_run else 1
            for mode in ('pointer', 'rect'):
                _PixelWriteEngine.mode = mode
                bpy.ops.render.render()
                out = _PixelWriteEngine.outcome
                check(out.get("accepted"), f"{mode}: Blender's own RenderPass must be accepted")
                check(out.get("shifted") is False, f"{mode}: a shifted address must be refused")
                saved = saved_render_result(scene)
                check(np.array_equal(saved, out["expected"]),
                      f"{mode}: the saved Render Result differs from the session's pixels "
                      f"(max |diff| {np.abs(saved - out['expected']).max():.3g})")
                times[mode] = out["seconds"]
            def ms(t):
                return f"first {t[0] * 1e3:.1f} ms, best {min(t) * 1e3:.1f} ms of {len(t)}"
            line = (f"{width}x{height} RGBA Combined: pointer path {ms(times['pointer'])}; "
                    f"rect = ndarray path {ms(times['rect'])}")
            print("  " + line, flush=True)
            if timing_run:
                print("STRATA_TIMING " + line, flush=True)
        finally:
            bpy.utils.unregister_class(_PixelWriteEngine)
