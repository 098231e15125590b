"""Render cost of scene.strata.watertight_intersection: each bench scene rendered with
the setting off and on, alternating, in one Blender process; prints the process CPU
time of each render (the machine is shared: CPU time moves less than wall time) and
the ratio of the medians.

    blender -b --factory-startup --addons strata --python bench/watertight_cost.py -- \\
        [--scenes cornell,caustic,manylights,normalmap] [--resolution 128] [--samples 64] [--rounds 3]
"""
import argparse
import os
import statistics
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "blend_scenes"))
import matched_settings  # noqa: E402


def render_cpu_seconds():
    t0 = time.process_time()
    bpy.ops.render.render()
    return time.process_time() - t0


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--scenes", default="cornell,caustic,manylights,normalmap")
    p.add_argument("--resolution", type=int, default=128)
    p.add_argument("--samples", type=int, default=64)
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
    for name in args.scenes.split(","):
        bpy.ops.wm.open_mainfile(filepath=os.path.join(HERE, "..", "blend_scenes", name + ".blend"))
        scene = bpy.context.scene
        scene.render.engine = 'STRATA'
        scene.render.filepath = os.path.join(bpy.app.tempdir, "watertight_cost")
        matched_settings.apply(scene, samples=1, resolution=(args.resolution,) * 2, threads=2)
        render_cpu_seconds()  # warm-up: first export, textures
        matched_settings.apply(scene, samples=args.samples, resolution=(args.resolution,) * 2, threads=2)
        times = {False: [], True: []}
        for _ in range(args.rounds):
            for watertight in (False, True):
                scene.strata.watertight_intersection = watertight
                times[watertight].append(render_cpu_seconds())
        off, on = statistics.median(times[False]), statistics.median(times[True])
        print(f"watertight_cost {name}: off {' '.join(f'{t:.3f}' for t in times[False])} s, "
              f"on {' '.join(f'{t:.3f}' for t in times[True])} s; median on / off {on / off:.3f}", flush=True)


main()
