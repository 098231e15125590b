"""The render job: the only module that imports the compiled core `strata._core`.

`render()` exports the depsgraph's view layer into a SceneDesc, starts a core
Session (which renders on its own threads with the GIL released) and polls it from
Blender's Python thread: progress bar, stats line, Esc, periodic previews, and
finally the pixels into the RenderResult. `begin_result` is always paired with
`end_result` (an unpaired one crashes Blender 3.4 when it writes EXR), and errors go
through `report` + `error_set` so `blender -b` exits non-zero."""
import functools
import math
import os
import sys
import time
import traceback

import bpy
import numpy as np

from . import export

try:
    from . import _core
    _IMPORT_ERROR = None
except ImportError as _exc:  # the add-on still registers; rendering reports this
    _core = None
    _IMPORT_ERROR = (
        f"Strata: the compiled core (strata/_core) could not be loaded: {_exc}. "
        f"It must be built for this Blender's Python {sys.version_info.major}."
        f"{sys.version_info.minor}: rebuild Strata or reinstall strata-addon.zip.")

# Seconds between progress polls, and between preview updates in the UI.
_POLL_INTERVAL = 0.1
_PREVIEW_INTERVAL = 1.5
_BACKGROUND_STATS_INTERVAL = 5.0
# After Esc, how long to wait for the core to stop before giving up on it.
_CANCEL_GRACE = 30.0

_VERBOSE = bool(os.environ.get("STRATA_VERBOSE"))


def import_error():
    """None when the core loaded, otherwise the message explaining why not."""
    return _IMPORT_ERROR


# ---- passes ---------------------------------------------------------------------

# Cycles-compatible passes behind Blender's own view layer toggles:
# (toggle, Blender pass name, channel ids, channel type).
_BLENDER_PASSES = (
    ("use_pass_z", "Depth", "Z", 'VALUE'),
    ("use_pass_normal", "Normal", "XYZ", 'VECTOR'),
    ("use_pass_uv", "UV", "UVA", 'VECTOR'),
    ("use_pass_object_index", "IndexOB", "X", 'VALUE'),
    ("use_pass_material_index", "IndexMA", "X", 'VALUE'),
    ("use_pass_diffuse_direct", "DiffDir", "RGB", 'COLOR'),
    ("use_pass_diffuse_indirect", "DiffInd", "RGB", 'COLOR'),
    ("use_pass_diffuse_color", "DiffCol", "RGB", 'COLOR'),
    ("use_pass_glossy_direct", "GlossDir", "RGB", 'COLOR'),
    ("use_pass_glossy_indirect", "GlossInd", "RGB", 'COLOR'),
    ("use_pass_glossy_color", "GlossCol", "RGB", 'COLOR'),
    ("use_pass_transmission_direct", "TransDir", "RGB", 'COLOR'),
    ("use_pass_transmission_indirect", "TransInd", "RGB", 'COLOR'),
    ("use_pass_transmission_color", "TransCol", "RGB", 'COLOR'),
    ("use_pass_emit", "Emit", "RGB", 'COLOR'),
    ("use_pass_environment", "Env", "RGB", 'COLOR'),
)
# Their toggles, for scripts that switch every pass on (scripts/profile_training.py).
PASS_TOGGLES = tuple(toggle for toggle, *_ in _BLENDER_PASSES)


def default_path_passes():
    """(name, expression, meaning) of the default path-class passes (none without
    the core)."""
    return _core.default_path_passes() if _core is not None else []


@functools.lru_cache(maxsize=256)
def check_light_path_expression(expression):
    """(ok, message, position) for a light path expression. Remembered: the pass list
    checks every expression on every redraw."""
    if _core is None:
        return True, "", -1
    return _core.check_light_path_expression(expression)


class PassEntry:
    """One pass of a view layer: how the core computes it (kind 'PATH' with an
    expression, or a Cycles pass name) and how Blender stores it."""

    __slots__ = ("name", "kind", "expression", "channel_ids", "channel_type")

    def __init__(self, name, kind, expression, channel_ids, channel_type):
        self.name, self.kind, self.expression = name, kind, expression
        self.channel_ids, self.channel_type = channel_ids, channel_type


def list_passes(view_layer):
    """The passes `view_layer` asks for besides Combined, with unique names;
    returns (entries, problems) where problems name skipped duplicates."""
    entries, problems, taken = [], [], {"Combined"}

    def add(entry, origin):
        if entry.name in taken:
            problems.append(f"view layer '{view_layer.name}': pass '{entry.name}' ({origin}) "
                            f"has the name of another pass; skipped")
            return
        taken.add(entry.name)
        entries.append(entry)

    for toggle, name, channel_ids, channel_type in _BLENDER_PASSES:
        if getattr(view_layer, toggle, False):
            add(PassEntry(name, name, "", channel_ids, channel_type), toggle)
    settings = getattr(view_layer, "strata", None)
    if settings is None:
        return entries, problems
    cycles_layer = getattr(view_layer, "cycles", None)  # Cycles' own toggle, as Cycles shows it
    if getattr(cycles_layer, "use_pass_shadow_catcher", False):
        add(PassEntry("Shadow Catcher", "Shadow Catcher", "", "RGB", 'COLOR'), "use_pass_shadow_catcher")
    if settings.use_pass_denoising_data:
        add(PassEntry("Denoising Normal", "Denoising Normal", "", "XYZ", 'VECTOR'), "denoising data")
        add(PassEntry("Denoising Albedo", "Denoising Albedo", "", "RGB", 'COLOR'), "denoising data")
    if settings.use_pass_path_classes:
        for name, expression, _meaning in default_path_passes():
            add(PassEntry(name, "PATH", expression, "RGB", 'COLOR'), "path classes")
    for item in settings.light_path_passes:
        if item.use and item.name and item.expression.strip():
            add(PassEntry(item.name, "PATH", item.expression, "RGB", 'COLOR'),
                "light path expression")
    return entries, problems


def register_passes(engine, scene, view_layer):
    """update_render_passes: the passes every begin_result allocates; they become
    sockets of the compositor's Render Layers node and layers of multilayer EXRs."""
    if scene is None or view_layer is None:
        return
    engine.register_pass(scene, view_layer, "Combined", 4, "RGBA", 'COLOR')
    for entry in list_passes(view_layer)[0]:
        engine.register_pass(scene, view_layer, entry.name, len(entry.channel_ids),
                             entry.channel_ids, entry.channel_type)


def pass_requests(view_layer, warn):
    """RenderSettings.passes for `view_layer`; an invalid expression fails the job."""
    entries, problems = list_passes(view_layer)
    for message in problems:
        warn(message)
    requests = []
    for entry in entries:
        if entry.kind == "PATH":
            ok, message, position = check_light_path_expression(entry.expression)
            if not ok:
                raise export.ExportError(
                    f"view layer '{view_layer.name}': pass '{entry.name}': {message}")
        requests.append((entry.name, entry.kind, entry.expression))
    return requests


# ---- settings -------------------------------------------------------------------

class Region:
    """The full frame (after resolution percentage) and the rendered rectangle in it,
    computed as Blender's render pipeline does (float border x integer size,
    truncated), so it matches the RenderResult that begin_result allocates."""

    def __init__(self, render):
        self.full_width = render.resolution_x * render.resolution_percentage // 100
        self.full_height = render.resolution_y * render.resolution_percentage // 100
        self.x0, self.y0 = 0, 0
        self.width, self.height = self.full_width, self.full_height
        full = (render.border_min_x == 0.0 and render.border_min_y == 0.0 and
                render.border_max_x == 1.0 and render.border_max_y == 1.0)
        if render.use_border and not full:
            f32 = np.float32
            x0 = int(f32(render.border_min_x) * f32(self.full_width))
            x1 = int(f32(render.border_max_x) * f32(self.full_width))
            y0 = int(f32(render.border_min_y) * f32(self.full_height))
            y1 = int(f32(render.border_max_y) * f32(self.full_height))
            self.x0, self.y0 = x0, y0
            self.width, self.height = x1 - x0, y1 - y0

    def film(self):
        return _core.FilmDesc(self.full_width, self.full_height, x0=self.x0, y0=self.y0,
                              width=self.width, height=self.height)


def render_settings(scene, passes=()):
    """RenderSettings from `scene.strata` and Blender's render settings; `passes` as
    pass_requests() returns them."""
    s = scene.strata
    r = scene.render
    # threads_mode reads FIXED when `blender -t N` overrides it; threads is then N.
    threads = 0 if r.threads_mode == 'AUTO' else int(r.threads)
    return _core.RenderSettings(
        samples=s.samples, seed=s.seed, max_bounces=s.max_bounces,
        diffuse_bounces=s.diffuse_bounces, glossy_bounces=s.glossy_bounces,
        transmission_bounces=s.transmission_bounces, transparent_max_bounces=s.transparent_max_bounces,
        filter=s.pixel_filter_type,
        filter_width=s.filter_width, threads=threads, time_limit=s.time_limit,
        film_transparent=r.film_transparent, film_transparent_glass=s.film_transparent_glass,
        film_transparent_roughness=s.film_transparent_roughness, passes=list(passes),
        use_adaptive_sampling=s.use_adaptive_sampling,
        adaptive_threshold=s.adaptive_threshold,
        adaptive_min_samples=s.adaptive_min_samples,
        light_sampling=s.light_sampling,
        shading_normals="CONSISTENT" if s.use_consistent_normals else "VALID_REFLECTION",
        normal_map_mode=s.normal_map_mode,
        general_kernel=s.debug_general_kernel,
        watertight_intersection=s.watertight_intersection,
        flatten_meshes=s.debug_flatten_meshes, blur_glossy=s.blur_glossy)


# ---- pixels ---------------------------------------------------------------------

def _fast_write_supported():
    # Blender 4.0 replaced RenderPass.rect by an ImBuf: the struct layout the core
    # knows is the 3.x one.
    return bpy.app.version[0] == 3


def write_passes(session, result, region):
    """Copies every pass the session has and the result allocated into the result:
    through the pass's address on Blender 3.x, else `pass.rect = array`. Returns
    (seconds, number of passes written by pointer, by rect)."""
    t0 = time.perf_counter()
    layer = result.layers[0]
    fast, slow = 0, 0
    for name in session.pass_names():
        rpass = layer.passes.find_by_name(name, "")
        if rpass is None:
            continue
        channels = rpass.channels
        if _fast_write_supported() and session.write_render_pass(
                name, rpass.as_pointer(), region.width, region.height, channels):
            fast += 1
            continue
        pixels = session.read_pass(name)
        rpass.rect = pixels.reshape(-1, channels)
        slow += 1
    return time.perf_counter() - t0, fast, slow


# ---- stats line -----------------------------------------------------------------

def _format_time(seconds):
    minutes, seconds = divmod(max(seconds, 0.0), 60.0)
    hours, minutes = divmod(int(minutes), 60)
    if hours:
        return f"{hours:02d}:{minutes:02d}:{seconds:04.1f}"
    return f"{minutes:02d}:{seconds:04.1f}"


def stats_line(progress, cancelled=False):
    mem = progress.memory_bytes / (1024.0 * 1024.0)
    peak = progress.peak_memory_bytes / (1024.0 * 1024.0)
    text = (f"Sample {progress.samples_done}/{progress.samples_total} | "
            f"Time {_format_time(progress.elapsed_seconds)} | Mem {mem:.1f}M, Peak {peak:.1f}M")
    if progress.samples_done >= 2 and math.isfinite(progress.relmse_estimate):
        text += f" | relMSE\u2248{progress.relmse_estimate:.1e}"
    if cancelled:
        text += " | Cancelled"
    return text


def render_metadata(progress, width, height, layer_name, kernel):
    """(field, value) pairs for the Render Result's stamp data, which Blender writes
    into the headers of saved EXRs; named as Cycles names its own
    ("cycles.<view layer>.samples"): "strata.<view layer>.<field>". `kernel`: the
    path tracer variant that ran (Session.kernel())."""
    seconds = max(progress.elapsed_seconds, 1e-9)
    samples = progress.samples_done
    prefix = f"strata.{layer_name}."
    return [(prefix + field, value) for field, value in (
        ("render_time", f"{progress.elapsed_seconds:.3f}"),  # seconds
        ("samples", str(samples)),
        ("samples_per_second", f"{width * height * samples / seconds:.6g}"),
        ("rays_traced", str(progress.rays_traced)),
        ("rays_per_second", f"{progress.rays_traced / seconds:.6g}"),
        ("memory_bytes", str(progress.memory_bytes)),
        ("peak_memory_bytes", str(progress.peak_memory_bytes)),
        ("bvh_memory_bytes", str(progress.bvh_memory_bytes)),
        ("relmse_estimate", f"{progress.relmse_estimate:.6g}"),
        ("kernel", kernel),
    )]


# ---- the render job -------------------------------------------------------------

def _fail(engine, message):
    engine.report({'ERROR'}, message)
    engine.error_set(message)


def _show_previews():
    """Intermediate results only where someone can see them (not under `-b`, where
    each update costs time and the first one allocates the whole result)."""
    return not bpy.app.background


def _camera_object(engine, depsgraph):
    camera = engine.camera_override or depsgraph.scene_eval.camera
    if camera is not None and not camera.is_evaluated:
        camera = camera.evaluated_get(depsgraph)
    return camera


def _run(engine, depsgraph, region, result):
    scene = depsgraph.scene_eval
    warn = export.Warnings()

    engine.update_stats("", "Exporting scene")
    t0 = time.perf_counter()
    scene_desc = _core.SceneDesc()
    stats = export.export_scene(scene_desc, depsgraph, _camera_object(engine, depsgraph),
                                region.full_width, region.full_height, warn)
    t_export = time.perf_counter() - t0
    reported_export = list(warn.messages)
    for message in reported_export:
        engine.report({'WARNING'}, message)

    if engine.test_break():  # Esc during the export: stop before the BVH build
        return
    settings = render_settings(scene, pass_requests(depsgraph.view_layer, warn))
    for message in warn.messages[len(reported_export):]:
        engine.report({'WARNING'}, message)
    engine.update_stats("", "Building BVH")
    t0 = time.perf_counter()
    session = _core.Session(scene_desc, settings, region.film())
    t_build = time.perf_counter() - t0
    del scene_desc  # the session converted what it needs
    reported = session.warnings()
    for message in reported + export.defect_warnings(session.mesh_defects(), stats["mesh_users"]):
        engine.report({'WARNING'}, message)
    if _VERBOSE:
        print(f"Strata: export {t_export * 1e3:.1f} ms, session {t_build * 1e3:.1f} ms",
              flush=True)

    interactive = _show_previews()
    session.start()
    cancelled = False
    cancel_time = None
    last_preview = time.monotonic()
    # Under -b every stats update is a console line: only on a new sample count or
    # every few seconds there; in the UI on every poll.
    last_stats, last_stats_samples = 0.0, -1
    while not session.wait(_POLL_INTERVAL):
        if not cancelled and engine.test_break():
            session.cancel()
            cancelled = True
            cancel_time = time.monotonic()
        progress = session.progress()
        engine.update_progress(min(max(progress.fraction_done, 0.0), 1.0))
        now = time.monotonic()
        if (interactive or progress.samples_done != last_stats_samples
                or now - last_stats > _BACKGROUND_STATS_INTERVAL):
            engine.update_stats("", stats_line(progress, cancelled))
            last_stats, last_stats_samples = now, progress.samples_done
        if cancelled and time.monotonic() - cancel_time > _CANCEL_GRACE:
            raise RuntimeError("the core did not stop within "
                               f"{_CANCEL_GRACE:.0f} s of cancelling")
        if interactive and not cancelled and time.monotonic() - last_preview > _PREVIEW_INTERVAL:
            write_passes(session, result, region)
            engine.update_result(result)
            last_preview = time.monotonic()

    progress = session.progress()
    engine.update_progress(1.0)
    engine.update_stats("", stats_line(progress, cancelled or progress.cancelled))
    seconds, fast, slow = write_passes(session, result, region)
    # The stamp data of the engine's own result is dropped when it is merged: write
    # into the render's result, as Cycles does (RenderEngine.get_result()).
    full_result = engine.get_result()
    if full_result is not None:
        for field, value in render_metadata(progress, region.width, region.height,
                                            depsgraph.view_layer.name, session.kernel()):
            full_result.stamp_data_add_field(field, value)
    if _VERBOSE:
        print(f"Strata: wrote {fast + slow} pass(es) of {region.width}x{region.height} in "
              f"{seconds * 1e3:.1f} ms ({fast} by pointer, {slow} by rect)", flush=True)
    for message in session.warnings()[len(reported):]:  # raised while rendering
        engine.report({'WARNING'}, message)


def render(engine, depsgraph):
    """RenderEngine.render: renders `depsgraph.view_layer` only."""
    scene = depsgraph.scene_eval
    layer_name = depsgraph.view_layer.name
    region = Region(scene.render)
    result = engine.begin_result(0, 0, region.width, region.height, layer=layer_name)
    if result is None:  # nothing was allocated, so there is nothing to end
        _fail(engine, f"Blender could not allocate a {region.width}x{region.height} result")
        return
    try:
        if _core is None:
            raise export.ExportError(_IMPORT_ERROR)
        if (result.resolution_x, result.resolution_y) != (region.width, region.height):
            raise export.ExportError(
                f"Blender allocated a {result.resolution_x}x{result.resolution_y} result for a "
                f"{region.width}x{region.height} render region")
        _run(engine, depsgraph, region, result)
    except (export.ExportError, ValueError, TypeError) as exc:
        _fail(engine, str(exc))
    except Exception as exc:  # a bug: keep the trace in the console, fail the job
        traceback.print_exc()
        _fail(engine, f"Strata: internal error: {exc!r}")
    finally:
        engine.end_result(result)
