"""The cost of passes (issue 4): Strata's time per sample with all default path-class
passes plus four custom light path expressions, against Combined alone, on the
caustic scene.

    blender -b --factory-startup --addons strata --python bench/pass_cost.py -- \
        [--quick] [--resolution 128] [--samples 128] [--repeats 5] [--threads 2] \
        [--out bench/results]

Two configurations of blend_scenes/caustic.blend (compositor off):
- "Combined only": no pass besides Combined (Blender's light pass toggles off, the
  path-class passes off, no custom expressions);
- "7 default + 4 custom": the seven default path-class passes and
      Specular Reflection  C <RS> .* L
      All Light            C .* [LB]
      First Diffuse        C D .* [LB]
      Through Glass        C .* <TS> .* [LB]
  compiled with them into one automaton.
Each configuration renders once to warm up, then --repeats times, alternating, so
both see the same machine load. Time per sample = the core's own render time
(strata.<layer>.render_time in the EXR header: sampling and film, without export
and BVH build) / samples; the wall time of the render operator is shown too. The
ratio reported is the median over repeats of (passes / Combined only) per adjacent
pair. Issue 4's target is at most 1.05; it is reported, not asserted.

--quick (ctest bench_pass_cost_quick): 32 x 32 pixels, 8 samples, 1 repeat; checks
the harness runs.
"""
import argparse
import os
import shlex
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "tests", "blender"))
import strata_test_utils as U  # noqa: E402

CUSTOM = (("Specular Reflection", "C <RS> .* L"), ("All Light", "C .* [LB]"),
          ("First Diffuse", "C D .* [LB]"), ("Through Glass", "C .* <TS> .* [LB]"))
TARGET = 1.05


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="pass_cost.py")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--resolution", type=int)
    p.add_argument("--samples", type=int)
    p.add_argument("--repeats", type=int)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    for k, quick, full in (("resolution", 32, 128), ("samples", 8, 128), ("repeats", 1, 5)):
        if getattr(a, k) is None:
            setattr(a, k, quick if a.quick else full)
    a.command = "blender -b --factory-startup --addons strata --python bench/pass_cost.py -- " \
        + " ".join(shlex.quote(x) for x in argv)
    return a


def configure(scene, with_passes):
    layer = scene.view_layers[0]
    for toggle in dir(layer):
        if toggle.startswith("use_pass_") and isinstance(getattr(layer, toggle), bool):
            try:
                setattr(layer, toggle, False)
            except (AttributeError, TypeError):
                pass   # read-only toggles
    layer.use_pass_combined = True
    layer.strata.use_pass_denoising_data = False
    layer.strata.use_pass_path_classes = with_passes
    layer.strata.light_path_passes.clear()
    if with_passes:
        for name, expression in CUSTOM:
            item = layer.strata.light_path_passes.add()
            item.name, item.expression, item.use = name, expression, True


def run(scene, with_passes):
    configure(scene, with_passes)
    _, wall = U.render(scene, 'STRATA')
    meta = U.render_metadata()
    U.check("render_time" in meta, f"no strata.*.render_time in the EXR header: {meta}")
    core = float(meta["render_time"])
    return core, wall


def main():
    args = parse_args()
    U.require_strata()
    bpy.ops.wm.open_mainfile(filepath=os.path.join(U.SCENES, "caustic.blend"))
    scene = bpy.context.scene
    U.matched_settings.apply(scene, samples=args.samples, seed=0,
                             resolution=(args.resolution, args.resolution), threads=args.threads)
    scene.render.use_compositing = False
    for with_passes in (False, True):
        run(scene, with_passes)   # warm-up
    times = {False: [], True: []}
    for _ in range(args.repeats):
        for with_passes in (False, True):
            core, wall = run(scene, with_passes)
            times[with_passes].append((core, wall))
            print(f"bench: {'passes' if with_passes else 'combined'}: core {core:.3f} s, "
                  f"wall {wall:.3f} s", flush=True)
    ratios = [p[0] / c[0] for c, p in zip(times[False], times[True])]
    wall_ratios = [p[1] / c[1] for c, p in zip(times[False], times[True])]
    ratio = float(np.median(ratios))
    per_sample = {k: [t[0] / args.samples * 1e3 for t in v] for k, v in times.items()}
    lines = ["## The cost of passes (caustic scene)", "",
             f"Command: `{args.command}`", "",
             f"Machine: {bench_machine()}.", "",
             f"{args.resolution} x {args.resolution} px, {args.samples} samples, "
             f"{args.threads} threads, {args.repeats} alternating repeats after a warm-up each. "
             "Time per sample: the core's render time (EXR field strata.<layer>.render_time) "
             "/ samples.", "",
             "| configuration | time per sample (ms), median | per repeat (ms) | wall (s), median |",
             "|---|---:|---|---:|"]
    for key, label in ((False, "Combined only"), (True, "7 default + 4 custom path passes")):
        lines.append(f"| {label} | {np.median(per_sample[key]):.2f} | "
                     f"{', '.join(f'{t:.2f}' for t in per_sample[key])} | "
                     f"{np.median([t[1] for t in times[key]]):.3f} |")
    lines += ["", f"Ratio passes / Combined only, time per sample: {ratio:.3f} (median of "
              f"{', '.join(f'{r:.3f}' for r in ratios)}); wall time "
              f"{float(np.median(wall_ratios)):.3f}. Target <= {TARGET}: "
              f"{'met' if ratio <= TARGET else 'NOT met'} (reported, not asserted).", ""]
    os.makedirs(args.out, exist_ok=True)
    md = os.path.join(args.out, "pass_cost_quick.md" if args.quick else "pass_cost.md")
    with open(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"bench: wrote {md}")


def bench_machine():
    import platform
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{cpu}, {os.cpu_count()} cores, Blender {bpy.app.version_string}"


main()
