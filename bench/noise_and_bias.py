"""Noise against bias, per marked object: is an engine's error against the Cycles
reference more than noise?

    blender -b --factory-startup --addons strata --python bench/noise_and_bias.py -- \
        [--quick] [--scene materials] [--samples 1024] [--seeds 1,2] [--ref-samples 4096] \
        [--threads 2] [--out bench/results] [--cache bench/cache]

Each engine renders the scene twice at --samples with the two --seeds (matched
settings, blend_scenes/matched_settings.py). For the whole image and each marked
object (U.sphere_regions: the materials spheres' inner 85 %), with relMSE weights
1 / (ref^2 + 0.01) as everywhere in the bench:
- noise: the relMSE of the two renders' mean from their difference alone,
  mean((A - B)^2 w) / 4 (independent seeds: no bias can enter it);
- against the reference: the relMSE of their mean against the cached Cycles
  reference of compare_cycles.py, which adds any bias and the reference's own noise.
Against the reference minus noise is then bias^2 plus the reference's noise, which
is the same for both engines: an engine whose difference is clearly above the
other's has a bias the other has not. The reference's noise is heavy-tailed where a
rarely picked lobe sees a lamp (one pixel of plastic smooth's highlight held 2/3 of
both engines' excess, the two engines agreeing there within 1 % and 12 % above the
reference), so the last column compares the engines directly: the relMSE of
Strata's mean against Cycles' mean minus both noises, bias^2 between the engines
with no reference in it. Nothing is asserted.

--quick (ctest bench_noise_bias_quick): 32 x 32 px, 16 samples, reference 256
samples, to check the harness runs end to end.
"""
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import compare_cycles as C  # noqa: E402  (matched preparation, references, regions)

U = C.U


def parse_args():
    argv, p = C.script_parser("noise_and_bias.py")
    p.add_argument("--scene", default="materials")
    p.add_argument("--samples", type=int)
    p.add_argument("--seeds", default="1,2", help="two comma-separated seeds")
    a = p.parse_args(argv)
    a.given = {k for k in ("resolution", "ref_samples") if getattr(a, k) is not None}
    quick = dict(resolution=32, samples=16, ref_samples=256)
    full = dict(resolution=128, samples=1024, ref_samples=4096)
    for k, v in (quick if a.quick else full).items():
        if getattr(a, k) is None:
            setattr(a, k, v)
    a.seeds = [int(s) for s in a.seeds.split(",")]
    if len(a.seeds) != 2 or a.seeds[0] == a.seeds[1]:
        p.error("--seeds: two different seeds")
    a.filter_type = a.filter_width = None
    a.command = C.script_command("noise_and_bias.py", argv)
    return a


def noise_and_bias(a, b, ref):
    """(noise, against the reference) relMSEs of the mean of renders a and b."""
    w = 1.0 / (ref * ref + 1e-2)
    return float(((a - b) ** 2 * w).mean() / 4.0), float((((a + b) * 0.5 - ref) ** 2 * w).mean())


def engines_apart(strata, cycles, ref):
    """relMSE of Strata's two-seed mean against Cycles', minus the noise of both means."""
    w = 1.0 / (ref * ref + 1e-2)
    apart = float((((strata[0] + strata[1]) - (cycles[0] + cycles[1])) ** 2 * w).mean() / 4.0)
    return apart - noise_and_bias(*strata, ref)[0] - noise_and_bias(*cycles, ref)[0]


def main():
    args = parse_args()
    U.require_strata()
    path = os.path.join(U.SCENES, args.scene + ".blend")
    sargs = C.scene_args(args.scene, args)
    t0 = time.perf_counter()
    ref, floor, _, _ = C.reference(path, sargs)
    ref = U.rgb(ref)
    renders = {}
    for engine in C.ENGINES:
        for seed in args.seeds:
            scene = C.prepare(path, sargs, args.samples, seed)
            pixels, seconds = U.render(scene, engine)
            U.check_finite(pixels, f"{engine} seed {seed}")
            renders[(engine, seed)] = U.rgb(pixels)
            print(f"bench: {C.LABEL[engine]:6s} seed {seed}: {seconds:.2f} s", flush=True)
    regions = {"whole image": np.ones(ref.shape[:2], dtype=bool)}
    regions.update({k: m for k, m in U.sphere_regions(scene, *sargs.resolution).items() if m.any()})
    lines = ["## Noise against bias: Strata and Cycles", "", f"Command: `{args.command}`", "",
             f"Machine: {C.machine()}.", "",
             f"{args.scene}, {sargs.resolution[0]}x{sargs.resolution[1]} px, {args.samples} samples, seeds "
             f"{args.seeds[0]} and {args.seeds[1]}; reference Cycles {args.ref_samples} samples, its own "
             f"remaining relMSE (whole image) {floor:.2e}.", "",
             "| region | Strata noise | Strata against ref | Cycles noise | Cycles against ref | "
             "Strata (against - noise) | Cycles (against - noise) | Strata against Cycles (- both noises) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, m in regions.items():
        strata = [renders[("STRATA", seed)][m] for seed in args.seeds]
        cycles = [renders[("CYCLES", seed)][m] for seed in args.seeds]
        s, c = noise_and_bias(*strata, ref[m]), noise_and_bias(*cycles, ref[m])
        lines.append(f"| {label} | {s[0]:.2e} | {s[1]:.2e} | {c[0]:.2e} | {c[1]:.2e} | {s[1] - s[0]:.2e} | "
                     f"{c[1] - c[0]:.2e} | {engines_apart(strata, cycles, ref[m]):.2e} |")
    lines += ["", f"Total bench time {time.perf_counter() - t0:.0f} s."]
    os.makedirs(args.out, exist_ok=True)
    md = os.path.join(args.out, f"noise_and_bias_{args.scene}" + ("_quick" if args.quick else "") + ".md")
    with open(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"bench: wrote {md}")


main()
