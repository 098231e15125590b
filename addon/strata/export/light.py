"""Lamp export: Blender's point, spot, sun and area lights with their Cycles 3.4
parameters. Power is colour x energy (W, or W/m^2 for a sun); the core converts it
to radiance as Cycles does and applies the object's scale to area sizes, so the
matrix goes over unchanged. Lights emit along -Z of their matrix.

Cast Shadow, Multiple Importance and Max Bounces are Cycles' own per-light settings
(`light.cycles.*`, Light > Settings in Cycles), read as the shadow terminator is
(export/object.py): a file lit in Cycles lights the same in Strata; without the Cycles
add-on Cycles' defaults apply."""
from .common import ExportError, matrix_rows, rgb

# Cycles 3.4's defaults (intern/cycles/blender/addon/properties.py).
CYCLES_LIGHT_DEFAULTS = {"cast_shadow": True, "use_multiple_importance_sampling": True, "max_bounces": 1024}


def cycles_light_settings(light):
    """add_light's cast_shadow, use_multiple_importance_sampling and max_bounces."""
    settings = getattr(light.original, "cycles", None)
    return {key: type(default)(getattr(settings, key, default)) for key, default in CYCLES_LIGHT_DEFAULTS.items()}


def export_light(scene_desc, name, light, matrix, warn, visibility):
    """Adds one lamp; `matrix` is the instance's matrix_world (copied by the caller),
    `visibility` its visible_* flags (export/object.py)."""
    energy = float(light.energy)
    if energy < 0.0:
        warn(f"light '{name}': negative power is not supported; light skipped")
        return
    if light.use_nodes:
        warn(f"light '{name}': light node trees are not supported yet; using colour x power")
    power = tuple(c * energy for c in rgb(light.color))
    kwargs = {}
    if light.type in {'POINT', 'SPOT'}:
        kwargs["radius"] = float(light.shadow_soft_size)
    if light.type == 'SPOT':
        kwargs["spot_size"] = float(light.spot_size)
        kwargs["spot_blend"] = float(light.spot_blend)
    elif light.type == 'SUN':
        kwargs["angle"] = float(light.angle)
    elif light.type == 'AREA':
        kwargs["shape"] = light.shape
        kwargs["size_x"] = float(light.size)
        # SQUARE and DISK use `size` for both axes, as Blender draws them.
        kwargs["size_y"] = float(light.size_y if light.shape in {'RECTANGLE', 'ELLIPSE'} else light.size)
    kwargs.update(visibility)
    kwargs.update(cycles_light_settings(light))
    try:
        scene_desc.add_light(name, light.type, matrix_rows(matrix), power, **kwargs)
    except (TypeError, ValueError) as exc:
        raise ExportError(f"light object '{name}': {exc}") from exc
