"""View layer properties: the passes a layer produces. Cycles-compatible light and
data passes (Blender's own toggles), Strata's path-class passes and user light path
expressions, each checked as it is typed."""
import bpy

from .. import engine
from .base import StrataPanel


class StrataViewLayerPanel(StrataPanel):
    bl_context = "view_layer"


class STRATA_VIEWLAYER_PT_passes(StrataViewLayerPanel, bpy.types.Panel):
    bl_label = "Passes"

    def draw(self, context):
        pass


class STRATA_VIEWLAYER_PT_passes_data(StrataViewLayerPanel, bpy.types.Panel):
    bl_label = "Data"
    bl_parent_id = "STRATA_VIEWLAYER_PT_passes"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        view_layer = context.view_layer
        col = layout.column(heading="Include", align=True)
        col.prop(view_layer, "use_pass_z")
        col.prop(view_layer, "use_pass_normal")
        col.prop(view_layer, "use_pass_uv")
        col = layout.column(heading="Indexes", align=True)
        col.prop(view_layer, "use_pass_object_index")
        col.prop(view_layer, "use_pass_material_index")
        layout.prop(view_layer.strata, "use_pass_denoising_data")


class STRATA_VIEWLAYER_PT_passes_light(StrataViewLayerPanel, bpy.types.Panel):
    bl_label = "Light"
    bl_parent_id = "STRATA_VIEWLAYER_PT_passes"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        view_layer = context.view_layer
        for heading, kind in (("Diffuse", "diffuse"), ("Glossy", "glossy"),
                              ("Transmission", "transmission")):
            col = layout.column(heading=heading, align=True)
            col.prop(view_layer, f"use_pass_{kind}_direct", text="Direct")
            col.prop(view_layer, f"use_pass_{kind}_indirect", text="Indirect")
            col.prop(view_layer, f"use_pass_{kind}_color", text="Color")
        col = layout.column(heading="Other", align=True)
        col.prop(view_layer, "use_pass_emit", text="Emission")
        col.prop(view_layer, "use_pass_environment")
        cycles_layer = getattr(view_layer, "cycles", None)  # Cycles' own toggle (engine.list_passes)
        if cycles_layer is not None:
            col.prop(cycles_layer, "use_pass_shadow_catcher")


class STRATA_VIEWLAYER_PT_passes_path_classes(StrataViewLayerPanel, bpy.types.Panel):
    bl_label = "Path Classes"
    bl_parent_id = "STRATA_VIEWLAYER_PT_passes"

    def draw_header(self, context):
        self.layout.prop(context.view_layer.strata, "use_pass_path_classes", text="")

    def draw(self, context):
        layout = self.layout
        layout.active = context.view_layer.strata.use_pass_path_classes
        col = layout.column(align=True)
        for name, expression, meaning in engine.default_path_passes():
            row = col.row()
            row.label(text=name)
            row.label(text=expression)
        layout.label(text="The path-class passes sum to Combined.", icon='INFO')


class STRATA_UL_light_path_passes(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_property, index):
        row = layout.row(align=True)
        row.prop(item, "use", text="")
        row.prop(item, "name", text="", emboss=False)
        ok, _, _ = engine.check_light_path_expression(item.expression)
        row.label(text="", icon='NONE' if ok else 'ERROR')


class STRATA_VIEWLAYER_PT_passes_light_paths(StrataViewLayerPanel, bpy.types.Panel):
    bl_label = "Light Path Expressions"
    bl_parent_id = "STRATA_VIEWLAYER_PT_passes"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        settings = context.view_layer.strata
        row = layout.row()
        row.template_list("STRATA_UL_light_path_passes", "", settings, "light_path_passes",
                          settings, "active_light_path_pass", rows=3)
        col = row.column(align=True)
        col.operator("strata.light_path_pass_add", icon='ADD', text="")
        col.operator("strata.light_path_pass_remove", icon='REMOVE', text="")
        index = settings.active_light_path_pass
        if 0 <= index < len(settings.light_path_passes):
            item = settings.light_path_passes[index]
            layout.prop(item, "expression")
            ok, message, _ = engine.check_light_path_expression(item.expression)
            if not ok:  # the message gives the position where there is one
                layout.label(text=message, icon='ERROR')


classes = (
    STRATA_VIEWLAYER_PT_passes,
    STRATA_VIEWLAYER_PT_passes_data,
    STRATA_VIEWLAYER_PT_passes_light,
    STRATA_VIEWLAYER_PT_passes_path_classes,
    STRATA_UL_light_path_passes,
    STRATA_VIEWLAYER_PT_passes_light_paths,
)
