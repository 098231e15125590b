"""UDIM images (Image source Tiled): a plane whose UVs span
tiles 1001, 1002 and 1003 (u 0 to 3), a Lambertian Diffuse BSDF whose Color is an
Image Texture, seen from above with an orthographic camera under a white world (so
each pixel is its albedo). Tile 1001 is a 4 x 4 red / blue checker, 1002 a green /
white one, 1003 has no file (pink, as Cycles' svm_node_tex_image has it). Each third
of the frame (eroded by 2 px) must have its tile's mean colour, (0.5, 0, 0.5),
(0.5, 1, 0.5) and (1, 0, 1), within 1 % per channel, from files named by the <UDIM>
token and again from the packed tiles; a render of tile 1001 alone (u 0 to 1) must
not show tile 1002's colours. (Cycles 3.4 run headless here renders tile 1001's
checker on all three thirds, so it is not the reference.)"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
from scene_parts import clear_file, image_plane, world  # noqa: E402

W, H = 96, 32
U.require_strata()
clear_file()
scene = bpy.context.scene
world(scene, (1.0, 1.0, 1.0))

# Two tile files beside each other: <dir>/tiles.1001.png and tiles.1002.png.
folder = U.tmp_path("udim")
os.makedirs(folder, exist_ok=True)
for number, (a, b) in ((1001, ((1, 0, 0), (0, 0, 1))), (1002, ((0, 1, 0), (1, 1, 1)))):
    img = bpy.data.images.new(f"tile{number}", 4, 4, alpha=False)
    px = np.array([(a if (x + y) % 2 else b) + (1.0,) for y in range(4) for x in range(4)], dtype=np.float32)
    img.pixels.foreach_set(px.ravel())
    img.filepath_raw = os.path.join(folder, f"tiles.{number}.png")
    img.file_format = 'PNG'
    img.save()
    bpy.data.images.remove(img)
image = bpy.data.images.load(os.path.join(folder, "tiles.1001.png"))
image.source = 'TILED'
image.reload()
U.check(sorted(t.number for t in image.tiles) == [1001, 1002] and "<UDIM>" in image.filepath,
        f"Blender did not find the tiles: {[t.number for t in image.tiles]}, {image.filepath}")

tex, uv = image_plane(scene, 6.0, u_tiles=3, name="Tiles")
tex.image = image
tex.interpolation = 'Closest'
U.matched_settings.apply(scene, samples=16, seed=0, resolution=(W, H), threads=2)

thirds = [np.zeros((H, W), bool) for _ in range(3)]
for i, m in enumerate(thirds):
    m[2:-2, i * W // 3 + 2:(i + 1) * W // 3 - 2] = True


def means(pixels):
    return [U.rgb(pixels)[m].mean(axis=0) for m in thirds]


expected = [np.array(c) for c in ((0.5, 0, 0.5), (0.5, 1, 0.5), (1, 0, 1))]
for how in ("files", "packed"):
    if how == "packed":
        image.pack()
        U.check(len(image.packed_files) == 2, f"{len(image.packed_files)} packed tiles")
        for f in os.listdir(folder):
            os.remove(os.path.join(folder, f))  # only the packed bytes are left
    strata = means(U.render(scene, 'STRATA')[0])
    U.log(f"Strata ({how}): " + "; ".join(f"tile {1001 + i}: {np.round(s, 4)}" for i, s in enumerate(strata)))
    for i, (s, e) in enumerate(zip(strata, expected)):
        U.check(np.all(np.abs(s - e) <= 0.01 * np.maximum(e, 0.05)), f"{how}: tile {1001 + i}: {s}, expected {e}")
# Tile 1001 alone: its UVs never reach tile 1002's green.
for loop, (u, v) in zip(uv.data, ((0, 0), (1, 0), (1, 1), (0, 1))):
    loop.uv = (u, v)
single = U.rgb(U.render(scene, 'STRATA')[0])[2:-2, 2:-2]
U.check(single[..., 1].max() < 1e-3, f"tile 1001 alone shows green {single[..., 1].max()}")
U.log("passed")
