"""Render properties: sampling, light paths, film (pixel filter), performance."""
import bpy

from .base import StrataPanel


class StrataRenderPanel(StrataPanel):
    bl_context = "render"


class STRATA_RENDER_PT_sampling(StrataRenderPanel, bpy.types.Panel):
    bl_label = "Sampling"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        settings = context.scene.strata
        col = layout.column()
        col.prop(settings, "samples")
        col.prop(settings, "time_limit")
        col.prop(settings, "seed")
        col = layout.column(heading="Adaptive Sampling")
        col.prop(settings, "use_adaptive_sampling", text="")
        sub = col.column()
        sub.active = settings.use_adaptive_sampling
        sub.prop(settings, "adaptive_threshold")
        sub.prop(settings, "adaptive_min_samples")
        col = layout.column(heading="Lights")
        col.prop(settings, "light_sampling")
        col = layout.column(heading="Shading")
        col.prop(settings, "use_consistent_normals")
        col.prop(settings, "normal_map_mode")
        col = layout.column(heading="Geometry")
        col.prop(settings, "watertight_intersection")


class STRATA_RENDER_PT_light_paths(StrataRenderPanel, bpy.types.Panel):
    bl_label = "Light Paths"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        pass


class STRATA_RENDER_PT_light_paths_max_bounces(StrataRenderPanel, bpy.types.Panel):
    bl_label = "Max Bounces"
    bl_parent_id = "STRATA_RENDER_PT_light_paths"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        settings = context.scene.strata
        col = layout.column(align=True)
        col.prop(settings, "max_bounces", text="Total")
        col = layout.column(align=True)
        col.prop(settings, "diffuse_bounces", text="Diffuse")
        col.prop(settings, "glossy_bounces", text="Glossy")
        col.prop(settings, "transmission_bounces", text="Transmission")
        col = layout.column(align=True)
        col.prop(settings, "transparent_max_bounces", text="Transparent")


class STRATA_RENDER_PT_light_paths_caustics(StrataRenderPanel, bpy.types.Panel):
    bl_label = "Caustics"
    bl_parent_id = "STRATA_RENDER_PT_light_paths"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(context.scene.strata, "blur_glossy")


class STRATA_RENDER_PT_film(StrataRenderPanel, bpy.types.Panel):
    bl_label = "Film"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        settings = context.scene.strata
        col = layout.column()
        col.prop(settings, "pixel_filter_type", text="Pixel Filter")
        sub = col.column()
        sub.active = settings.pixel_filter_type != 'BOX'
        sub.prop(settings, "filter_width", text="Width")
        col.prop(context.scene.render, "film_transparent", text="Transparent")
        sub = col.column(heading="Transparent Glass")
        sub.active = context.scene.render.film_transparent
        sub.prop(settings, "film_transparent_glass", text="")
        sub = col.column()
        sub.active = context.scene.render.film_transparent and settings.film_transparent_glass
        sub.prop(settings, "film_transparent_roughness", text="Roughness Threshold")


class STRATA_RENDER_PT_performance(StrataRenderPanel, bpy.types.Panel):
    bl_label = "Performance"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        rd = context.scene.render
        col = layout.column()
        col.prop(rd, "threads_mode")
        sub = col.column(align=True)
        sub.enabled = rd.threads_mode == 'FIXED'
        sub.prop(rd, "threads")


classes = (
    STRATA_RENDER_PT_sampling,
    STRATA_RENDER_PT_light_paths,
    STRATA_RENDER_PT_light_paths_max_bounces,
    STRATA_RENDER_PT_light_paths_caustics,
    STRATA_RENDER_PT_film,
    STRATA_RENDER_PT_performance,
)
