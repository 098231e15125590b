"""Strata's settings stored in Blender data: one module per Blender data type."""
from . import scene

_modules = (scene,)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
