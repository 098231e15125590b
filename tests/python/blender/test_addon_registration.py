"""Registration: scene.strata defaults and their way into the core's render
settings, the add-on's panels, the COMPAT_ENGINES of Blender's own panels, and
unregistering and registering again."""
import math

import bpy

import strata.engine as strata_engine

from harness import AddonTestCase, check, reset, section


class RegistrationTest(AddonTestCase):
    """The add-on's settings and panels."""

    def test_settings_panels_compat_engines(self):
        """scene.strata defaults; threads, filter, samples, seed, shading normals, normal
        map mode and watertight intersection reach the core; Strata's panels are
        registered, Blender's are shown or not; disable removes STRATA and scene.strata,
        enable brings them back.
        """
        section("settings, panels and COMPAT_ENGINES")
        import addon_utils
        scene = reset()
        s = scene.strata
        defaults = (s.samples, s.seed, s.time_limit, s.max_bounces, s.diffuse_bounces,
                    s.glossy_bounces, s.transmission_bounces, s.pixel_filter_type)
        check(defaults == (128, 0, 0.0, 12, 4, 4, 12, 'BLACKMAN_HARRIS') and
              math.isclose(s.filter_width, 1.5), f"scene.strata defaults {defaults}, {s.filter_width}")
        r = scene.render
        r.threads_mode = 'FIXED'
        r.threads = 3
        s.pixel_filter_type, s.filter_width, s.samples, s.seed = 'GAUSSIAN', 2.5, 9, 4
        settings = strata_engine.render_settings(scene)
        check((settings.threads, settings.filter, settings.filter_width, settings.samples, settings.seed)
              == (3, 'GAUSSIAN', 2.5, 9, 4), f"render settings from the scene: {settings!r}")
        r.threads_mode = 'AUTO'
        check(strata_engine.render_settings(scene).threads == 0, "AUTO threads must map to 0")
        check(not s.use_consistent_normals and
              strata_engine.render_settings(scene).shading_normals == 'VALID_REFLECTION',
              "smooth normals are bent as Cycles bends them by default")
        s.use_consistent_normals = True
        check(strata_engine.render_settings(scene).shading_normals == 'CONSISTENT',
              "scene.strata.use_consistent_normals = True must reach the core")
        check(s.normal_map_mode == 'CYCLES' and strata_engine.render_settings(scene).normal_map_mode == 'CYCLES',
              "normal maps shade as Cycles' by default")
        s.normal_map_mode = 'MICROFACET'
        check(strata_engine.render_settings(scene).normal_map_mode == 'MICROFACET',
              "scene.strata.normal_map_mode = 'MICROFACET' must reach the core")
        s.normal_map_mode = 'CYCLES'
        check(not s.watertight_intersection and not strata_engine.render_settings(scene).watertight_intersection,
              "ray queries use Embree's triangles by default")
        s.watertight_intersection = True
        check(strata_engine.render_settings(scene).watertight_intersection,
              "scene.strata.watertight_intersection = True must reach the core")
        s.watertight_intersection = False
        for name in ("STRATA_RENDER_PT_sampling", "STRATA_RENDER_PT_light_paths_max_bounces",
                     "STRATA_RENDER_PT_film", "STRATA_LIGHT_PT_light", "STRATA_LIGHT_PT_spot",
                     "STRATA_MATERIAL_PT_surface", "STRATA_WORLD_PT_surface"):
            check(hasattr(bpy.types, name), f"panel {name} not registered")
        shown = ("DATA_PT_lens", "DATA_PT_camera_dof", "DATA_PT_camera_dof_aperture",
                 "EEVEE_MATERIAL_PT_context_material", "DATA_PT_context_light", "WORLD_PT_context_world",
                 "RENDER_PT_format", "RENDER_PT_output", "DATA_PT_normals",
                 "DATA_PT_uv_texture", "RENDER_PT_color_management")
        for name in shown:
            panel = getattr(bpy.types, name, None)
            check("STRATA" in getattr(panel, "COMPAT_ENGINES", ()), f"{name} must be shown for Strata")
        for name in ("DATA_PT_light", "NODE_DATA_PT_light", "DATA_PT_preview", "DATA_PT_EEVEE_light"):
            check('STRATA' not in getattr(bpy.types, name).COMPAT_ENGINES, f"{name} must not be shown")
        addon_utils.disable("strata")
        check('STRATA' not in bpy.types.DATA_PT_lens.COMPAT_ENGINES, "unregister must remove STRATA")
        check(not hasattr(bpy.types.Scene, "strata"), "unregister must remove scene.strata")
        addon_utils.enable("strata")
        check('STRATA' in bpy.types.DATA_PT_lens.COMPAT_ENGINES and hasattr(bpy.types.Scene, "strata"),
              "re-enabling must register again")
