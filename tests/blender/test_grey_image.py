"""Greyscale image files (Blender's BW colour mode: one channel, 8-bit PNG and float
EXR) on a Lambertian Diffuse BSDF's Color, seen from above with an orthographic
camera under a white world, so each pixel is its albedo. The image is a row of four
dark and four light texels; each half of the frame, away from the blend between
them, must have the grey the file stores in all three channels, within 1 %, with
Closest and Linear interpolation.
(Strata once read a grey file's green as 1: its RGBA copy kept the file's channel
names.)"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
from scene_parts import clear_file, image_plane, world  # noqa: E402

W, H = 64, 32
U.require_strata()
clear_file()
scene = bpy.context.scene
world(scene, (1.0, 1.0, 1.0))

tex, _ = image_plane(scene, 4.0, name="Grey")
tex.extension = 'EXTEND'
U.matched_settings.apply(scene, samples=16, seed=0, resolution=(W, H), threads=2)

# 8 px per texel: Linear blends the halves between the centres of texels 3 and 4.
halves = [np.zeros((H, W), bool) for _ in range(2)]
halves[0][2:-2, 2:26] = True
halves[1][2:-2, 38:-2] = True

# The two texels, written in BW mode (one channel) with the Standard view so the
# file holds known values; the expected albedo is what Blender reads back from it.
source = bpy.data.images.new("Source", 8, 1, alpha=False, float_buffer=True)
source.pixels.foreach_set(np.array([[0.2] * 3 + [1.0]] * 4 + [[0.6] * 3 + [1.0]] * 4, np.float32).ravel())
settings = scene.render.image_settings
scene.view_settings.view_transform = 'Standard'
for fmt, ext in (('PNG', "png"), ('OPEN_EXR', "exr")):
    settings.file_format = fmt
    settings.color_mode = 'BW'
    path = U.tmp_path(f"grey.{ext}")
    source.save_render(path, scene=scene)
    image = bpy.data.images.load(path)
    image.colorspace_settings.name = 'Non-Color'
    stored = np.array(image.pixels[:], np.float32).reshape(8, 4)[[0, 7], 0]
    U.check(stored[1] > stored[0] + 0.1, f"{fmt}: the file holds {stored}")
    tex.image = image
    for interpolation in ('Closest', 'Linear'):
        tex.interpolation = interpolation
        rgb = U.rgb(U.render(scene, 'STRATA')[0])
        for i, m in enumerate(halves):
            mean = rgb[m].mean(axis=0)
            U.log(f"{fmt} {interpolation} texel {i}: {np.round(mean, 4)}, stored {stored[i]:.4f}")
            U.check(np.all(np.abs(mean - stored[i]) <= 0.01 * stored[i]),
                    f"{fmt} {interpolation}: texel {i} renders {mean}, the file holds {stored[i]}")
settings.color_mode = 'RGBA'
U.log("passed")
