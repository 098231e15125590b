"""Renders the current frame and writes OUTPUT_PREFIX.exr and OUTPUT_PREFIX.png.

    blender -b scene.blend -E STRATA --python scripts/write_outputs.py -- OUTPUT_PREFIX

The scene is rendered once with its render engine (what -E chose, or the file's).
The Render Result is then saved twice:
- OUTPUT_PREFIX.exr: multilayer OpenEXR, 32-bit float, every pass of every view
  layer, scene-linear (no view transform);
- OUTPUT_PREFIX.png: the Combined image through the scene's view transform, look,
  exposure and gamma (Blender's colour management), 8-bit RGBA.
Exits with status 1 (and a message on stderr) when the render fails or a file is
not written, so shell scripts and CI see the failure. Use --python-exit-code 1 as
well, so that an exception in this script also gives a non-zero status.
"""
import os
import sys

import bpy


def fail(msg):
    print(f"write_outputs.py: error: {msg}", file=sys.stderr)
    sys.stderr.flush()
    # os._exit: a plain sys.exit inside --python is caught by Blender, which then
    # carries on; the exit status must reach the caller.
    os._exit(1)


def output_prefix():
    argv = sys.argv
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    if len(args) != 1:
        fail("usage: blender -b scene.blend [-E ENGINE] --python write_outputs.py -- OUTPUT_PREFIX")
    return os.path.abspath(bpy.path.abspath(args[0]))


def render(scene):
    """Renders the current frame; returns the Render Result image."""
    failed = []

    def on_cancel(*_):
        failed.append("the render was cancelled")

    bpy.app.handlers.render_cancel.append(on_cancel)
    try:
        # An engine that calls error_set() makes the operator raise RuntimeError.
        result = bpy.ops.render.render(write_still=False, scene=scene.name)
    except RuntimeError as exc:
        fail(f"rendering {scene.name!r} with {scene.render.engine} failed: {exc}")
    finally:
        bpy.app.handlers.render_cancel.remove(on_cancel)
    if result != {'FINISHED'} or failed:
        fail(f"rendering {scene.name!r} with {scene.render.engine} did not finish "
             f"({result}{', ' + failed[0] if failed else ''})")
    image = bpy.data.images.get("Render Result")
    if image is None:
        fail("the render produced no Render Result")
    return image


def save(image, scene, path, **format_settings):
    settings = scene.render.image_settings
    saved = {k: getattr(settings, k) for k in format_settings}
    try:
        for k, v in format_settings.items():
            setattr(settings, k, v)
        image.save_render(path, scene=scene)
    finally:
        for k, v in saved.items():
            setattr(settings, k, v)
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        fail(f"{path} was not written")


def main():
    prefix = output_prefix()
    os.makedirs(os.path.dirname(prefix), exist_ok=True)
    scene = bpy.context.scene
    image = render(scene)
    # Order matters: file_format first, it resets the valid depths and modes.
    save(image, scene, prefix + ".exr", file_format='OPEN_EXR_MULTILAYER',
         color_depth='32', exr_codec='ZIP', color_mode='RGBA', use_preview=False)
    save(image, scene, prefix + ".png", file_format='PNG', color_depth='8',
         color_mode='RGBA', compression=15)
    r = scene.render
    print(f"write_outputs.py: wrote {prefix}.exr and {prefix}.png ({r.engine}, "
          f"{r.resolution_x * r.resolution_percentage // 100}x"
          f"{r.resolution_y * r.resolution_percentage // 100})")


main()
