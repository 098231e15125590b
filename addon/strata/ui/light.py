"""Light properties: everything Strata reads from a lamp (type, colour, power, and
radius, sun angle, area shape and size, spot size and blend). Blender's own light
panels are EEVEE- or Cycles-only, or show the type alone."""
import bpy

from .base import StrataPanel


class StrataLightPanel(StrataPanel):
    bl_context = "data"

    @classmethod
    def poll(cls, context):
        return context.light is not None and super().poll(context)


class STRATA_LIGHT_PT_light(StrataLightPanel, bpy.types.Panel):
    bl_label = "Light"

    def draw(self, context):
        layout = self.layout
        light = context.light
        layout.row().prop(light, "type", expand=True)
        layout.use_property_split = True
        col = layout.column()
        col.prop(light, "color")
        col.prop(light, "energy")
        col.separator()
        if light.type in {'POINT', 'SPOT'}:
            col.prop(light, "shadow_soft_size", text="Radius")
        elif light.type == 'SUN':
            col.prop(light, "angle")
        elif light.type == 'AREA':
            col.prop(light, "shape")
            sub = col.column(align=True)
            if light.shape in {'SQUARE', 'DISK'}:
                sub.prop(light, "size")
            else:
                sub.prop(light, "size", text="Size X")
                sub.prop(light, "size_y", text="Y")


class STRATA_LIGHT_PT_spot(StrataLightPanel, bpy.types.Panel):
    bl_label = "Spot Shape"
    bl_parent_id = "STRATA_LIGHT_PT_light"

    @classmethod
    def poll(cls, context):
        return super().poll(context) and context.light.type == 'SPOT'

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        light = context.light
        col = layout.column()
        col.prop(light, "spot_size", text="Size")
        col.prop(light, "spot_blend", text="Blend", slider=True)
        col.prop(light, "show_cone")


class STRATA_LIGHT_PT_settings(StrataLightPanel, bpy.types.Panel):
    """Cycles' own per-light settings (export/light.py says why)."""
    bl_label = "Settings"
    bl_parent_id = "STRATA_LIGHT_PT_light"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        settings = getattr(context.light, "cycles", None)
        if settings is None:
            layout.label(text="Enable the Cycles add-on to edit these (defaults apply)", icon='INFO')
            return
        col = layout.column()
        col.prop(settings, "max_bounces")
        col.prop(settings, "cast_shadow")
        col.prop(settings, "use_multiple_importance_sampling", text="Multiple Importance")


classes = (
    STRATA_LIGHT_PT_light,
    STRATA_LIGHT_PT_settings,
    STRATA_LIGHT_PT_spot,
)
