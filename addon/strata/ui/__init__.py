"""Panels: Strata's own (render settings, light, material and world surface) and
Blender's built-in panels made visible for Strata through COMPAT_ENGINES."""
import bpy

from . import compat, light, material, object, render, view_layer, world

_modules = (render, light, material, world, view_layer, object)


def register():
    for module in _modules:
        for cls in module.classes:
            bpy.utils.register_class(cls)
    compat.register()


def unregister():
    compat.unregister()
    for module in reversed(_modules):
        for cls in reversed(module.classes):
            bpy.utils.unregister_class(cls)
