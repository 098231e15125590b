"""Renders the README's picture: a scene and its default path-class passes, side by side.

    BLENDER_USER_SCRIPTS=build/blender_user_scripts \
    blender -b --factory-startup --addons strata blend_scenes/caustic.blend \
        --python-exit-code 1 --python scripts/docs_picture.py -- docs/passes.png [SIZE SAMPLES]

scripts/docs_picture.sh runs it with the defaults (256 x 256 px, 64 samples, 1 thread).
The open file is rendered once with Strata and its default path-class passes into a
32-bit multilayer EXR in a temporary folder, read back, and laid out as a 4 x 2 sheet:

    Combined        | Emission        | Environment    | Diffuse Direct
    Diffuse Indirect| Caustic         | Glossy Direct  | Glossy Indirect

Every tile is scene-linear and goes through the scene's view transform when the sheet
is saved as PNG, so the passes and the image are on one exposure; the seven passes sum
to Combined. Exits non-zero when the render or the save fails."""
import os
import sys
import tempfile

import bpy
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "blender"))
from strata_test_utils import read_exr  # noqa: E402  (reads Blender's multilayer EXRs)

ORDER = ("Combined", "Emission", "Environment", "Diffuse Direct",
         "Diffuse Indirect", "Caustic", "Glossy Direct", "Glossy Indirect")
GAP = 4  # px between tiles


def fail(message):
    print(f"docs_picture.py: error: {message}", file=sys.stderr)
    sys.stderr.flush()
    os._exit(1)


def arguments():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if not 1 <= len(args) <= 3:
        fail("usage: blender -b FILE --python scripts/docs_picture.py -- OUT.png [SIZE SAMPLES]")
    out = os.path.abspath(args[0])
    size = int(args[1]) if len(args) > 1 else 256
    samples = int(args[2]) if len(args) > 2 else 64
    return out, size, samples


def render_passes(scene, size, samples, folder):
    """{pass name: (h, w, C) float32, rows bottom-up} of one Strata render."""
    r = scene.render
    r.engine = 'STRATA'
    r.resolution_x = r.resolution_y = size
    r.resolution_percentage = 100
    r.use_border = False
    r.film_transparent = False
    r.use_compositing = False
    r.use_sequencer = False
    r.threads_mode = 'FIXED'
    r.threads = 1
    scene.strata.samples = samples
    scene.strata.use_adaptive_sampling = False
    layer = bpy.context.view_layer
    layer.strata.use_pass_path_classes = True
    settings = r.image_settings
    settings.file_format = 'OPEN_EXR_MULTILAYER'
    settings.color_depth = '32'
    settings.exr_codec = 'ZIP'
    r.filepath = os.path.join(folder, "passes")
    r.use_file_extension = True
    try:
        result = bpy.ops.render.render(write_still=True, scene=scene.name)
    except RuntimeError as exc:
        fail(f"the render failed: {exc}")
    path = r.filepath + ".exr"
    if result != {'FINISHED'} or not os.path.isfile(path):
        fail(f"the render did not write {path} ({result})")
    channels = read_exr(path)
    prefix = f"{layer.name}."
    passes = {}
    for name in ORDER:
        keys = [f"{prefix}{name}.{c}" for c in "RGB"]
        if not all(k in channels for k in keys):
            fail(f"{path} has no pass '{name}'")
        passes[name] = np.stack([channels[k] for k in keys], axis=-1)
    return passes


def sheet(passes, size):
    """The 4 x 2 sheet as an RGBA float array, rows bottom-up (Blender's order)."""
    cols, rows = 4, 2
    w, h = cols * size + (cols - 1) * GAP, rows * size + (rows - 1) * GAP
    out = np.ones((h, w, 4), dtype=np.float32)  # white gaps after the view transform
    out[..., :3] = 1.0
    for i, name in enumerate(ORDER):
        col, row = i % cols, i // cols
        y0 = h - (row + 1) * size - row * GAP  # bottom-up rows: the first row on top
        x0 = col * (size + GAP)
        out[y0:y0 + size, x0:x0 + size, :3] = passes[name]
    return out


def main():
    out, size, samples = arguments()
    scene = bpy.context.scene
    with tempfile.TemporaryDirectory(prefix="strata_docs_") as folder:
        passes = render_passes(scene, size, samples, folder)
        total = sum(passes[n] for n in ORDER[1:])
        worst = float(np.max(np.abs(total - passes["Combined"]) /
                             (np.abs(passes["Combined"]) + 1e-3)))
        print(f"docs_picture.py: the passes sum to Combined within {worst:.1e} relative")
        pixels = sheet(passes, size)
        image = bpy.data.images.new("strata_docs_sheet", pixels.shape[1], pixels.shape[0],
                                    alpha=True, float_buffer=True)
        image.pixels.foreach_set(pixels.ravel())
        settings = scene.render.image_settings
        settings.file_format = 'PNG'
        settings.color_mode = 'RGB'
        settings.color_depth = '8'
        settings.compression = 90
        os.makedirs(os.path.dirname(out), exist_ok=True)
        image.save_render(out, scene=scene)  # through the scene's view transform
    if not os.path.isfile(out) or os.path.getsize(out) == 0:
        fail(f"{out} was not written")
    print(f"docs_picture.py: wrote {out}")


main()
