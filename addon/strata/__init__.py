"""Strata: a physically based path tracer for Blender.

Manifest and RenderEngine; each callback forwards to engine.py in one line."""

bl_info = {
    "name": "Strata",
    "author": "Strata developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Render > Render Engine",
    "description": "Physically based path tracer with light passes split by path class",
    "category": "Render",
}

if "bpy" in locals():  # "Reload Scripts": reload the submodules too
    import importlib
    for _name in ("engine", "operators", "properties", "ui"):
        if _name in locals():
            importlib.reload(locals()[_name])

import bpy

from . import engine, operators, properties, ui


class StrataRenderEngine(bpy.types.RenderEngine):
    bl_idname = 'STRATA'
    bl_label = "Strata"
    bl_use_preview = False
    bl_use_shading_nodes_custom = False

    def render(self, depsgraph):
        engine.render(self, depsgraph)

    def update_render_passes(self, scene=None, renderlayer=None):
        engine.register_passes(self, scene, renderlayer)


def register():
    properties.register()
    operators.register()
    ui.register()
    bpy.utils.register_class(StrataRenderEngine)
    if engine.import_error():
        print(engine.import_error())


def unregister():
    bpy.utils.unregister_class(StrataRenderEngine)
    ui.unregister()
    operators.unregister()
    properties.unregister()
