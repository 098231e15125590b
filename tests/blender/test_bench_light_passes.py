"""The bench measures Cycles' Direct and Indirect light passes so that their error
falls with samples (bench/compare_cycles.py: pass_errors).

Cycles stores DiffDir, DiffInd, GlossDir, ... divided by their Color pass: per pixel,
the light of the samples whose first bounce was of that lobe family over their
colour. Where the family covers a sliver of the pixel (the pixel filter's tail
reaching the floor past a sphere's silhouette) that ratio rests on a sample or two,
in the render and in the reference alike, so the relMSE of the divided pass against
the reference grows with samples as more such pixels get their first sample, and one
bright sample decides it (the caustic scene's DiffInd: a floor sample that sees the
lamp in the mirror sphere). Times its Color pass, the pass is the pixel's mean light
of that family, whose error falls as 1 / samples.

The passes here are made as the film makes them, from a model of those pixels: a
48 x 48 image whose pixels the diffuse family covers from all of it down to 1e-4 of
it (log-uniform), colour 0.7, a fifth of the diffuse samples carrying 100 x the light
of the others. Reference: 4096 samples; renders: 256 and 1024 samples, 4 seeds each.
Checks: the bench's relMSE of DiffDir at 1024 samples at most 0.4 x that at 256
(1 / samples: 0.25; the reference's own error adds a little); a DiffDir divided by a
Color 10 % too dark (every pixel 1.1 x too bright) still measures a relMSE of at least
3e-3 and a mean / reference of 1.1. Measured: 0.30 x (2.3e-1 to 7.0e-2; divided, as
the bench measured them before: 4.0 x, 2.8e2 to 1.1e3); 4.7e-3 and 1.100.

    blender -b --factory-startup --python-exit-code 1 --python test_bench_light_passes.py
"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "bench"))
sys.path.insert(0, HERE)
import compare_cycles  # noqa: E402
import strata_test_utils as U  # noqa: E402

SIDE = 48
COVERAGE = np.geomspace(1.0, 1e-4, SIDE * SIDE).reshape(SIDE, SIDE)
ALBEDO = 0.7
BRIGHT_SHARE, BRIGHT, DIM = 0.2, 50.0, 0.5   # incident light of a diffuse sample
REFERENCE_SAMPLES, RUNGS, SEEDS = 4096, (256, 1024), 4
MAX_FALL = 0.4
MIN_BIAS_RELMSE = 3e-3


def rgb(a):
    return np.repeat(a[..., None], 3, axis=2)


def film_passes(rng, samples):
    """DiffDir and DiffCol as the film writes them after `samples` samples per pixel:
    the diffuse samples' light summed and divided by their summed colour (0 where
    there was none), and the colour's mean."""
    diffuse = rng.binomial(samples, COVERAGE)
    bright = rng.binomial(diffuse, BRIGHT_SHARE)
    light = ALBEDO * (BRIGHT * bright + DIM * (diffuse - bright))
    colour = ALBEDO * diffuse
    divided = np.divide(light, colour, out=np.zeros_like(light), where=colour > 0)
    return {"DiffDir": rgb(divided), "DiffCol": rgb(colour / samples)}


def main():
    reference = film_passes(np.random.default_rng(1_000_003), REFERENCE_SAMPLES)
    relmse = {}
    for samples in RUNGS:
        errors = [compare_cycles.pass_errors(film_passes(np.random.default_rng(seed), samples), reference)
                  for seed in range(SEEDS)]
        relmse[samples] = float(np.mean([e["DiffDir"]["relmse"] for e in errors]))
    fall = relmse[RUNGS[1]] / relmse[RUNGS[0]]
    bias = compare_cycles.pass_errors(dict(reference, DiffDir=reference["DiffDir"] * 1.1), reference)["DiffDir"]
    U.log(f"DiffDir relMSE {relmse[RUNGS[0]]:.3e} at {RUNGS[0]} samples, {relmse[RUNGS[1]]:.3e} at "
          f"{RUNGS[1]}: {fall:.3f} x; 1.1 x too bright: relMSE {bias['relmse']:.3e}, "
          f"mean / reference {bias['mean_ratio']:.4f}")
    checks = U.Checks()
    if not fall <= MAX_FALL:
        checks.fail(f"DiffDir's measured relMSE went from {relmse[RUNGS[0]]:.3e} to {relmse[RUNGS[1]]:.3e} "
                    f"({fall:.3f} x) with 4 x the samples of a consistent estimator: at most {MAX_FALL} x")
    if not bias["relmse"] >= MIN_BIAS_RELMSE or abs(bias["mean_ratio"] - 1.1) > 1e-3:
        checks.fail(f"a DiffDir 1.1 x too bright measured relMSE {bias['relmse']:.3e} (at least "
                    f"{MIN_BIAS_RELMSE}), mean / reference {bias['mean_ratio']:.4f} (1.1)")
    checks.finish()
    U.log("OK")


main()
