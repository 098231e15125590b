"""Per-object render settings Strata reads from Blender.

Shadow catcher: Object > Visibility > Mask > Shadow Catcher, for meshes and lamps (a
lamp so marked lights the catcher as it would look without the other objects, the
divisor of the Shadow Catcher pass); an instance is a catcher when it or the object
that instances it is, as in Cycles.

Holdout: the object's own mask (Object > Visibility > Mask > Holdout) or its
collection's Holdout in the view layer; a collection's Indirect Only hides its objects
from the camera, as in Cycles.

Ray visibility: Blender's own Object > Visibility > Ray Visibility flags
(`visible_camera`, `visible_diffuse`, ...), for meshes and lamps alike. An instance
(particles, collection instances) is seen only by the rays both it and the object
that instances it are visible to, as in Cycles.

Shadow terminator: Strata reads Cycles' own per-object settings
(`object.cycles.shadow_terminator_geometry_offset` and `shadow_terminator_offset`,
Object > Shading > Shadow Terminator), so a file tuned in Cycles looks the same in
Strata and a user keeps one setting per object whichever engine renders. When the
Cycles add-on is disabled those properties do not exist and Cycles' defaults apply."""

# Cycles 3.4's defaults (intern/cycles/blender/addon/properties.py).
GEOMETRY_OFFSET_DEFAULT = 0.1
SHADING_OFFSET_DEFAULT = 0.0


def shadow_terminator(ob):
    """add_instance's shadow_terminator_* keyword arguments for object `ob`."""
    settings = getattr(ob.original, "cycles", None)
    geometry = getattr(settings, "shadow_terminator_geometry_offset", GEOMETRY_OFFSET_DEFAULT)
    shading = getattr(settings, "shadow_terminator_offset", SHADING_OFFSET_DEFAULT)
    return dict(shadow_terminator_geometry_offset=float(geometry), shadow_terminator_offset=float(shading))


RAY_VISIBILITY = ("visible_camera", "visible_diffuse", "visible_glossy", "visible_transmission",
                  "visible_volume_scatter", "visible_shadow")


def ray_visibility(ob, parent=None, flags=RAY_VISIBILITY):
    """The visible_* keyword arguments of add_instance / add_light for object `ob`
    (instanced by `parent`, or None)."""
    return {flag: bool(getattr(ob, flag)) and (parent is None or bool(getattr(parent, flag))) for flag in flags}


def is_shadow_catcher(ob, parent=None):
    """The is_shadow_catcher argument of add_instance / add_light for `ob`."""
    return bool(ob.is_shadow_catcher) or (parent is not None and bool(parent.is_shadow_catcher))


def _in_layer(ob, view_layer, getter):
    """Object.holdout_get / indirect_only_get on the original for `view_layer`; False
    for an object that is not in it (an instance's source)."""
    try:
        return bool(getattr(ob.original, getter)(view_layer=view_layer))
    except (RuntimeError, TypeError, ValueError):
        return False


def holdout_and_indirect_only(ob, view_layer):
    """(is_holdout, indirect_only) of `ob` in `view_layer`: its own Holdout mask, or its
    collection's Holdout / Indirect Only in the view layer (Cycles reads the same)."""
    holdout = bool(ob.is_holdout) or _in_layer(ob, view_layer, "holdout_get")
    return holdout, _in_layer(ob, view_layer, "indirect_only_get")
