"""Adaptive sampling against Cycles': time to finish and the true error reached.

    blender -b --factory-startup --addons strata --python bench/adaptive.py -- \
        [--quick] [--scenes cornell,...] [--resolution 128] [--thresholds 0.1,0.03,0.01] \
        [--max-samples 4096] [--ref-samples 4096] [--threads 2] [--out bench/results]

For each scene of blend_scenes/ (as bench/compare_cycles.py picks them) and each noise
threshold, Strata and Cycles render with adaptive sampling on at that threshold
(scene.strata / scene.cycles: use_adaptive_sampling, adaptive_threshold,
adaptive_min_samples = 0, automatic in both), at most --max-samples per pixel, with
otherwise matched settings (blend_scenes/matched_settings.py), engines in turn at
each threshold. Measured: wall time of the render and relMSE against the cached
Cycles reference of compare_cycles.py (same key: rendered once per machine), and
time x relMSE, whose inverse is the efficiency (an unbiased renderer's time x
relMSE stays constant as it converges). The Cycles / Strata ratio of time x relMSE
above 1 means Strata reaches a given error sooner. Each threshold is rendered --seeds
times per engine (seeds 0, 1, ...; default 2, engines in turn) and its figures are the
renders' means: at the loose thresholds a render takes 0.2-0.3 s and its error is
one seed's few bright paths, so one seed moved the ratios by ~0.1. Nothing is asserted
about speed.

--quick (ctest bench_adaptive_quick): 32 x 32 px, threshold 0.1, at most 64 samples,
reference 256 samples, to check the harness runs end to end.
"""
import os
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import compare_cycles as C  # noqa: E402  (scene list, matched preparation, references)

U = C.U


def parse_args():
    argv, p = C.script_parser("adaptive.py")
    p.add_argument("--scenes", default="", help="comma-separated names (default: all)")
    p.add_argument("--thresholds", help="comma-separated noise thresholds")
    p.add_argument("--max-samples", type=int)
    p.add_argument("--seeds", type=int, help="renders per engine and threshold (default 2; --quick 1)")
    a = p.parse_args(argv)
    a.given = {k for k in ("resolution", "ref_samples") if getattr(a, k) is not None}
    quick = dict(resolution=32, thresholds="0.1", max_samples=64, ref_samples=256, seeds=1)
    full = dict(resolution=128, thresholds="0.1,0.03,0.01", max_samples=4096, ref_samples=4096, seeds=2)
    for k, v in (quick if a.quick else full).items():
        if getattr(a, k) is None:
            setattr(a, k, v)
    a.thresholds = [float(t) for t in a.thresholds.split(",")]
    a.filter_type = a.filter_width = None
    a.command = C.script_command("adaptive.py", argv)
    return a


def adaptive(scene, engine, threshold):
    """Switches `engine`'s adaptive sampling on at `threshold` (min samples automatic)."""
    settings = scene.strata if engine == "STRATA" else scene.cycles
    settings.use_adaptive_sampling = True
    settings.adaptive_threshold = threshold
    settings.adaptive_min_samples = 0


def run_scene(path, args, ref):
    rows = []
    for engine in C.ENGINES:   # warm-up, not counted
        U.render(C.prepare(path, args, 1, 0), engine)
    for threshold in args.thresholds:
        per_seed = {engine: [] for engine in C.ENGINES}
        for seed in range(args.seeds):
            for engine in C.ENGINES:
                scene = C.prepare(path, args, args.max_samples, seed)
                adaptive(scene, engine, threshold)
                pixels, seconds = U.render(scene, engine)
                U.check_finite(pixels, f"{engine} threshold {threshold} seed {seed}")
                relmse = U.rel_mse(pixels, ref)
                mean_ratio = float(U.rgb(pixels).mean() / U.rgb(ref).mean())
                print(f"bench: {C.LABEL[engine]:6s} threshold {threshold:g} seed {seed}: {seconds:.3f} s, "
                      f"relMSE {relmse:.4e}, mean ratio {mean_ratio:.4f}", flush=True)
                per_seed[engine].append((seconds, relmse, mean_ratio))
        for engine, runs in per_seed.items():
            seconds, relmse, mean_ratio = (sum(x) / len(runs) for x in zip(*runs))
            rows.append(dict(engine=engine, threshold=threshold, seconds=seconds, relmse=relmse,
                             mean_ratio=mean_ratio))
    return rows


def table(name, args, rows, floor):
    by = {(r["engine"], r["threshold"]): r for r in rows}
    lines = [f"### {name}", "", f"{args.resolution[0]}x{args.resolution[1]} px, at most "
             f"{args.max_samples} samples; reference floor {floor:.2e}; means over {args.seeds} "
             f"seed{'s' if args.seeds > 1 else ''}.", "",
             "| threshold | Strata s | Cycles s | Strata relMSE | Cycles relMSE | "
             "Strata mean / ref | Cycles time x relMSE / Strata's |",
             "|---:|---:|---:|---:|---:|---:|---:|"]
    for t in args.thresholds:
        s, c = by[("STRATA", t)], by[("CYCLES", t)]
        lines.append(f"| {t:g} | {s['seconds']:.2f} | {c['seconds']:.2f} | {s['relmse']:.3e} | "
                     f"{c['relmse']:.3e} | {s['mean_ratio']:.4f} | "
                     f"{c['seconds'] * c['relmse'] / (s['seconds'] * s['relmse']):.2f} |")
    return lines + [""]


def main():
    args = parse_args()
    U.require_strata()
    scenes = C.bench_scenes(args.scenes)
    os.makedirs(args.out, exist_ok=True)
    lines = ["## Adaptive sampling: Strata against Cycles", "", f"Command: `{args.command}`", "",
             f"Machine: {C.machine()}.", ""]
    t0 = time.perf_counter()
    for path in scenes:
        name = os.path.splitext(os.path.basename(path))[0]
        sargs = C.scene_args(name, args)
        ref, floor, _, _ = C.reference(path, sargs)
        lines += table(name, sargs, run_scene(path, sargs, ref), floor)
    lines.append(f"Total bench time {time.perf_counter() - t0:.0f} s.")
    md = os.path.join(args.out, "adaptive" + ("_quick" if args.quick else "") + ".md")
    with open(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"bench: wrote {md}")


main()
