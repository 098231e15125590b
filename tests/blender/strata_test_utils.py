"""Shared code of the end-to-end tests that run inside `blender -b`.

Each test_<x>.py puts this folder on sys.path and imports this module. It renders
through `bpy.ops.render.render()` (the path a user's F12 takes), reads the Render
Result back as float pixels (saved as a 32-bit EXR into a temporary folder and
loaded with bpy.data.images), builds the analytic test scenes, and runs Blender
subprocesses for the tests that need a fresh process. Checks collects a test's
checks and fails it at the end listing them all; render_with_cycles_noise() and
compare_within_cycles_noise() compare a render with Cycles' within Cycles' own
noise (Cycles at another seed).

Pixel arrays are numpy float32 of shape (height, width, 4), rows bottom-up as in
Blender (row 0 is the bottom of the image), so pixel (x, y) is `a[y, x]` and
matches `bpy_extras.object_utils.world_to_camera_view`.
"""
import atexit
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import bmesh
import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SCENES = os.path.join(REPO, "blend_scenes")
sys.path.insert(0, SCENES)
sys.path.insert(0, os.path.join(SCENES, "hard"))  # the hard cases: import degenerate, ...
import matched_settings  # noqa: E402  (blend_scenes/matched_settings.py)
from scene_parts import clear_file, diffuse_material, emission_material, world  # noqa: E402,F401

CORNELL = os.path.join(SCENES, "cornell.blend")

_tmp = tempfile.mkdtemp(prefix="strata_blender_test_")
atexit.register(shutil.rmtree, _tmp, ignore_errors=True)


def tmp_path(name):
    """A path inside this test's temporary folder (removed at exit)."""
    return os.path.join(_tmp, name)


def args():
    """The test's arguments: what follows `--` on Blender's command line."""
    argv = sys.argv
    return argv[argv.index("--") + 1:] if "--" in argv else []


def engine_arg():
    """The engine a test renders with: its first argument (default STRATA), so that
    `-- CYCLES` runs the test on Cycles against itself. STRATA needs the add-on."""
    engine = (args() or ["STRATA"])[0]
    if engine == "STRATA":
        require_strata()
    return engine


def check(condition, message):
    """Fails the test (an uncaught exception + --python-exit-code 1) with a message."""
    if not condition:
        raise AssertionError(message)


def log(message):
    print(f"[strata test] {message}", flush=True)


def strata_available():
    """True when the add-on is enabled: its engine and scene settings are registered.
    (--addons enables an add-on without listing it in preferences.addons.)"""
    engines = {cls.bl_idname for cls in bpy.types.RenderEngine.__subclasses__()}
    return "STRATA" in engines and hasattr(bpy.types.Scene, "strata")


def require_strata():
    """Fails clearly when the add-on is not enabled (the test must run with
    --addons strata and BLENDER_USER_SCRIPTS pointing at the build)."""
    import addon_utils
    check(strata_available(),
          "the strata add-on is not enabled: run with --addons strata and "
          f"BLENDER_USER_SCRIPTS set (now {os.environ.get('BLENDER_USER_SCRIPTS')!r}); "
          f"add-on paths: {addon_utils.paths()}")


# ---------------------------------------------------------------------------------
# Rendering and reading pixels
# ---------------------------------------------------------------------------------

def read_image(path):
    """Float RGBA pixels of an image file Blender reads (a single-layer EXR: scene-
    linear floats; an 8-bit PNG: stored values / 255), shape (h, w, 4), bottom-up."""
    image = bpy.data.images.load(path, check_existing=False)
    try:
        w, h = image.size
        buf = np.empty(w * h * 4, dtype=np.float32)
        image.pixels.foreach_get(buf)
    finally:
        bpy.data.images.remove(image)
    return buf.reshape(h, w, 4)


def exr_header(path):
    """The attributes of an OpenEXR file's (first) header: {name: (type, raw bytes)}.
    Enough to check channels and read metadata without OpenImageIO's Python module,
    which Blender's Python does not have."""
    with open(path, "rb") as f:
        data = f.read(1 << 20)
    check(data[:4] == b"\x76\x2f\x31\x01", f"{path} is not an OpenEXR file")
    pos, attrs = 8, {}
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        tend = data.index(b"\0", end + 1)
        size, = struct.unpack_from("<i", data, tend + 1)
        attrs[data[pos:end].decode(errors="replace")] = (
            data[end + 1:tend].decode(errors="replace"), data[tend + 5:tend + 5 + size])
        pos = tend + 5 + size
    return attrs


def exr_channels(path):
    """{channel name: pixel type} of an OpenEXR file (0 uint, 1 half, 2 float)."""
    _, value = exr_header(path)["channels"]
    p, channels = 0, {}
    while value[p] != 0:
        end = value.index(b"\0", p)
        channels[value[p:end].decode()], = struct.unpack_from("<i", value, end + 1)
        p = end + 1 + 16
    return channels


def exr_strings(path):
    """The string attributes of an OpenEXR file (Blender's and Cycles' metadata)."""
    return {k: v.decode(errors="replace") for k, (t, v) in exr_header(path).items()
            if t == "string"}


_EXR_PIXEL_TYPES = {0: np.uint32, 1: np.float16, 2: np.float32}
_EXR_LINES_PER_CHUNK = {0: 1, 2: 1, 3: 16}   # NONE, ZIPS, ZIP


def _unzip_exr_chunk(raw, size):
    """OpenEXR's ZIP/ZIPS chunk: zlib, then a byte predictor, then two interleaved
    halves (ImfZip.cpp)."""
    t = np.frombuffer(zlib.decompress(raw), dtype=np.uint8).astype(np.int64)
    check(t.size == size, f"EXR chunk inflated to {t.size} bytes, expected {size}")
    t[1:] -= 128
    t = (np.cumsum(t) & 0xFF).astype(np.uint8)
    out = np.empty(size, dtype=np.uint8)
    half = (size + 1) // 2
    out[0::2], out[1::2] = t[:half], t[half:]
    return out.tobytes()


def read_exr(path):
    """Every channel of a scanline OpenEXR file (single part; compression NONE, ZIPS
    or ZIP, which is what Blender writes with those codecs), as {channel name: float32
    array (h, w)}, rows bottom-up like Blender's pixels. Multilayer files name their
    channels <ViewLayer>.<Pass>.<Channel>."""
    attrs = exr_header(path)
    channels = exr_channels(path)   # sorted by name, as stored
    compression = attrs["compression"][1][0]
    check(compression in _EXR_LINES_PER_CHUNK,
          f"{path}: EXR compression {compression} is not read here (use NONE, ZIPS or ZIP)")
    x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"][1])
    w, h = x1 - x0 + 1, y1 - y0 + 1
    with open(path, "rb") as f:
        data = f.read()
    # The header ends with a 0 byte after its last attribute; the offset table follows.
    pos = 8
    while data[pos] != 0:
        end = data.index(b"\0", data.index(b"\0", pos) + 1)
        size, = struct.unpack_from("<i", data, end + 1)
        pos = end + 5 + size
    pos += 1
    lines = _EXR_LINES_PER_CHUNK[compression]
    chunks = (h + lines - 1) // lines
    offsets = struct.unpack_from(f"<{chunks}Q", data, pos)
    names = list(channels)
    dtypes = [np.dtype(_EXR_PIXEL_TYPES[channels[n]]) for n in names]
    line_bytes = sum(d.itemsize for d in dtypes) * w
    out = {n: np.empty((h, w), dtype=np.float32) for n in names}
    for offset in offsets:
        y, size = struct.unpack_from("<ii", data, offset)
        raw = data[offset + 8:offset + 8 + size]
        n_lines = min(lines, y1 - y + 1)
        expected = line_bytes * n_lines
        if compression != 0 and size < expected:
            raw = _unzip_exr_chunk(raw, expected)
        check(len(raw) == expected, f"{path}: chunk at y={y} has {len(raw)} bytes, "
              f"expected {expected}")
        p = 0
        for k in range(n_lines):
            row = y - y0 + k
            for n, d in zip(names, dtypes):
                out[n][row] = np.frombuffer(raw, dtype=d, count=w, offset=p)
                p += d.itemsize * w
    return {n: a[::-1].copy() for n, a in out.items()}   # EXR is top-down


_CHANNEL_ORDER = ("R", "G", "B", "A", "X", "Y", "Z", "U", "V", "W")


def exr_layers(path):
    """A multilayer EXR's passes: {view layer: {pass: float32 array (h, w, channels)}},
    channels in Blender's order (RGBA, XYZ, UVA, Z ...)."""
    layers = {}
    for name, a in read_exr(path).items():
        layer, _, rest = name.partition(".")
        pass_name, _, chan = rest.rpartition(".")
        layers.setdefault(layer, {}).setdefault(pass_name, {})[chan] = a
    out = {}
    for layer, passes in layers.items():
        out[layer] = {}
        for pass_name, chans in passes.items():
            order = sorted(chans, key=lambda c: (_CHANNEL_ORDER.index(c)
                                                  if c in _CHANNEL_ORDER else 99, c))
            if pass_name == "Vector" or (set(order) == {"U", "V", "A"}):
                order = [c for c in ("U", "V", "A") if c in chans] or order
            out[layer][pass_name] = np.stack([chans[c] for c in order], axis=-1)
    return out


def render_multilayer(scene, engine=None, codec='ZIP'):
    """Renders `scene` (its active view layer's passes) through the render operator
    with write_still into a 32-bit multilayer EXR, as a user's F12 + save or a farm's
    `-f` does. Returns ({pass name: (h, w, C) float32}, seconds, exr path). Every pass
    Blender allocated for the layer is there, under the name it has in the
    compositor and in the file."""
    global _render_count
    if engine is not None:
        scene.render.engine = engine
    _render_count += 1
    base = tmp_path(f"multilayer_{_render_count:03d}")
    settings = scene.render.image_settings
    settings.file_format = 'OPEN_EXR_MULTILAYER'
    settings.color_depth = '32'
    settings.exr_codec = codec
    scene.render.filepath = base
    scene.render.use_file_extension = True
    t0 = time.perf_counter()
    result = bpy.ops.render.render(write_still=True, scene=scene.name)
    seconds = time.perf_counter() - t0
    check(result == {'FINISHED'}, f"render with {scene.render.engine} returned {result}")
    path = base + ".exr"
    check(os.path.exists(path), f"the render wrote no {path}")
    layers = exr_layers(path)
    layer = bpy.context.view_layer.name if scene == bpy.context.scene else scene.view_layers[0].name
    check(layer in layers, f"{path} has layers {sorted(layers)}, not '{layer}'")
    if scene.render.engine == 'STRATA':
        check_finite_passes(layers[layer], f"Strata render {path}")
    return layers[layer], seconds, path


def _exr_settings(scene):
    settings = scene.render.image_settings
    settings.file_format = 'OPEN_EXR'
    settings.color_depth = '32'
    settings.color_mode = 'RGBA'
    settings.exr_codec = 'ZIP'


def save_render_result(scene, path):
    """Saves the Render Result as a 32-bit float RGBA EXR (scene-linear)."""
    _exr_settings(scene)
    bpy.data.images["Render Result"].save_render(path, scene=scene)


def write_exr(pixels, path, scene):
    """Writes float RGBA pixels (h, w, 4), rows bottom-up, as a 32-bit EXR, exactly."""
    h, w = pixels.shape[:2]
    image = bpy.data.images.new("strata_write_exr", w, h, alpha=True, float_buffer=True)
    try:
        image.colorspace_settings.name = 'Linear'
        image.pixels.foreach_set(np.ascontiguousarray(pixels, dtype=np.float32).ravel())
        _exr_settings(scene)
        image.save_render(path, scene=scene)
    finally:
        bpy.data.images.remove(image)
    check(np.array_equal(read_image(path), pixels.astype(np.float32)),
          f"{path} did not read back as written")


_render_count = 0


def render(scene, engine=None):
    """Renders `scene` with `engine` (default: the scene's) through the render
    operator. Returns (pixels, seconds); seconds is the operator's wall time."""
    global _render_count
    if engine is not None:
        scene.render.engine = engine
    t0 = time.perf_counter()
    result = bpy.ops.render.render(scene=scene.name)
    seconds = time.perf_counter() - t0
    check(result == {'FINISHED'}, f"render with {scene.render.engine} returned {result}")
    _render_count += 1
    path = tmp_path(f"render_{_render_count:03d}.exr")
    save_render_result(scene, path)
    global last_render_path
    last_render_path = path
    pixels = read_image(path)
    if scene.render.engine == 'STRATA':
        check_finite(pixels, f"Strata render {path}")
    return pixels, seconds


# The EXR the last render() saved (its header holds the render's metadata, e.g.
# Strata's strata.<view layer>.* and Cycles' cycles.<view layer>.* fields).
last_render_path = None


def render_against_cycles(scene, engine):
    """Renders `scene` with Cycles, then with `engine` (Cycles again: with seed 1, to
    measure its own noise). Returns (cycles pixels, engine pixels), both finite."""
    cycles, t_cycles = render(scene, 'CYCLES')
    if engine == 'CYCLES':
        scene.cycles.seed = 1
    test, t_test = render(scene, engine)
    log(f"Cycles {t_cycles:.2f} s, {engine} {t_test:.2f} s")
    check_finite(test, engine)
    return cycles, test


def render_metadata(path=None, prefix="strata."):
    """{field: string} of the metadata fields starting with `prefix` (view layer part
    dropped: "strata.ViewLayer.relmse_estimate" -> "relmse_estimate") in an EXR's
    header (default: the last render's)."""
    out = {}
    for key, value in exr_strings(path or last_render_path).items():
        if key.startswith(prefix):
            out[key.rsplit(".", 1)[-1]] = value
    return out


class _ReportingEngine:
    """Stands in for the RenderEngine the add-on is given: records report() calls,
    forwards everything to the real engine."""

    def __init__(self, engine, messages):
        self._engine, self._messages = engine, messages

    def report(self, type, message):
        self._messages.append((set(type), message))
        return self._engine.report(type, message)

    def __getattr__(self, name):
        return getattr(self._engine, name)


class strata_reports:
    """Records what the Strata engine reports (engine.report) while in the `with`
    block: `.messages` is a list of (type set, message); `.warnings()` the WARNING
    messages. Reports still reach Blender as usual."""

    def __enter__(self):
        import strata.engine as strata_engine
        self._module = strata_engine
        self._render = strata_engine.render
        self.messages = []
        strata_engine.render = lambda engine, depsgraph: self._render(
            _ReportingEngine(engine, self.messages), depsgraph)
        return self

    def __exit__(self, *exc):
        self._module.render = self._render
        return False

    def warnings(self):
        return [m for t, m in self.messages if 'WARNING' in t]


ALL_PASS_TOGGLES = ("use_pass_z", "use_pass_normal", "use_pass_uv", "use_pass_object_index",
                    "use_pass_material_index", "use_pass_diffuse_direct",
                    "use_pass_diffuse_indirect", "use_pass_diffuse_color",
                    "use_pass_glossy_direct", "use_pass_glossy_indirect",
                    "use_pass_glossy_color", "use_pass_transmission_direct",
                    "use_pass_transmission_indirect", "use_pass_transmission_color",
                    "use_pass_emit", "use_pass_environment")


def enable_all_passes(layer):
    """Every pass Strata writes: data, Cycles light passes, path classes, denoising."""
    for toggle in ALL_PASS_TOGGLES:
        setattr(layer, toggle, True)
    layer.strata.use_pass_path_classes = True
    layer.strata.use_pass_denoising_data = True


def render_all_passes(scene, samples, resolution, seed=0):
    """Renders the current scene with Strata and every pass (matched settings, 2
    threads, no compositing): {pass name: array}, each checked to be finite."""
    matched_settings.apply(scene, samples=samples, seed=seed, resolution=resolution, threads=2)
    scene.render.use_compositing = False
    enable_all_passes(bpy.context.view_layer)
    return render_multilayer(scene, 'STRATA')[0]


# ---------------------------------------------------------------------------------
# Image statistics
# ---------------------------------------------------------------------------------

def rgb(a):
    return a[..., :3].astype(np.float64)


def rel_mse(a, ref):
    """mean((a - ref)^2 / (ref^2 + 0.01)) over pixels and RGB (relMSE, as Cycles' and pbrt-v4's benches)."""
    a, ref = rgb(a), rgb(ref)
    return float(np.mean((a - ref) ** 2 / (ref ** 2 + 0.01)))


def rmse(a, ref):
    return float(np.sqrt(np.mean((rgb(a) - rgb(ref)) ** 2)))


def channel_means(a):
    return rgb(a).mean(axis=(0, 1))


def block_mean(a, k):
    """Averages k x k blocks (lowers noise, keeps any bias) of an (h, w, channels) or
    (h, w) array."""
    h, w = a.shape[0] // k * k, a.shape[1] // k * k
    a = a[:h, :w]
    return a.reshape(h // k, k, w // k, k, *a.shape[2:]).mean(axis=(1, 3))


def same_within_noise(image, reference, what, mean_tolerance=0.01, block_tolerance=1e-3):
    """Compares two renders of the same expected image: mean per channel within
    `mean_tolerance` (relative) and relMSE of 4 x 4-block means below `block_tolerance`.
    Logs both; returns the failures as messages (empty: the same within noise)."""
    ratio = channel_means(image) / channel_means(reference)
    block = rel_mse(block_mean(image, 4), block_mean(reference, 4))
    log(f"{what}: mean ratio {ratio.round(4)}, block relMSE {block:.2e}")
    failures = []
    if (np.abs(ratio - 1) > mean_tolerance).any():
        failures.append(f"{what}: mean ratio {ratio.round(4)}")
    if block > block_tolerance:
        failures.append(f"{what}: block relMSE {block:.2e} > {block_tolerance:.0e}")
    return failures


class Checks:
    """A test's checks, collected so that one failure does not hide the others.
    check() logs each as "ok: ..." or "FAILED: ..."; fail() records failures the test
    found (and logged) itself; finish() fails the test listing them all."""

    def __init__(self):
        self.failures = []

    def check(self, condition, message):
        log(("ok: " if condition else "FAILED: ") + message)
        if not condition:
            self.failures.append(message)
        return condition

    def fail(self, *messages):
        self.failures.extend(messages)

    def finish(self, heading="", separator="; "):
        """Fails the test (AssertionError) with `heading` (where "{count}" is the number
        of failures) followed by the failures joined by `separator`."""
        heading = heading.replace("{count}", str(len(self.failures)))
        check(not self.failures, heading + separator.join(self.failures))


def render_with_cycles_noise(scene, engine='STRATA', multilayer=False):
    """Renders `scene` with Cycles (at its seed), with `engine`, and with Cycles again
    at seed 1 (Cycles' own noise), through render() or, with `multilayer`,
    render_multilayer(). Returns (cycles, engine's, cycles at seed 1): pixels, or
    {pass name: array}. The scene's Cycles seed is left as it was."""
    draw = render_multilayer if multilayer else render
    cycles, t_cycles = draw(scene, 'CYCLES')[:2]
    test, t_test = draw(scene, engine)[:2]
    seed = scene.cycles.seed
    scene.cycles.seed = 1
    other = draw(scene, 'CYCLES')[0]
    scene.cycles.seed = seed
    log(f"Cycles {t_cycles:.2f} s, {engine} {t_test:.2f} s")
    return cycles, test, other


def block_ratios_with_wrong_variant(scene, engine, blocks, set_case, set_wrong):
    """Renders `scene` after set_case() with Cycles (seed 0) and `engine`, then after
    set_wrong() (a variant the test must tell apart) with Cycles at seed 0. Returns
    the block ratios blocks(engine's) / blocks(Cycles') and blocks(wrong variant's) /
    blocks(Cycles')."""
    scene.cycles.seed = 0
    set_case()
    cycles, test = render_against_cycles(scene, engine)
    set_wrong()
    scene.cycles.seed = 0
    wrong_cycles, _ = render(scene, 'CYCLES')
    ref = blocks(cycles)
    return blocks(test) / ref, blocks(wrong_cycles) / ref


def compare_within_cycles_noise(checks, test, cycles, cycles_other, what="", k=8, factor=3, relative=0.01):
    """Checks that every k x k block mean of `test` is within `factor` x Cycles' own
    noise (the largest block difference between `cycles` and `cycles_other`, Cycles
    at another seed) plus `relative` of the block, of Cycles'. All channels of the
    arrays are compared (pass a[..., :3] for colour alone). Returns the check's result."""
    ref = block_mean(cycles, k)
    noise = np.abs(block_mean(cycles_other, k) - ref).max()
    excess = (np.abs(block_mean(test, k) - ref) - (factor * noise + relative * np.abs(ref))).max()
    return checks.check(excess <= 0, f"{what}{k} x {k} blocks within {factor}x Cycles' own noise "
                                     f"(worst excess {excess:+.4f}, Cycles' noise {noise:.4f})")


def check_finite_passes(passes, what):
    """Every pass of {name: array} holds only finite values. render() and
    render_multilayer() run this on every Strata render, so each end-to-end test
    asserts it; tests that read a file another process wrote call it themselves."""
    for name, a in sorted(passes.items()):
        check_finite(a, f"{what}, pass '{name}'")


def check_finite(a, what):
    bad = ~np.isfinite(a)
    if bad.any():
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        check(False, f"{what}: {int(bad.sum())} non-finite values "
              f"(first at row, column, channel {first})")


# ---------------------------------------------------------------------------------
# Scenes
# ---------------------------------------------------------------------------------

def open_cornell():
    bpy.ops.wm.open_mainfile(filepath=CORNELL)
    scene = bpy.context.scene
    # Without the add-on Blender falls back to EEVEE (only when checking a test
    # against Cycles); with it, the file's engine id must have survived.
    check(scene.render.engine == 'STRATA' or not strata_available(),
          f"{CORNELL} opened with engine {scene.render.engine}, not STRATA")
    return scene


def camera_rays(scene, width, height):
    """World-space rays through the pixel centres of the scene's camera (perspective):
    (origin (3,), unit directions (height, width, 3)), rows bottom-up like pixels.
    Built from Camera.view_frame (sensor fit and aspect as Blender renders them); the
    inverse of bpy_extras.object_utils.world_to_camera_view."""
    cam_ob = scene.camera
    check(cam_ob.data.type == 'PERSP', "camera_rays needs a perspective camera")
    tr, br, bl, tl = (np.array(v) for v in cam_ob.data.view_frame(scene=scene))
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    local = (bl[None, None, :] + u[None, :, None] * (br - bl)[None, None, :]
             + v[:, None, None] * (tl - bl)[None, None, :])
    m = cam_ob.matrix_world
    rot = np.array(m.to_3x3().normalized())
    d = local @ rot.T
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    return np.array(m.translation), d


def ray_sphere_distance(origin, dirs, centre):
    """Distance from `centre` to each ray (rays as from camera_rays)."""
    oc = np.asarray(centre, dtype=np.float64) - origin
    t = np.maximum(dirs @ oc, 0.0)
    return np.linalg.norm(oc[None, None, :] - t[..., None] * dirs, axis=-1)


def ray_plane_hit(origin, dirs, axis, value):
    """Where each ray meets the plane coordinate[axis] = value: (points, t) with
    t = inf where the ray does not reach it."""
    dz = dirs[..., axis]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (value - origin[axis]) / dz
    t = np.where(np.isfinite(t) & (t > 0), t, np.inf)
    return origin + np.where(np.isfinite(t), t, 0.0)[..., None] * dirs, t


def erode(mask, pixels):
    """`mask` shrunk by `pixels` in every direction (8-neighbourhood), so a region keeps
    clear of what a pixel filter of that radius blends into it."""
    m = mask.copy()
    for _ in range(pixels):
        p = np.pad(m, 1, constant_values=False)
        m = np.logical_and.reduce([p[1 + dy:p.shape[0] - 1 + dy, 1 + dx:p.shape[1] - 1 + dx]
                                   for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    return m


def sphere_regions(scene, width, height, inner=0.85, margin=2):
    """{label: boolean (height, width) mask} of the pixels that see the inner part of
    each sphere marked with a custom property "bench_region" (blend_scenes/
    materials.py): rays passing within `inner` x its radius of its centre, shrunk by
    `margin` pixels so the pixel filter blends in nothing else. Rows bottom-up like
    pixels; the spheres must not hide one another."""
    origin, dirs = camera_rays(scene, width, height)
    regions = {}
    for ob in sorted(scene.objects, key=lambda o: o.name):
        if "bench_region" not in ob:
            continue
        radius = 0.5 * max(ob.dimensions)
        near = ray_sphere_distance(origin, dirs, ob.matrix_world.translation) < inner * radius
        regions[str(ob["bench_region"])] = erode(near, margin)
    return regions


def empty_scene():
    """The current scene emptied of objects, lights, cameras, materials and worlds."""
    clear_file()
    scene = bpy.context.scene
    if strata_available():
        scene.render.engine = 'STRATA'
    scene.frame_set(1)
    return scene


def ico_sphere(name, radius, subdivisions, material, location=(0.0, 0.0, 0.0)):
    """A flat-shaded ico sphere (flat: no shading normals to disagree about)."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=subdivisions, radius=radius)
    bm.to_mesh(mesh)
    bm.free()
    mesh.materials.append(material)
    ob = bpy.data.objects.new(name, mesh)
    ob.location = location
    bpy.context.scene.collection.objects.link(ob)
    return ob


def uv_sphere(name, location, material, radius, u_segments, v_segments):
    """A smooth-shaded UV sphere object (bmesh's create_uvsphere), linked to the scene."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=u_segments, v_segments=v_segments, radius=radius)
    bm.to_mesh(mesh)
    bm.free()
    for poly in mesh.polygons:
        poly.use_smooth = True
    mesh.materials.append(material)
    ob = bpy.data.objects.new(name, mesh)
    ob.location = location
    bpy.context.scene.collection.objects.link(ob)
    return ob


def add_mesh(op, name, material, **kwargs):
    """Runs the mesh primitive operator `op` with `kwargs` and names its object `name`,
    with `material` in its first slot."""
    op(**kwargs)
    ob = bpy.context.object
    ob.name = name
    ob.data.materials.append(material)
    return ob


def node_material(name, build):
    """A material whose Surface is the node `build(nodes, links)` returns (in a tree
    that starts empty)."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(build(nodes, links).outputs[0], out.inputs["Surface"])
    return mat


def bsdf_material(name, node_type, **inputs):
    """A material of one BSDF node of type `node_type` (GGX) with the given input values."""
    def build(nodes, links):
        node = nodes.new(node_type)
        node.distribution = 'GGX'
        for socket, value in inputs.items():
            node.inputs[socket].default_value = value
        return node
    return node_material(name, build)


def set_filter_glossy(scene, value):
    """Filter Glossy (blur_glossy) in Cycles and, where it has it, Strata."""
    scene.cycles.blur_glossy = value
    if hasattr(scene.strata, "blur_glossy"):
        scene.strata.blur_glossy = value


def camera_above(scene, height, lens=50.0):
    """A camera made by camera_add at (0, 0, height), looking straight down: the
    scene's camera."""
    bpy.ops.object.camera_add(location=(0.0, 0.0, height))
    scene.camera = bpy.context.object
    scene.camera.data.lens = lens
    return scene.camera


def camera(scene, location, rotation, *, type='PERSP', lens=35.0, ortho_scale=2.0,
           shift=(0.0, 0.0), sensor_width=36.0):
    cam = bpy.data.cameras.new("Camera")
    cam.type = type
    cam.lens = lens
    cam.ortho_scale = ortho_scale
    cam.shift_x, cam.shift_y = shift
    cam.sensor_fit = 'AUTO'
    cam.sensor_width = sensor_width
    cam.clip_start = 0.01
    cam.clip_end = 1000.0
    ob = bpy.data.objects.new("Camera", cam)
    ob.location = location
    ob.rotation_euler = rotation
    scene.collection.objects.link(ob)
    scene.camera = ob
    return ob


# The pbrt-v4 analytic scene (pbrt-v4's furnace tests): inside a diffuse sphere of radius
# 1 and albedo 0.5, a point light of intensity pi W/sr at the centre. Blender's point
# light of radius 0 has intensity P / (4 pi) W/sr (Cycles 3.4's light units), so
# intensity pi needs P = 4 pi^2 W. Irradiance on the sphere: E = I / r^2 = pi; direct
# radiance rho E / pi = 0.5; each further diffuse bounce adds half of the previous
# term (the sphere sees only itself, uniformly lit), so with at most n diffuse
# bounces after the first hit L = 0.5 (1 + 0.5 + ... + 0.5^n) = 1 - 0.5^(n + 1),
# and L = 1 without a limit.
FURNACE_POINT_POWER = 4.0 * math.pi ** 2


def furnace_point_expected(diffuse_bounces):
    return 1.0 - 0.5 ** (diffuse_bounces + 1)


def build_furnace_point(power=FURNACE_POINT_POWER, albedo=0.5):
    scene = empty_scene()
    world(scene, (0.0, 0.0, 0.0))
    # Subdivision 5: 20480 flat facets whose centres lie within 2e-4 of radius 1,
    # far below the tolerances that use this scene.
    ico_sphere("FurnaceSphere", 1.0, 5, diffuse_material("Half", (albedo,) * 3))
    light = bpy.data.lights.new("CentreLight", 'POINT')
    light.energy = power
    light.shadow_soft_size = 0.0
    light.color = (1.0, 1.0, 1.0)
    lob = bpy.data.objects.new("CentreLight", light)
    scene.collection.objects.link(lob)
    camera(scene, (0.0, 0.0, 0.0), (math.radians(80), 0.0, math.radians(30)), lens=20.0)
    return scene


def build_white_furnace():
    """A convex diffuse sphere of albedo 1 under a uniform world of radiance 1: the
    sphere sees only the world, so every pixel, sphere or background, is 1 with any
    number of bounces >= 0."""
    scene = empty_scene()
    world(scene, (1.0, 1.0, 1.0), 1.0)
    ico_sphere("WhiteSphere", 1.0, 5, diffuse_material("White", (1.0, 1.0, 1.0)))
    camera(scene, (0.0, -4.0, 0.0), (math.pi / 2, 0.0, 0.0), lens=50.0)
    return scene


def add_nan_location_object(scene, name):
    """Adds a one-triangle mesh object `name` whose location is NaN (Blender keeps it):
    its matrix has no meaning, a scene the render must refuse, naming the object.
    (A NaN vertex position is not fatal: its triangles are dropped with a warning.)"""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([(1.0, 2.0, 1.0), (2.0, 2.0, 1.0), (1.5, 2.0, 2.0)], [], [(0, 1, 2)])
    mesh.materials.append(diffuse_material(name + "Material", (0.8, 0.8, 0.8)))
    ob = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(ob)
    ob.location = (float("nan"), 0.0, 0.0)
    check(ob.location.x != ob.location.x, f"Blender did not keep the NaN location: {ob.location}")
    return ob


# ---------------------------------------------------------------------------------
# Subprocesses
# ---------------------------------------------------------------------------------

def blender_subprocess(cli_args, timeout=300):
    """Runs a fresh `blender -b` with BLENDER_USER_SCRIPTS as this test has it.
    Returns (exit status, stdout + stderr)."""
    cmd = [bpy.app.binary_path, "-b", *cli_args]
    log("running: " + " ".join(cmd))
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout, env=dict(os.environ))
    return proc.returncode, proc.stdout


def save_blend(path):
    bpy.context.preferences.filepaths.save_version = 0
    bpy.ops.wm.save_as_mainfile(filepath=path, copy=True, relative_remap=False)
