"""Render settings shared by Strata and Cycles, applied to both engines at once.

The scenes in this folder, the end-to-end tests (tests/blender/) and the benchmark
(bench/) compare Strata with Cycles. A comparison is only fair if both engines get
the same resolution, samples, light-path limits, pixel filter and threads, and if
Cycles' biased shortcuts are switched off (denoising, adaptive sampling, filter
glossy, clamping, light threshold). This module is the one place that says what
"matched" means; import it instead of setting either engine by hand.

Run inside Blender. `scene.strata` exists only when the Strata add-on is enabled;
its settings are then written too, otherwise only Cycles' and Blender's.
"""
import bpy

# Cycles' defaults for the light-path limits, which Strata copies (issue 2).
DEFAULT_BOUNCES = dict(max_bounces=12, diffuse_bounces=4, glossy_bounces=4,
                       transmission_bounces=12)


def apply(scene, *, samples=None, seed=None, resolution=None, percentage=100,
          threads=None, filter_type=None, filter_width=None, bounces=None,
          transparent_bounces=None, time_limit=0.0):
    """Sets `scene` up so that Strata and Cycles render it alike.

    Arguments left at None keep the scene's current value (for the filter and the
    bounces: Strata's value when the add-on is there, else Cycles'), so a scene file
    can carry its own choices and a caller overrides only what it needs.
    resolution: (x, y) pixels; threads: an int fixes the thread count, 0 means all
    cores (Blender's AUTO).
    """
    render = scene.render
    if resolution is not None:
        render.resolution_x, render.resolution_y = resolution
    render.resolution_percentage = percentage
    render.pixel_aspect_x = render.pixel_aspect_y = 1.0
    render.use_motion_blur = False
    render.film_transparent = False
    if threads is not None:
        if threads > 0:
            render.threads_mode = 'FIXED'
            render.threads = threads
        else:
            render.threads_mode = 'AUTO'

    strata = getattr(scene, "strata", None)
    cycles = scene.cycles
    src = strata if strata is not None else cycles
    if samples is None:
        samples = src.samples
    if seed is None:
        seed = src.seed
    if filter_type is None:
        filter_type = src.pixel_filter_type
    if filter_width is None:
        filter_width = src.filter_width
    limits = {k: getattr(src, k) for k in DEFAULT_BOUNCES}
    limits.update(bounces or {})
    if transparent_bounces is None:  # the scene's own (Cycles' when Strata has none)
        transparent_bounces = getattr(src, "transparent_max_bounces", cycles.transparent_max_bounces)

    # --- Cycles: unbiased path tracing with the same limits ---------------------
    cycles.device = 'CPU'
    cycles.feature_set = 'SUPPORTED'
    cycles.samples = samples
    cycles.seed = seed
    cycles.use_animated_seed = False
    cycles.time_limit = time_limit
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.blur_glossy = 0.0
    cycles.sample_clamp_direct = 0.0
    cycles.sample_clamp_indirect = 0.0
    cycles.light_sampling_threshold = 0.0
    cycles.caustics_reflective = True
    cycles.caustics_refractive = True
    cycles.min_light_bounces = 0
    cycles.min_transparent_bounces = 0
    cycles.transparent_max_bounces = transparent_bounces
    cycles.volume_bounces = 0
    cycles.use_fast_gi = False
    cycles.film_exposure = 1.0
    cycles.pixel_filter_type = filter_type
    cycles.filter_width = filter_width
    for k, v in limits.items():
        setattr(cycles, k, v)
    if hasattr(cycles, "direct_light_sampling_type"):
        cycles.direct_light_sampling_type = 'MULTIPLE_IMPORTANCE_SAMPLING'
    if hasattr(cycles, "use_guiding"):
        cycles.use_guiding = False
    # Cycles' default "Auto": a constant world (the only kind Strata renders) is then
    # no light in Cycles either, which turns background MIS off when the world does
    # not vary; both engines reach it by BSDF sampling alone.
    if scene.world is not None:
        scene.world.cycles.sampling_method = 'AUTOMATIC'

    # --- Strata ------------------------------------------------------------------
    if strata is not None:
        strata.samples = samples
        strata.seed = seed
        strata.time_limit = time_limit
        strata.pixel_filter_type = filter_type
        strata.filter_width = filter_width
        for k, v in limits.items():
            setattr(strata, k, v)
        if hasattr(strata, "transparent_max_bounces"):
            strata.transparent_max_bounces = transparent_bounces
        if hasattr(strata, "blur_glossy"):   # as Cycles' above: no blur
            strata.blur_glossy = 0.0
        if hasattr(strata, "use_adaptive_sampling"):   # as Cycles' above: every pixel
            strata.use_adaptive_sampling = False        # gets all its samples


def describe(scene):
    """One line with the settings both engines were given, for logs and tables."""
    r, c = scene.render, scene.cycles
    threads = r.threads if r.threads_mode == 'FIXED' else "auto"
    return (f"{r.resolution_x}x{r.resolution_y}@{r.resolution_percentage}% "
            f"bounces {c.max_bounces}/{c.diffuse_bounces}/{c.glossy_bounces}/"
            f"{c.transmission_bounces} filter {c.pixel_filter_type} {c.filter_width:g}px "
            f"threads {threads}")
