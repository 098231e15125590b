"""Object properties: the shadow terminator settings Strata reads (Cycles' own
per-object properties, export/object.py says why)."""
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


classes = (
    STRATA_OBJECT_PT_shadow_terminator,
)
