"""Object properties: ray visibility (Blender's own object flags, as Cycles shows
them) and the shadow terminator settings Strata reads (Cycles' own per-object
properties, export/object.py says why)."""
import bpy

from .base import StrataPanel


class STRATA_OBJECT_PT_shadow_terminator(StrataPanel, bpy.types.Panel):
    bl_label = "Shadow Terminator"
    bl_context = "object"
    bl_options = {'DEFAULT_CLOSED'}

    @classmethod
    def poll(cls, context):
        ob = getattr(context, "object", None)
        return ob is not None and ob.type != 'LIGHT' and super().poll(context)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        settings = getattr(context.object, "cycles", None)
        if settings is None:
            layout.label(text="Enable the Cycles add-on to edit these (defaults apply)", icon='INFO')
            return
        col = layout.column(align=True)
        col.prop(settings, "shadow_terminator_geometry_offset", text="Geometry Offset")
        col.prop(settings, "shadow_terminator_offset", text="Shading Offset")


class STRATA_OBJECT_PT_ray_visibility(StrataPanel, bpy.types.Panel):
    bl_label = "Ray Visibility"
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        ob = getattr(context, "object", None)
        return ob is not None and ob.type in {'MESH', 'CURVE', 'SURFACE', 'FONT', 'META', 'LIGHT'} and \
            super().poll(context)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        ob = context.object
        col = layout.column(heading="Ray Visibility", align=True)
        col.prop(ob, "visible_camera", text="Camera", toggle=False)
        col.prop(ob, "visible_diffuse", text="Diffuse", toggle=False)
        col.prop(ob, "visible_glossy", text="Glossy", toggle=False)
        col.prop(ob, "visible_transmission", text="Transmission", toggle=False)
        col.prop(ob, "visible_volume_scatter", text="Volume Scatter", toggle=False)
        if ob.type != 'LIGHT':
            col.prop(ob, "visible_shadow", text="Shadow", toggle=False)
        col = layout.column(heading="Mask", align=True)
        col.prop(ob, "is_shadow_catcher")
        if ob.type != 'LIGHT':
            col.prop(ob, "is_holdout")


classes = (
    STRATA_OBJECT_PT_ray_visibility,
    STRATA_OBJECT_PT_shadow_terminator,
)
