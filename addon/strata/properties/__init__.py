"""Strata's settings stored in Blender data: one module per Blender data type."""
from . import scene, view_layer

_modules = (scene, view_layer)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
