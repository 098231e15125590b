"""Esc during a render keeps the partial image and ends the result."""
import sys
import time

import bpy

from harness import AddonTestCase, add_camera, check, reset, section


class CancelTest(AddonTestCase):
    """Cancelling a render."""

    def test_esc_keeps_partial_image(self):
        """Esc 2 s into a long render: the operator finishes within 10 s, the last write
        is the cancelled partial image, and previews were written before it.
        """
        section("Esc keeps the partial image and ends the result")
        # Registration (run before this by run.py) disables and enables the add-on
        # again: use the registered class and its module.
        engine_class = next(c for c in bpy.types.RenderEngine.__subclasses__()
                            if getattr(c, "bl_idname", "") == 'STRATA' and c.is_registered)
        live_engine = sys.modules[engine_class.__module__.rsplit(".", 1)[0] + ".engine"]
        scene = reset()
        add_camera(scene)
        bpy.ops.mesh.primitive_cube_add()
        scene.strata.samples = 1 << 20
        scene.strata.time_limit = 30.0  # a broken cancel fails the check instead of hanging
        scene.render.resolution_x, scene.render.resolution_y = 64, 48
        started = time.monotonic()
        esc_after = 2.0  # > the preview interval, so one preview happens first

        class EscLater:
            """Stands in for the RenderEngine (RNA methods cannot be patched): Esc
            is 'pressed' `esc_after` seconds into the render."""

            def __init__(self, engine):
                self._engine = engine

            def test_break(self):
                return time.monotonic() - started > esc_after

            def __getattr__(self, name):
                return getattr(self._engine, name)

        written = []
        original_run, original_write = live_engine._run, live_engine.write_passes

        def run(engine, depsgraph, region, result):
            original_run(EscLater(engine), depsgraph, region, result)

        def write(session, result, region):
            written.append(session.progress())
            return original_write(session, result, region)

        # Previews as in the UI: every write before the final one is a preview.
        original_previews = live_engine._show_previews
        live_engine._show_previews = lambda: True
        live_engine._run, live_engine.write_passes = run, write
        try:
            result = bpy.ops.render.render()
        finally:
            live_engine._run, live_engine.write_passes = original_run, original_write
            live_engine._show_previews = original_previews
        elapsed = time.monotonic() - started
        if written:
            print(f"  stopped {elapsed - esc_after:.2f} s after Esc with {written[-1].samples_done} "
                  f"samples; {len(written)} writes (previews + final)")
        check(result == {'FINISHED'}, f"a cancelled render must finish normally, got {result}")
        check(elapsed < 10.0, f"Esc must stop the render quickly (took {elapsed:.1f} s)")
        check(written and written[-1].cancelled and 0 < written[-1].samples_done < (1 << 20),
              f"the partial image must be written: {written[-1] if written else None}")
        check(len(written) >= 2 and not written[0].finished,
              f"previews must be written while rendering ({len(written)} writes)")
