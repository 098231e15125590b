"""Operators of Strata's panels: adding and removing light path expression passes."""
import bpy


class STRATA_OT_light_path_pass_add(bpy.types.Operator):
    """Add a pass holding the light of the paths a light path expression matches"""
    bl_idname = "strata.light_path_pass_add"
    bl_label = "Add Light Path Pass"
    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        settings = context.view_layer.strata
        item = settings.light_path_passes.add()
        taken = {p.name for p in settings.light_path_passes if p != item}
        base, n = "Light Path", 1
        item.name = base
        while item.name in taken:
            n += 1
            item.name = f"{base}.{n:03d}"
        settings.active_light_path_pass = len(settings.light_path_passes) - 1
        context.view_layer.update_render_passes()
        return {'FINISHED'}


class STRATA_OT_light_path_pass_remove(bpy.types.Operator):
    """Remove the active light path expression pass"""
    bl_idname = "strata.light_path_pass_remove"
    bl_label = "Remove Light Path Pass"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return len(context.view_layer.strata.light_path_passes) > 0

    def execute(self, context):
        settings = context.view_layer.strata
        index = settings.active_light_path_pass
        if 0 <= index < len(settings.light_path_passes):
            settings.light_path_passes.remove(index)
            settings.active_light_path_pass = max(0, index - 1)
        context.view_layer.update_render_passes()
        return {'FINISHED'}


classes = (STRATA_OT_light_path_pass_add, STRATA_OT_light_path_pass_remove)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
