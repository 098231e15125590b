"""Converged agreement with Cycles on scenes made the ordinary way in Blender.

    blender -b --factory-startup --addons strata --python bench/converged_agreement.py -- \
        [--samples 2048] [--resolution 64] [--out bench/results]

Scenes, each with Blender's default settings where the scene does not set its own
(Filter Glossy 1, default bounces, lamps as Blender makes them):
- cornell: blend_scenes/cornell.blend, its area lamp visible to the camera;
- glass_mirror_box: a Cornell box with a smooth glass and a mirror sphere
  (tests/blender/test_glass_mirror_box.py);
- lowpoly_sun: a sun through a low-poly mirror sphere beside a diffuse one
  (tests/blender/test_filter_glossy.py);
- leaf_cards: alpha cut-outs from an image (tests/blender/test_leaf_cards.py).
Each is rendered by Cycles at seeds 0 and 1 and by Strata at seed 0, all at --samples
with matched settings. Reported: the image mean of Strata and of Cycles' second seed
over Cycles' first, and the RMS and largest difference of 8 x 8 block means against
Cycles' first seed, for Strata and for Cycles' second seed (Cycles against itself).
Agreement: the means within 1 %, and Strata's block differences no larger than Cycles
against itself (their ratio near 1: both are the noise of two independent renders).
Output: a markdown table (<out>/converged_agreement.md, also printed).
"""
import argparse
import os
import subprocess
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests", "blender"))
import strata_test_utils as U  # noqa: E402


def options():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser()
    p.add_argument("--samples", type=int, default=2048)
    p.add_argument("--resolution", type=int, default=64)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    p.add_argument("--scenes", default="", help="comma-separated names (default: all)")
    return p.parse_args(argv)


def cornell():
    bpy.ops.wm.open_mainfile(filepath=os.path.join(ROOT, "blend_scenes", "cornell.blend"))
    return bpy.context.scene, None


def imported(module_name, filter_glossy):
    def build():
        module = __import__(module_name)
        return module.build_scene(), filter_glossy
    return build


SCENES = {
    "cornell": cornell,
    "glass_mirror_box": imported("test_glass_mirror_box", 1.0),
    "lowpoly_sun": imported("test_filter_glossy", 1.0),
    "leaf_cards": imported("test_leaf_cards", None),
}


def render(scene, engine, seed, samples, resolution, filter_glossy):
    U.matched_settings.apply(scene, samples=samples, seed=seed, resolution=(resolution, resolution), threads=2,
                             transparent_bounces=8)
    if filter_glossy is not None:  # Blender's default, which the matched settings turn off
        scene.cycles.blur_glossy = filter_glossy
        scene.strata.blur_glossy = filter_glossy
    scene.render.use_compositing = False
    image, seconds = U.render(scene, engine)
    U.log(f"{engine} seed {seed}: {seconds:.1f} s")
    return U.rgb(image)


def blocks(a, k=8):
    h, w = a.shape[0] // k, a.shape[1] // k
    return a[:h * k, :w * k].reshape(h, k, w, k, 3).mean(axis=(1, 3))


def block_differences(a, ref):
    d = np.abs(blocks(a) - blocks(ref))
    return float(np.sqrt((d ** 2).mean())), float(d.max())


def commit():
    try:
        return subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main():
    opts = options()
    names = [n for n in (opts.scenes.split(",") if opts.scenes else SCENES) if n]
    rows = []
    for name in names:
        scene, filter_glossy = SCENES[name]()
        c0 = render(scene, 'CYCLES', 0, opts.samples, opts.resolution, filter_glossy)
        c1 = render(scene, 'CYCLES', 1, opts.samples, opts.resolution, filter_glossy)
        s0 = render(scene, 'STRATA', 0, opts.samples, opts.resolution, filter_glossy)
        ref = float(c0.mean())
        s_rms, s_max = block_differences(s0, c0)
        c_rms, c_max = block_differences(c1, c0)
        rows.append((name, float(s0.mean()) / ref, float(c1.mean()) / ref, s_rms, c_rms, s_max, c_max))
    lines = [
        "## Converged agreement with Cycles",
        "",
        f"Command: `blender -b --factory-startup --addons strata --python bench/converged_agreement.py -- "
        f"--samples {opts.samples} --resolution {opts.resolution}`",
        "",
        f"Commit {commit()}, Blender {bpy.app.version_string}; {opts.resolution} x {opts.resolution} px, "
        f"{opts.samples} samples, Cycles at seeds 0 and 1, Strata at seed 0, matched settings (Filter Glossy 1 "
        "where the scene is a default Blender scene). Block: 8 x 8 pixel means; differences against Cycles seed 0.",
        "",
        "| scene | Strata mean / Cycles | Cycles seed 1 / seed 0 | block RMS diff Strata | Cycles vs itself | "
        "ratio | largest block diff Strata | Cycles vs itself |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, sm, cm, s_rms, c_rms, s_max, c_max in rows:
        lines.append(f"| {name} | {sm:.4f} | {cm:.4f} | {s_rms:.3e} | {c_rms:.3e} | {s_rms / c_rms:.2f} | "
                     f"{s_max:.3e} | {c_max:.3e} |")
    text = "\n".join(lines) + "\n"
    print(text)
    os.makedirs(opts.out, exist_ok=True)
    with open(os.path.join(opts.out, "converged_agreement.md"), "w") as f:
        f.write(text)


main()
