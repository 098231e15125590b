"""Blender's own panels shown for Strata, as other external engines do: every
built-in panel that supports the generic 'BLENDER_RENDER' engine, minus those Strata
replaces or that do not apply, plus a few EEVEE-only ones whose settings Strata
honours (material slots, depth of field). 'STRATA' is added to their COMPAT_ENGINES
on register and removed on unregister."""
import bpy

from .base import ENGINE

# Replaced by Strata's panels (ui/light.py) or meaningless for Strata.
_EXCLUDE = {
    'DATA_PT_light',          # type only: STRATA_LIGHT_PT_light shows everything
    'DATA_PT_area',           # in STRATA_LIGHT_PT_light
    'DATA_PT_falloff_curve',  # not a Cycles/Strata feature
    'DATA_PT_preview',        # no material/light previews yet (bl_use_preview False)
    'MATERIAL_PT_preview',
    'EEVEE_MATERIAL_PT_viewport_settings',
    'VIEWLAYER_PT_layer_passes',  # Strata's passes come from the engine
}

# EEVEE-only panels whose settings Strata uses.
_INCLUDE = {
    'EEVEE_MATERIAL_PT_context_material',  # material slots
    'DATA_PT_camera_dof',
    'DATA_PT_camera_dof_aperture',
}

_patched = []


def _panels():
    for panel in bpy.types.Panel.__subclasses__():
        if not panel.__module__.startswith("bl_ui."):
            continue
        engines = getattr(panel, "COMPAT_ENGINES", None)
        if engines is None:
            continue
        # The node editor's copies (space_node.node_panel) share their original's
        # COMPAT_ENGINES set, so they must follow the same decision.
        name = panel.__name__.removeprefix("NODE_")
        if name in _INCLUDE or ('BLENDER_RENDER' in engines and name not in _EXCLUDE):
            yield panel


def register():
    for panel in _panels():
        if ENGINE not in panel.COMPAT_ENGINES:
            panel.COMPAT_ENGINES.add(ENGINE)
            _patched.append(panel)


def unregister():
    for panel in _patched:
        panel.COMPAT_ENGINES.discard(ENGINE)
    _patched.clear()
