"""Scene settings, `scene.strata`: sampling, light-path limits and pixel filter,
named and defaulted as Cycles names them (so scripts and users find them where they
expect). Threads are not here: they follow Blender's own render threads setting."""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty


class StrataSceneSettings(bpy.types.PropertyGroup):
    samples: IntProperty(
        name="Samples",
        description="Number of samples per pixel",
        default=128, min=1, max=1 << 24, soft_max=4096,
    )
    seed: IntProperty(
        name="Seed",
        description="Seed of the random numbers; the same seed, samples and scene give "
                    "the same image whatever the thread count",
        default=0, min=0,
    )
    use_adaptive_sampling: BoolProperty(
        name="Adaptive Sampling",
        description="Automatically reduce the number of samples per pixel based on estimated "
                    "noise level",
        default=False,
    )
    adaptive_threshold: FloatProperty(
        name="Noise Threshold",
        description="Noise level step to stop sampling at, lower values reduce noise at the "
                    "cost of render time. Zero for automatic setting based on number of samples",
        default=0.01, min=0.0, max=1.0, soft_min=0.001, precision=4,
    )
    adaptive_min_samples: IntProperty(
        name="Min Samples",
        description="Minimum number of samples a pixel receives before adaptive sampling "
                    "may stop it (0: automatic, from the threshold)",
        default=0, min=0, max=4096,
    )
    light_sampling: EnumProperty(
        name="Light Sampling",
        description="How next-event estimation picks a light at each shading point",
        items=(
            ('TREE', "Light Tree",
             "A tree over lamps and emissive triangles weighs their power, distance and "
             "orientation from the shading point (scenes with a handful of lights or "
             "fewer choose by power)"),
            ('POWER', "Power", "In proportion to each light's power, the same everywhere "
             "(as Cycles 3.4)"),
        ),
        default='TREE',
    )
    debug_general_kernel: BoolProperty(
        name="General Kernel",
        description="Debug: run the path tracer compiled for every scene feature (textures, "
                    "normal maps, glass, data passes) instead of the one specialised for this "
                    "scene. The image is the same; only benchmarks need it",
        default=False,
    )
    debug_flatten_meshes: BoolProperty(
        name="Flatten Meshes",
        description="Debug: trace a mesh that only one object uses in world space in the "
                    "top-level BVH (one-level traversal, faster); off: every object is an "
                    "instance. The image differs only by float rounding; only benchmarks "
                    "and tests need it",
        default=True,
    )
    use_consistent_normals: BoolProperty(
        name="Consistent Normals",
        description="Glossy and mirror reflections of smooth meshes around Reshetov et al.'s "
                    "consistent normals (2010): fewer rough reflections lost below the facets "
                    "of very coarse meshes, but rims darker than Cycles'. Off: normals bent "
                    "as Cycles bends them, only where a mirror reflection would point below "
                    "the surface",
        default=False,
    )
    watertight_intersection: BoolProperty(
        name="Watertight Intersection",
        description="Test rays against triangles with Strata's watertight test: no ray "
                    "slips through a mesh between its triangles, not even exactly through "
                    "a vertex (Embree's own test loses about 1 in 200 of those). Costs up "
                    "to ~15% render time on small scenes",
        default=False,
    )
    normal_map_mode: EnumProperty(
        name="Normal Maps",
        description="How BSDFs shade a normal-mapped surface",
        items=(
            ('CYCLES', "Cycles",
             "The lobes turn to the mapped normal, bent so reflections stay above the "
             "surface, with Cycles' bump shadowing on diffuse lobes (as Cycles 3.4: "
             "strong maps lose light and darken)"),
            ('MICROFACET', "Microfacet",
             "The mapped normal becomes a microsurface of two facets that reflects all "
             "the light the material does, at any strength (Schüßler et al. 2017; "
             "materials with glass, translucency or Multiscatter GGX keep Cycles' shading)"),
        ),
        default='CYCLES',
    )
    time_limit: FloatProperty(
        name="Time Limit",
        description="Stop rendering after this time, keeping the samples done so far "
                    "(0 disables the limit)",
        default=0.0, min=0.0, subtype='TIME_ABSOLUTE',
    )
    max_bounces: IntProperty(
        name="Total",
        description="Total maximum number of bounces",
        default=12, min=0, max=1024,
    )
    diffuse_bounces: IntProperty(
        name="Diffuse",
        description="Maximum number of diffuse reflection bounces, bounded by total maximum",
        default=4, min=0, max=1024,
    )
    glossy_bounces: IntProperty(
        name="Glossy",
        description="Maximum number of glossy reflection bounces, bounded by total maximum",
        default=4, min=0, max=1024,
    )
    transmission_bounces: IntProperty(
        name="Transmission",
        description="Maximum number of transmission bounces, bounded by total maximum",
        default=12, min=0, max=1024,
    )
    film_transparent_glass: BoolProperty(
        name="Transparent Glass",
        description="Render transmissive surfaces as transparent, for compositing glass over "
                    "another background",
        default=False,
    )
    film_transparent_roughness: FloatProperty(
        name="Roughness Threshold",
        description="For transparent transmission, keep surfaces with roughness above the "
                    "threshold opaque",
        default=0.1, min=0.0, max=1.0,
    )
    transparent_max_bounces: IntProperty(
        name="Transparent Max Bounces",
        description="Maximum number of transparent bounces. This is independent of maximum "
                    "number of other bounces",
        default=8, min=0, max=1024,
    )
    blur_glossy: FloatProperty(
        name="Filter Glossy",
        description="Adaptively blur glossy shaders after blurry bounces, "
                    "to reduce noise at the cost of accuracy",
        default=1.0, min=0.0, max=10.0,
    )
    pixel_filter_type: EnumProperty(
        name="Filter Type",
        description="Pixel filter type",
        items=(
            ('BOX', "Box", "Box filter"),
            ('GAUSSIAN', "Gaussian", "Gaussian filter"),
            ('BLACKMAN_HARRIS', "Blackman-Harris", "Blackman-Harris filter"),
        ),
        default='BLACKMAN_HARRIS',
    )
    filter_width: FloatProperty(
        name="Filter Width",
        description="Pixel filter width",
        default=1.5, min=0.01, max=10.0, subtype='PIXEL',
    )


def register():
    bpy.utils.register_class(StrataSceneSettings)
    bpy.types.Scene.strata = PointerProperty(
        name="Strata Render Settings",
        description="Strata render settings",
        type=StrataSceneSettings,
    )


def unregister():
    del bpy.types.Scene.strata
    bpy.utils.unregister_class(StrataSceneSettings)
