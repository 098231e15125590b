"""The render region (border, with and without crop) as the RenderEngine gets it."""
import bpy

import strata.engine as strata_engine

from harness import AddonTestCase, add_camera, check, reset, section


class RenderRegionTest(AddonTestCase):
    """The render job's region through bpy.ops.render.render."""

    def test_border_region(self):
        """A border at 37 % of 333 x 211, cropped or not, gives the engine the region
        72 x 51 at (15, 21) of 123 x 78, and Blender's result is that size.
        """
        section("render region through the RenderEngine")
        scene = reset()
        add_camera(scene)
        bpy.ops.mesh.primitive_cube_add()
        r = scene.render
        r.resolution_x, r.resolution_y, r.resolution_percentage = 333, 211, 37
        scene.strata.samples = 2
        seen = []
        original = strata_engine._run

        def spy(engine, depsgraph, region, result):
            seen.append(((region.full_width, region.full_height, region.x0, region.y0,
                          region.width, region.height), (result.resolution_x, result.resolution_y)))
            original(engine, depsgraph, region, result)

        strata_engine._run = spy
        try:
            for crop in (True, False):
                r.use_border, r.use_crop_to_border = True, crop
                r.border_min_x, r.border_max_x = 0.13, 0.71
                r.border_min_y, r.border_max_y = 0.27, 0.93
                seen.clear()
                result = bpy.ops.render.render()
                check(result == {'FINISHED'} and len(seen) == 1,
                      f"render with border (crop={crop}): {result}, engine ran {len(seen)} time(s)")
                if seen:
                    (fw, fh, x0, y0, w, h), got = seen[0]
                    check(got == (w, h), f"crop={crop}: Blender's result {got} vs region {w}x{h}")
                    check((fw, fh, x0, y0, w, h) == (123, 78, 15, 21, 72, 51),
                          f"crop={crop}: region {(fw, fh, x0, y0, w, h)}")
                    print(f"  crop={crop}: region {w}x{h} at ({x0}, {y0}) in {fw}x{fh}, result {got}")
        finally:
            strata_engine._run = original
