"""Scenes that once killed Blender render, or fail with a message, and Blender lives.

1. The Cornell box (32 x 32, 4 samples) with linked duplicates of TallBlock (the same
   mesh, so it is instanced, never flattened) scaled to zero along one axis, to zero,
   by 1e-30, and squashed onto a line: an everyday Blender action whose rays Embree
   once aborted on. A fresh `blender -b FILE -f 1` must exit 0, write the frame, every
   pixel finite, and match the box without the duplicates where they do not reach
   (the zero-scaled blocks have no area: the image is the same up to noise).
2. Light path expressions that once froze or crashed Blender, typed into the pass
   list: `C .* D .{64} L` (an automaton of 2^64 states), `((D{64}){64}){64}` and
   100 000 nested parentheses. The add-on's check (run on every redraw of the list)
   must answer within seconds, not ok, naming the problem; a farm render of the file
   must fail with a message naming the pass, never by a signal or a hang.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hostile_scene.py
"""
import os
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata.engine  # noqa: E402  (the add-on, as the UI calls it)

ZERO_SCALES = {"FlatBlock": (1.0, 1.0, 0.0), "ZeroBlock": (0.0, 0.0, 0.0),
               "TinyBlock": (1e-30, 1e-30, 1e-30), "LineBlock": (0.0, 0.0, 1.0)}
BLOW_UPS = {"Doubling": "C .* D .{64} L", "Nested Repeats": "((D{64}){64}){64}",
            "Deep Nesting": "(" * 100000 + "L" + ")" * 100000}


def render_file(path, name, timeout=300):
    out = U.tmp_path(name + "_")
    rc, output = U.blender_subprocess(["--factory-startup", "--addons", "strata", path, "-E", "STRATA",
                                       "-o", out + "#", "-F", "OPEN_EXR", "-f", "1"], timeout=timeout)
    frame = out + "1.exr"
    U.log(f"{name}: exit status {rc}, frame written: {os.path.exists(frame)}")
    return rc, output, frame if os.path.exists(frame) else None


def cornell_file(name, edit):
    scene = U.open_cornell()
    U.matched_settings.apply(scene, samples=4, seed=0, resolution=(32, 32), threads=2)
    edit(scene)
    path = U.tmp_path(name + ".blend")
    U.save_blend(path)
    return path


def add_zero_scaled_duplicates(scene):
    block = bpy.data.objects["TallBlock"]
    for name, scale in ZERO_SCALES.items():
        dup = block.copy()  # shares block.data: an instance of the same mesh
        dup.name = name
        scene.collection.objects.link(dup)
        dup.scale = scale


# ---- 1. zero-scaled instances ------------------------------------------------------------
plain_rc, plain_output, plain_frame = render_file(cornell_file("plain", lambda s: None), "plain")
U.check(plain_rc == 0 and plain_frame, f"the plain Cornell box did not render:\n{plain_output[-3000:]}")
rc, output, frame = render_file(cornell_file("zero_scaled", add_zero_scaled_duplicates), "zero_scaled")
U.check(rc == 0 and frame, f"the zero-scaled duplicates did not render (exit {rc}):\n{output[-3000:]}")
image, plain = U.read_image(frame), U.read_image(plain_frame)
U.check_finite(image, "zero-scaled duplicates")
difference = float(np.abs(image[..., :3].mean() - plain[..., :3].mean()) / plain[..., :3].mean())
U.log(f"mean brightness against the plain box: {difference:.2%} apart")
U.check(difference < 0.05, f"zero-scaled duplicates changed the image's mean by {difference:.2%}")

# ---- 2. expressions that blow up -------------------------------------------------------
for name, expression in BLOW_UPS.items():
    start = time.monotonic()
    ok, message, _ = strata.engine.check_light_path_expression(expression)
    seconds = time.monotonic() - start
    U.log(f"check of {name!r}: {seconds:.2f} s, ok={ok}: {message[:160]}")
    U.check(not ok and message, f"{name!r} was accepted")
    U.check(seconds < 10, f"checking {name!r} took {seconds:.1f} s")
    U.check(len(message) < 400, f"the message for {name!r} quotes too much ({len(message)} characters)")


def add_blow_up_passes(scene):
    layer = bpy.context.view_layer
    layer.strata.use_pass_path_classes = True
    for name, expression in BLOW_UPS.items():
        item = layer.strata.light_path_passes.add()
        item.name, item.expression, item.use = name, expression, True


rc, output, frame = render_file(cornell_file("blow_up", add_blow_up_passes), "blow_up", timeout=120)
U.check(rc > 0, f"the render of blow-up expressions exited with {rc} (negative: a signal)")
U.check(frame is None, "the render of blow-up expressions wrote a frame")
named = [line for line in output.splitlines() if any(f"pass '{n}'" in line for n in BLOW_UPS)]
U.log("lines naming a pass: " + " | ".join(line[:200] for line in named[:3]))
U.check(named, f"no message names a pass:\n{output[-3000:]}")
U.log("passed")
