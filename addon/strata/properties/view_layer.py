"""View layer settings, `view_layer.strata`: which of Strata's own passes a layer
produces (the default path-class passes, denoising data, and user light path
expressions). Cycles-compatible light and data passes use Blender's own
`view_layer.use_pass_*` toggles, as Cycles does. Passes live per view layer
because Blender registers them per layer."""
import bpy
from bpy.props import BoolProperty, CollectionProperty, IntProperty, PointerProperty, StringProperty


def _update_passes(self, context):
    # New compositor sockets and EXR layers follow the selection at once.
    view_layer = getattr(context, "view_layer", None)
    if view_layer is not None:
        view_layer.update_render_passes()


class StrataLightPathPass(bpy.types.PropertyGroup):
    name: StringProperty(
        name="Name",
        description="Pass name, as it appears in the compositor and in multilayer EXR files",
        default="Light Path", update=_update_passes,
    )
    expression: StringProperty(
        name="Expression",
        description="Light path expression in OSL syntax, eye first: C camera, L lamp or "
                    "emitter, B background; D diffuse, G glossy, S specular; R reflection, "
                    "T transmission; '.', '[...]', '|', '*', '+', '{n,m}'. "
                    "Example: 'C D D L' (light bounced off exactly two diffuse surfaces)",
        default="C D L", update=_update_passes,
    )
    use: BoolProperty(name="Enabled", default=True, update=_update_passes)


class StrataViewLayerSettings(bpy.types.PropertyGroup):
    use_pass_path_classes: BoolProperty(
        name="Path Classes",
        description="Strata's default path-class passes (Emission, Environment, Diffuse "
                    "Direct/Indirect, Caustic, Glossy Direct/Indirect); together they sum "
                    "exactly to Combined",
        default=False, update=_update_passes,
    )
    use_pass_denoising_data: BoolProperty(
        name="Denoising Data",
        description="Albedo and normal of the first hit, for denoisers",
        default=False, update=_update_passes,
    )
    light_path_passes: CollectionProperty(type=StrataLightPathPass)
    active_light_path_pass: IntProperty(name="Active Light Path Pass", default=0)


classes = (StrataLightPathPass, StrataViewLayerSettings)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    bpy.types.ViewLayer.strata = PointerProperty(
        name="Strata View Layer Settings", type=StrataViewLayerSettings)


def unregister():
    del bpy.types.ViewLayer.strata
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
