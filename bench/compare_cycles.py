"""Speed against error: Strata and Cycles side by side on every scene in blend_scenes/.

    blender -b --factory-startup --addons strata --python bench/compare_cycles.py -- \
        [--quick] [--scenes cornell,...] [--resolution 128] [--samples 16,64,256,1024] \
        [--ref-samples 4096] [--threads 2] [--filter TYPE[:WIDTH]] [--out bench/results]

(bench/run.sh sets BLENDER_USER_SCRIPTS for a build tree and runs this.)

For each scene, in one Blender process:
1. A Cycles reference at --ref-samples, cached in bench/cache/ under a hash of the
   .blend's bytes, the settings and Blender's version, so it is rendered once per
   machine. It is rendered as two halves with different seeds and averaged; the
   halves' difference estimates the reference's own remaining noise (relMSE of the
   average = relMSE(half 1, half 2) / 4), printed as the "reference floor": errors
   near it are not meaningful.
2. Strata and Cycles at each sample count of the ladder with matched settings
   (blend_scenes/matched_settings.py: resolution, bounces, pixel filter, threads;
   Cycles without denoising, adaptive sampling, filter glossy, clamping or light
   threshold). Each engine first renders one 1-sample warm-up frame (not counted:
   it pays one-off costs such as loading kernels and modules); then the rungs run
   in order, Strata and Cycles in turn at each, so that on a shared machine both
   engines see the same load. Each rung is rendered --seeds times (seeds 0, 1, ...;
   default 2) per engine and its figures are the renders' means: with one seed the
   time ratios moved by ~0.1 between runs (a few bright pixels decide a rung's error).
3. Per render: wall time of bpy.ops.render.render() (scene sync, BVH build, render
   and result write; Blender's start-up excluded), samples per second (pixels x
   samples / time), and relMSE, RMSE and mean-brightness ratio against the
   reference, for Combined.
Outputs: a markdown table (bench/results/compare_cycles.md, also printed) with the
command, machine and commit, and per scene a log-log plot of relMSE against time,
one curve per engine (bench/results/<scene>_error_vs_time.png). Derived figures per
scene: the speed ratio (Strata / Cycles samples per second) at each rung, Strata's
relMSE at Cycles' time, the time ratio to reach equal error (both interpolated on the
log-log curves), the fitted slope of log relMSE against log samples (-1 for an
unbiased estimator; flatter means bias or a noisy reference) and the error floor at
the top rung against the reference floor.

--filter BOX:1 (or GAUSSIAN:1.5, ...) overrides every scene's pixel filter in both
engines; the outputs are then named compare_cycles_<type>*.md/png and the reference
is cached separately (the filter is part of its key).

Each scene also gets a table of the matching passes (MATCHED_PASSES: Cycles' light
passes, which both engines write with one definition) against the reference's own.
Direct and Indirect passes are measured times their Color pass, as the light they
carry (LIGHT_PASS_COLOR), not as Cycles stores them, divided by it.

Strata's rows also carry the render's own metadata (strata.<layer>.* fields the
add-on writes into the EXR header): its reference-free relMSE estimate, shown as
"estimated / true relMSE" (issue 3 wants it within a factor 2 at every rung; the
true relMSE is the relMSE against the reference minus the reference floor, since
the reference's own noise adds to every rung's and is no error of the rung), and
its rays per second, shown against the Embree limit when --embree-limit PATH names
the strata_embree_limit binary: it runs first on its 1M-triangle sphere, then per
scene on that scene's own world-space triangles (written from the evaluated
depsgraph), so the fraction compares like with like.
Scenes in SKIP (compositing: caustic's render plus a compositor tree) are not
benched.

--strata-sampler INDEPENDENT (or SOBOL) picks Strata's sampler, which the add-on
does not expose yet (it wraps the add-on's RenderSettings call in this process);
outputs get a _<sampler> suffix. It compares the samplers on the same machine load.

--light-sampling TREE (or POWER) sets Strata's scene.strata.light_sampling in every
scene (outputs get a _<mode> suffix), to compare the light tree with selection by
power alone (what Cycles 3.4 does) against the same cached reference.

--strata-instanced sets scene.strata.debug_flatten_meshes off: every object an Embree
instance (two-level traversal), as before meshes were flattened; outputs get an
_instanced suffix. Run with and without it for before/after ratios against Cycles.

--quick (for CI, ctest bench_quick): 64 x 64 pixels, samples 16 and 64 (the bottom of
the full ladder), reference 1024 samples. It checks that the harness runs end to end and writes its outputs, and
fails if Strata's relMSE estimate is outside a factor 2 of the true relMSE at any
rung; it asserts nothing about speed (no timing is asserted anywhere).
"""
import argparse
import glob
import hashlib
import itertools
import json
import math
import os
import platform
import re
import shlex
import subprocess
import sys
import time

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "tests", "blender"))
import strata_test_utils as U  # noqa: E402  (rendering, pixel reading, metrics)

ENGINES = ("STRATA", "CYCLES")
# Scenes in blend_scenes/ that render the same image as another one (not benched).
SKIP = {"compositing": "caustic.blend plus a compositor tree; the render is caustic's"}
# Scenes whose own bench settings replace the defaults of a full run (an option given
# on the command line still wins; --quick uses its own for every scene). materials:
# a wide row of ten spheres (its own aspect), reference 4096 samples, ladder up to
# 256 (the 1024 rung alone takes 5 minutes here; --samples 16,64,256,1024 adds it),
# so the full bench stays near 20 minutes on 2 cores with cached references.
# manylights: 104 lamps and 10k emissive triangles cost Cycles ~0.16 s per sample at
# 128^2: 128^2, a 4096-sample reference (~8 minutes, once), ladder up to 256 (the
# 1024 rung takes 4 minutes for both engines).
SCENE_SETTINGS = {"materials": dict(resolution=(512, 90), ref_samples=4096, samples=[16, 64, 256]),
                  "manylights": dict(resolution=128, ref_samples=4096, samples=[16, 64, 256])}
ESTIMATE_FACTOR = 2.0   # issue 3: the estimate within a factor 2 of the true relMSE
# The true relMSE of a rung is its relMSE against the reference minus the reference's
# own (its floor), when that floor is at most this share of it.
REF_FLOOR_SHARE = 0.5
LABEL = {"STRATA": "Strata", "CYCLES": "Cycles"}
REF_SEEDS = (1_000_003, 2_000_003)   # far from the ladder's seeds 0, 1, ...
# The passes both engines write with the same definition (Cycles' light passes, by
# the first bounce; Direct and Indirect divided by Color), measured like Combined.
MATCHED_PASSES = {"DiffDir": "use_pass_diffuse_direct", "DiffInd": "use_pass_diffuse_indirect",
                  "DiffCol": "use_pass_diffuse_color", "GlossDir": "use_pass_glossy_direct",
                  "GlossInd": "use_pass_glossy_indirect", "GlossCol": "use_pass_glossy_color",
                  "TransDir": "use_pass_transmission_direct",
                  "TransInd": "use_pass_transmission_indirect",
                  "TransCol": "use_pass_transmission_color", "Emit": "use_pass_emit",
                  "Env": "use_pass_environment"}
# The Color pass each Direct and Indirect pass is divided by. The bench measures
# their product, the light the pass carries (what a composite multiplies back): the
# divided pass is a ratio over the pixel's samples of one lobe family, so where the
# family covers a sliver of the pixel (a silhouette's edge) it rests on one or two
# samples in the render and in the reference alike, and its relMSE grows with samples
# as more such pixels get their first sample.
LIGHT_PASS_COLOR = {"DiffDir": "DiffCol", "DiffInd": "DiffCol", "GlossDir": "GlossCol",
                    "GlossInd": "GlossCol", "TransDir": "TransCol", "TransInd": "TransCol"}


def script_parser(prog):
    """Blender's arguments after "--" and a parser with the options every bench script
    measured against the cached Cycles reference shares."""
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog=prog)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--resolution", type=int)
    p.add_argument("--ref-samples", type=int)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    p.add_argument("--cache", default=os.path.join(HERE, "cache"))
    return argv, p


def script_command(prog, argv):
    """The command line that ran bench/`prog` with `argv`, for the tables' headers."""
    return (f"blender -b --factory-startup --addons strata --python bench/{prog} -- "
            + " ".join(shlex.quote(x) for x in argv))


def parse_args():
    argv, p = script_parser("compare_cycles.py")
    p.add_argument("--scenes", default="", help="comma-separated names (default: all)")
    p.add_argument("--samples", help="comma-separated ladder")
    p.add_argument("--filter", help="TYPE[:WIDTH], e.g. BOX:1 (default: each scene's own)")
    p.add_argument("--strata-sampler", choices=("SOBOL", "INDEPENDENT"),
                   help="Strata's sampler (the core's RenderSettings.sampler, which the "
                        "add-on does not expose yet: set by wrapping the add-on's call)")
    p.add_argument("--light-sampling", choices=("TREE", "POWER"),
                   help="Strata's scene.strata.light_sampling for every scene (default: "
                        "each file's own, TREE unless saved otherwise); outputs get a "
                        "_<mode> suffix")
    p.add_argument("--strata-instanced", action="store_true",
                   help="every object an Embree instance (scene.strata.debug_flatten_meshes off); "
                        "outputs get an _instanced suffix")
    p.add_argument("--seeds", type=int, default=2,
                   help="renders per engine and rung, seeds 0..N-1; a rung's figures are their "
                        "means (one seed moved the time ratios by ~0.1 between runs)")
    p.add_argument("--embree-limit", metavar="PATH",
                   help="strata_embree_limit binary: run it first and report Strata's rays "
                        "per second as a fraction of its intersect/occluded rates")
    a = p.parse_args(argv)
    a.given = {k for k in ("resolution", "samples", "ref_samples") if getattr(a, k) is not None}
    quick = dict(resolution=64, samples="16,64", ref_samples=1024)
    # 128^2 keeps the full run (every scene, ladder to 1024) well inside 20 minutes on
    # 2 cores once references are cached; --resolution 256 --ref-samples 8192 is 4x.
    full = dict(resolution=128, samples="16,64,256,1024", ref_samples=4096)
    for k, v in (quick if a.quick else full).items():
        if getattr(a, k) is None:
            setattr(a, k, v)
    a.samples = [int(s) for s in a.samples.split(",")]
    a.filter_type = a.filter_width = None
    if a.filter:
        kind, _, width = a.filter.partition(":")
        a.filter_type, a.filter_width = kind.upper(), float(width or 1.0)
    a.command = script_command("compare_cycles.py", argv)
    return a


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True).stdout.strip()
    except OSError:
        commit = "?"
    return (f"{cpu}, {os.cpu_count()} cores, Blender {bpy.app.version_string}, "
            f"commit {commit or '?'}")


def scene_args(name, args):
    """args with the scene's own SCENE_SETTINGS where the command line left them."""
    out = argparse.Namespace(**vars(args))
    if not args.quick:
        for k, v in SCENE_SETTINGS.get(name, {}).items():
            if k not in args.given:
                setattr(out, k, v)
    if isinstance(out.resolution, int):
        out.resolution = (out.resolution, out.resolution)
    return out


def prepare(scene_path, args, samples, seed):
    bpy.ops.wm.open_mainfile(filepath=scene_path)
    scene = bpy.context.scene
    U.matched_settings.apply(scene, samples=samples, seed=seed,
                             resolution=args.resolution,
                             threads=args.threads, filter_type=args.filter_type,
                             filter_width=args.filter_width)
    # The render layer is what is measured, not a scene's composite.
    scene.render.use_compositing = False
    for toggle in MATCHED_PASSES.values():
        setattr(bpy.context.view_layer, toggle, True)
    if getattr(args, "light_sampling", None):   # other benches' args may not have it
        scene.strata.light_sampling = args.light_sampling
    scene.strata.debug_flatten_meshes = not getattr(args, "strata_instanced", False)
    return scene


def render_result_passes(scene):
    """The matched passes of the render just made, read from the Render Result (saved
    as a multilayer EXR after the timed render): {name: (h, w, 3) float64}."""
    path = U.tmp_path(f"passes_{time.perf_counter_ns()}.exr")
    settings = scene.render.image_settings
    settings.file_format = 'OPEN_EXR_MULTILAYER'
    settings.color_depth = '32'
    bpy.data.images["Render Result"].save_render(path, scene=scene)
    layers = U.exr_layers(path)
    os.remove(path)
    layer = layers[bpy.context.view_layer.name]
    return {name: U.rgb(a) for name, a in layer.items() if name in MATCHED_PASSES}


def carried_light(passes):
    """The matched passes as the bench compares them: each Direct and Indirect pass
    times its Color pass (LIGHT_PASS_COLOR), the others as they are."""
    return {name: a * passes[LIGHT_PASS_COLOR[name]] if name in LIGHT_PASS_COLOR else a
            for name, a in passes.items() if LIGHT_PASS_COLOR.get(name, name) in passes}


def pass_errors(passes, ref_passes):
    """relMSE, RMSE and mean / reference of each matched pass the reference has light
    in, the Direct and Indirect passes as the light they carry (carried_light)."""
    passes, ref_passes = carried_light(passes), carried_light(ref_passes)
    out = {}
    for name, ref in ref_passes.items():
        if name not in passes or not ref.mean() > 1e-6:
            continue
        out[name] = dict(relmse=U.rel_mse(passes[name], ref), rmse=U.rmse(passes[name], ref),
                         mean_ratio=float(passes[name].mean() / ref.mean()))
    return out


def reference(scene_path, args):
    """The cached Cycles reference: (pixels, reference floor relMSE, seconds, {matched
    pass: pixels})."""
    scene = prepare(scene_path, args, args.ref_samples // 2, REF_SEEDS[0])
    with open(scene_path, "rb") as f:
        blend_hash = hashlib.sha256(f.read()).hexdigest()
    key = json.dumps(dict(blend=blend_hash, settings=U.matched_settings.describe(scene),
                          samples=args.ref_samples, seeds=REF_SEEDS,
                          blender=bpy.app.version_string), sort_keys=True)
    digest = hashlib.sha256(key.encode()).hexdigest()[:16]
    name = os.path.splitext(os.path.basename(scene_path))[0]
    base = os.path.join(args.cache, f"{name}_{digest}")
    if all(os.path.exists(base + ext) for ext in (".exr", ".json", "_passes.npz")):
        with open(base + ".json") as f:
            meta = json.load(f)
        print(f"bench: {name}: cached reference {base}.exr", flush=True)
        return U.read_image(base + ".exr"), meta["floor_relmse"], meta["seconds"], dict(np.load(base + "_passes.npz"))

    print(f"bench: {name}: rendering the Cycles reference ({args.ref_samples} samples, "
          f"{U.matched_settings.describe(scene)}); cached in {base}.exr", flush=True)
    halves, pass_halves, seconds = [], [], 0.0
    for seed in REF_SEEDS:
        scene.cycles.seed = seed
        pixels, t = U.render(scene, 'CYCLES')
        halves.append(pixels)
        pass_halves.append(render_result_passes(scene))
        seconds += t
    ref = (halves[0] + halves[1]) * 0.5
    ref_passes = {k: 0.5 * (pass_halves[0][k] + pass_halves[1][k]) for k in pass_halves[0]}
    floor = U.rel_mse(halves[0], halves[1]) / 4.0
    os.makedirs(args.cache, exist_ok=True)
    U.write_exr(ref, base + ".exr", scene)
    np.savez(base + "_passes.npz", **ref_passes)
    with open(base + ".json", "w") as f:
        json.dump(dict(key=json.loads(key), floor_relmse=floor, seconds=seconds), f, indent=1)
    return ref, floor, seconds, ref_passes


def true_noise(relmse, floor):
    """The relMSE of an image against the truth: its relMSE against the reference
    minus the reference's own (independent noise adds), None where the reference's
    noise is more than half of it and the difference would be mostly noise itself."""
    return relmse - floor if floor <= REF_FLOOR_SHARE * relmse else None


def run_ladder(scene_path, args, ref, floor=0.0, ref_passes=None):
    rows = []
    for engine in ENGINES:
        scene = prepare(scene_path, args, 1, 0)
        U.render(scene, engine)   # warm-up, not counted
    # Marked objects (blend_scenes/materials.py) measured one by one; at --quick's
    # 32 px they are too small to keep any pixel.
    regions = {k: m for k, m in U.sphere_regions(scene, *args.resolution).items() if m.any()}
    # Rung by rung, both engines in turn: on a shared machine both see the same load.
    for spp in args.samples:
        per_seed = {engine: [] for engine in ENGINES}
        for seed, engine in itertools.product(range(args.seeds), ENGINES):
            scene = prepare(scene_path, args, spp, seed)
            pixels, seconds = U.render(scene, engine)
            U.check_finite(pixels, f"{engine} {spp} spp")
            mean_ratio = float(U.rgb(pixels).mean() / U.rgb(ref).mean())
            row = dict(engine=engine, spp=spp, seconds=seconds,
                       msps=pixels.shape[0] * pixels.shape[1] * spp / seconds / 1e6,
                       relmse=U.rel_mse(pixels, ref), rmse=U.rmse(pixels, ref),
                       mean_ratio=mean_ratio, estimate=None, rays_per_second=None,
                       true_relmse=true_noise(U.rel_mse(pixels, ref), floor))
            if engine == "STRATA":
                meta = U.render_metadata()
                if "relmse_estimate" in meta:
                    row["estimate"] = float(meta["relmse_estimate"])
                if "rays_per_second" in meta:
                    row["rays_per_second"] = float(meta["rays_per_second"])
            row["passes"] = pass_errors(render_result_passes(scene), ref_passes) if ref_passes else {}
            row["regions"] = {label: dict(relmse=U.rel_mse(pixels[m], ref[m]),
                                          mean_ratio=float(U.rgb(pixels[m]).mean()
                                                           / U.rgb(ref[m]).mean()))
                              for label, m in regions.items()}
            est = (f" estimate/true {estimate_ratio(row)}" if row["estimate"] is not None else "")
            print(f"bench: {LABEL[engine]:6s} {spp:6d} spp seed {seed} {seconds:8.3f} s "
                  f"{row['msps']:8.3f} Msamples/s relMSE {row['relmse']:.4e} "
                  f"RMSE {row['rmse']:.4e} mean ratio {mean_ratio:.4f}{est}", flush=True)
            per_seed[engine].append(row)
        for engine in ENGINES:
            rows.append(mean_row(per_seed[engine], floor))
    return rows


def mean_row(rows, floor):
    """One rung of one engine from its renders with different seeds: means of the
    figures (RMSE from the mean squared error; Msamples/s from the mean time), the
    true relMSE from the mean relMSE."""
    def mean(values):
        if isinstance(values[0], dict):
            return {k: mean([v[k] for v in values]) for k in values[0]}
        if any(v is None for v in values):
            return None  # missing for a seed (a Strata estimate: check_estimates reports it)
        if isinstance(values[0], str):
            return values[0]
        return float(np.mean(values))
    out = mean(rows)
    out["rmse"] = float(np.sqrt(np.mean([r["rmse"] ** 2 for r in rows])))
    out["msps"] = float(rows[0]["msps"] * rows[0]["seconds"] / out["seconds"])
    out["spp"] = rows[0]["spp"]
    out["true_relmse"] = true_noise(out["relmse"], floor)
    return out


def loglog_interp(x, xs, ys):
    """y at x on the piecewise-linear log-log curve (xs ascending); None outside."""
    lx, lxs, lys = math.log(x), np.log(xs), np.log(ys)
    if lx < lxs[0] - 1e-12 or lx > lxs[-1] + 1e-12:
        return None
    return float(np.exp(np.interp(lx, lxs, lys)))


def error_of(r):
    """A rung's error for the ratios: its true relMSE (reference floor removed) where
    the reference can judge it, else its relMSE against the reference."""
    return r["true_relmse"] if r["true_relmse"] is not None else r["relmse"]


def derived(rows):
    """Ratios between the engines for one scene, on error_of()."""
    by = {e: sorted((r for r in rows if r["engine"] == e), key=lambda r: r["spp"])
          for e in ENGINES}
    s, c = by["STRATA"], by["CYCLES"]
    out = {}
    out["speed"] = [(a["spp"], a["msps"] / b["msps"]) for a, b in zip(s, c)]
    for name, rs in by.items():
        spp = np.log([r["spp"] for r in rs])
        err = np.log([r["relmse"] for r in rs])
        out[f"slope_{name}"] = float(np.polyfit(spp, err, 1)[0]) if len(rs) > 1 else float("nan")
    # Strata's error at Cycles' times; time for Strata to reach Cycles' errors.
    s_t = [r["seconds"] for r in s]
    s_e = [error_of(r) for r in s]
    at_time, to_error = [], []
    for r in c:
        e = loglog_interp(r["seconds"], s_t, s_e)
        at_time.append((r["spp"], r["seconds"], error_of(r), e))
        # error decreases with time: interpolate time as a function of error
        order = np.argsort(s_e)
        t = loglog_interp(error_of(r), np.array(s_e)[order], np.array(s_t)[order])
        to_error.append((r["spp"], error_of(r), r["seconds"], t))
    out["at_time"] = at_time
    out["to_error"] = to_error
    return out


def fmt(x, spec):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def table(name, args, rows, floor, ref_seconds, d, limit):
    lines = [f"### {name}", "",
             f"{args.resolution[0]}x{args.resolution[1]} px. "
             f"Reference: Cycles, {args.ref_samples} samples ({ref_seconds:.1f} s when rendered); "
             f"its own remaining relMSE (reference floor) {floor:.2e}.", "",
             "| engine | samples | time (s) | Msamples/s | relMSE | true relMSE | RMSE | mean / ref | "
             "estimated / true relMSE | Mrays/s (of the Embree limit) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(rows, key=lambda r: (ENGINES.index(r["engine"]), r["spp"])):
        est = estimate_ratio(r) if r["estimate"] is not None else "n/a"
        rays = "n/a"
        if r["rays_per_second"] is not None:
            rays = f"{r['rays_per_second'] / 1e6:.2f}"
            if limit:
                rays += f" ({r['rays_per_second'] / limit['intersect']:.0%} / " \
                        f"{r['rays_per_second'] / limit['occluded']:.0%} of this scene's; " \
                        f"{r['rays_per_second'] / limit['sphere']['intersect']:.0%} / " \
                        f"{r['rays_per_second'] / limit['sphere']['occluded']:.0%} of the sphere's)"
        lines.append(f"| {LABEL[r['engine']]} | {r['spp']} | {r['seconds']:.3f} | "
                     f"{r['msps']:.3f} | {r['relmse']:.3e} | {fmt(r['true_relmse'], '.3e')} | {r['rmse']:.3e} | "
                     f"{r['mean_ratio']:.4f} | {est} | {rays} |")
    lines += ["", "True relMSE: relMSE minus the reference floor (not shown where the floor is "
              f"above {REF_FLOOR_SHARE:.0%} of it). The ratios below compare true relMSEs "
              "where there are, else relMSEs.", "",
              "| samples | Strata/Cycles samples per second | Cycles time (s) | "
              "Cycles relMSE | Strata relMSE at that time | Strata time to that relMSE (s) | "
              "time ratio Strata/Cycles |", "|---:|---:|---:|---:|---:|---:|---:|"]
    for (spp, ratio), (_, ct, ce, se), (_, _, _, st) in zip(d["speed"], d["at_time"], d["to_error"]):
        lines.append(f"| {spp} | {ratio:.3f} | {ct:.3f} | {ce:.3e} | {fmt(se, '.3e')} | "
                     f"{fmt(st, '.3f')} | {fmt(st / ct if st else None, '.3f')} |")
    top = max(args.samples)
    tops = {r["engine"]: r["relmse"] for r in rows if r["spp"] == top}
    lines += ["", f"Slope of log relMSE against log samples (unbiased: -1): "
              f"Strata {d['slope_STRATA']:.3f}, Cycles {d['slope_CYCLES']:.3f}. "
              f"Error floor at {top} samples: Strata {tops['STRATA']:.3e}, "
              f"Cycles {tops['CYCLES']:.3e}, reference floor {floor:.2e}.", ""]
    return lines


def pass_table(rows):
    """The matched passes, rung by rung: relMSE and mean / reference of both engines."""
    names = [n for n in MATCHED_PASSES if any(n in r["passes"] for r in rows)]
    if not names:
        return []
    lines = ["Matching passes (Cycles' light passes in both engines, against the "
             "reference's; Direct and Indirect times their Color pass, the light they "
             "carry, since divided they are a ratio of the few samples a silhouette's "
             "edge gives a lobe family; passes the reference has no light in are left out):", "",
             "| pass | samples | Strata relMSE | Cycles relMSE | Strata / Cycles relMSE | "
             "Strata mean / ref | Cycles mean / ref |", "|---|---:|---:|---:|---:|---:|---:|"]
    by = {(r["engine"], r["spp"]): r for r in rows}
    for n in names:
        for spp in sorted({r["spp"] for r in rows}):
            s, c = by[("STRATA", spp)]["passes"].get(n), by[("CYCLES", spp)]["passes"].get(n)
            if not s or not c:
                continue
            label = f"{n} x {LIGHT_PASS_COLOR[n]}" if n in LIGHT_PASS_COLOR else n
            lines.append(f"| {label} | {spp} | {s['relmse']:.3e} | {c['relmse']:.3e} | "
                         f"{fmt(s['relmse'] / c['relmse'] if c['relmse'] > 0 else None, '.2f')} | {s['mean_ratio']:.4f} | "
                         f"{c['mean_ratio']:.4f} |")
    return lines + [""]


def region_table(args, rows):
    """Per marked object (sphere_regions): both engines' relMSE against the reference
    and mean / reference at every rung. At the top rung Strata's relMSE near Cycles'
    and both mean ratios near 1 mean the two differ by noise only; Cycles' own
    deviation from 1 shows how far noise (its own and the reference's) moves a ratio."""
    labels = list(rows[0]["regions"])
    by = {(r["engine"], r["spp"]): r for r in rows}
    lines = [f"Per object ({args.resolution[0]}x{args.resolution[1]} px; each sphere's "
             "inner 85 %, 2 px in from its edge):", "",
             "| object | samples | Strata relMSE | Cycles relMSE | Strata / Cycles relMSE | "
             "Strata mean / ref | Cycles mean / ref |", "|---|---:|---:|---:|---:|---:|---:|"]
    for label in labels:
        for spp in args.samples:
            s, c = by[("STRATA", spp)]["regions"][label], by[("CYCLES", spp)]["regions"][label]
            lines.append(f"| {label} | {spp} | {s['relmse']:.3e} | {c['relmse']:.3e} | "
                         f"{fmt(s['relmse'] / c['relmse'] if c['relmse'] > 0 else None, '.2f')} | {s['mean_ratio']:.4f} | "
                         f"{c['mean_ratio']:.4f} |")
    return lines + [""]


def region_plot(name, rows, path):
    """relMSE against time per marked object, both engines, one panel each."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = list(rows[0]["regions"])
    cols = min(5, len(labels))
    nrows = (len(labels) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(3.2 * cols, 2.8 * nrows), dpi=100,
                             squeeze=False)
    for ax, label in zip(axes.ravel(), labels):
        for engine, style in zip(ENGINES, ("o-", "s--")):
            rs = sorted((r for r in rows if r["engine"] == engine), key=lambda r: r["spp"])
            ax.loglog([r["seconds"] for r in rs], [r["regions"][label]["relmse"] for r in rs],
                      style, label=LABEL[engine], ms=3)
        ax.set_title(label, fontsize=9)
        ax.grid(True, which="both", lw=0.3)
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[len(labels):]:
        ax.axis("off")
    axes[0, 0].legend(fontsize=7)
    fig.supxlabel("render wall time (s)")
    fig.supylabel("relMSE against the Cycles reference")
    fig.suptitle(f"{name}: error against time per object")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot(name, rows, floor, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=100)
    for engine, style in zip(ENGINES, ("o-", "s--")):
        rs = sorted((r for r in rows if r["engine"] == engine), key=lambda r: r["spp"])
        ax.loglog([r["seconds"] for r in rs], [r["relmse"] for r in rs], style,
                  label=LABEL[engine])
        for r in rs:
            ax.annotate(str(r["spp"]), (r["seconds"], r["relmse"]), fontsize=7,
                        textcoords="offset points", xytext=(4, 4))
    ax.axhline(floor, color="grey", lw=0.8, ls=":", label="reference floor")
    ax.set_xlabel("render wall time (s)")
    ax.set_ylabel("relMSE against the Cycles reference")
    ax.set_title(f"{name}: error against time")
    ax.grid(True, which="both", lw=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def embree_limit(path, args, mesh=None):
    """Runs strata_embree_limit (on its 1M-triangle sphere, or on the triangles in the
    file `mesh`); {'intersect': rays/s, 'occluded': rays/s, 'output': its lines}.
    --quick: 100k triangles and 1M rays, to check the path runs."""
    cmd = [path, "--threads", str(args.threads)] + (["--mesh", mesh] if mesh else []) \
        + (["--triangles", "100000", "--rays", "1000000"] if args.quick else
           ["--rays", "5000000" if mesh else "20000000"])
    print("bench: " + " ".join(cmd), flush=True)
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    print(out, end="", flush=True)
    limit = {"output": out.strip().replace("\n", "; ")}
    for kind in ("intersect", "occluded"):
        m = re.search(rf"^{kind} ([0-9.]+) Mrays/s", out, re.M)
        U.check(m is not None, f"no '{kind} ... Mrays/s' in the output of {path}")
        limit[kind] = float(m.group(1)) * 1e6
    m = re.search(r"^triangles ([0-9]+)", out, re.M)
    U.check(m is not None, f"no 'triangles N' in the output of {path}")
    limit["triangles"] = int(m.group(1))
    return limit


def write_scene_triangles(scene, path):
    """The evaluated scene's mesh triangles in world space, in strata_embree_limit's
    --mesh format, so the limit is measured on the geometry the render traces."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    positions, triangles, base = [], [], 0
    for inst in depsgraph.object_instances:
        obj = inst.object
        if obj.type != 'MESH' or not obj.visible_camera:
            continue
        mesh = obj.to_mesh()
        mesh.calc_loop_triangles()
        co = np.empty(len(mesh.vertices) * 3, np.float32)
        mesh.vertices.foreach_get("co", co)
        tri = np.empty(len(mesh.loop_triangles) * 3, np.uint32)
        mesh.loop_triangles.foreach_get("vertices", tri)
        obj.to_mesh_clear()
        m = np.array(inst.matrix_world, np.float64)
        co = co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
        positions.append(co.astype(np.float32))
        triangles.append(tri.reshape(-1, 3) + base)
        base += len(co)
    U.check(base > 0, "no mesh to measure the Embree limit on")
    positions, triangles = np.concatenate(positions), np.concatenate(triangles).astype(np.uint32)
    with open(path, "wb") as f:
        f.write(np.array([len(positions), len(triangles)], "<u8").tobytes())
        f.write(positions.astype("<f4").tobytes())
        f.write(triangles.astype("<u4").tobytes())
    return len(triangles)


def scene_limit(binary, scene_path, args):
    """The Embree limit on this scene's own triangles (rays/s by query kind)."""
    prepare(scene_path, args, 1, 0)
    mesh = os.path.join(args.out, "limit_mesh.bin")
    count = write_scene_triangles(bpy.context.scene, mesh)
    limit = embree_limit(binary, args, mesh)
    U.check(limit["triangles"] == count, f"the limit read {limit['triangles']} of {count} triangles")
    os.remove(mesh)
    return limit


def check_estimates(rows_by_scene):
    """Issue 3: Strata's own relMSE estimate within a factor 2 of the true relMSE
    against the reference at every rung of every scene."""
    bad = []
    for name, rows in rows_by_scene.items():
        for r in rows:
            if r["engine"] != "STRATA":
                continue
            if r["estimate"] is None:
                bad.append(f"{name} {r['spp']} spp: no strata.*.relmse_estimate in the EXR")
                continue
            if r["true_relmse"] is None:
                continue   # the reference is too noisy to judge this rung (see true_noise)
            q = r["estimate"] / r["true_relmse"]
            if not (1.0 / ESTIMATE_FACTOR <= q <= ESTIMATE_FACTOR):
                bad.append(f"{name} {r['spp']} spp: estimated / true relMSE = {q:.3f} "
                           f"({r['estimate']:.3e} / {r['true_relmse']:.3e})")
    return bad


def estimate_ratio(r):
    """Estimated / true relMSE of a Strata row, for tables and logs."""
    if r["true_relmse"] is None:
        return f"({r['estimate'] / r['relmse']:.3f}: reference too noisy)"
    return f"{r['estimate'] / r['true_relmse']:.3f}"


def force_strata_sampler(sampler):
    """Makes every Strata render of this process use `sampler`: the add-on builds its
    RenderSettings through strata.engine._core.RenderSettings, which is wrapped."""
    import strata.engine as engine
    core = engine._core
    original = core.RenderSettings

    class _Core:
        def __getattr__(self, name):
            return getattr(core, name)

        @staticmethod
        def RenderSettings(*a, **kw):
            kw["sampler"] = sampler
            return original(*a, **kw)

    engine._core = _Core()
    print(f"bench: Strata's sampler forced to {sampler}", flush=True)


def bench_scenes(names):
    """The .blend files of blend_scenes/ named in the comma-separated `names` (all
    when empty), without those in SKIP."""
    wanted = [s for s in names.split(",") if s]
    scenes = sorted(glob.glob(os.path.join(REPO, "blend_scenes", "*.blend")))
    if wanted:
        scenes = [p for p in scenes if os.path.splitext(os.path.basename(p))[0] in wanted]
    scenes = [p for p in scenes if os.path.splitext(os.path.basename(p))[0] not in SKIP]
    U.check(scenes, f"no scenes matched {wanted or 'blend_scenes/*.blend'}")
    return scenes


def main():
    args = parse_args()
    U.require_strata()
    if args.strata_sampler:
        force_strata_sampler(args.strata_sampler)
    sphere_limit = embree_limit(args.embree_limit, args) if args.embree_limit else None
    scenes = bench_scenes(args.scenes)
    os.makedirs(args.out, exist_ok=True)
    suffix = (f"_{args.filter_type.lower()}" if args.filter_type else "") \
        + (f"_{args.strata_sampler.lower()}" if args.strata_sampler else "") \
        + (f"_{args.light_sampling.lower()}" if args.light_sampling else "") \
        + ("_instanced" if args.strata_instanced else "") \
        + ("_quick" if args.quick else "")
    lines = ["## Strata against Cycles: speed and error", "",
             f"Command: `{args.command}`", "", f"Machine: {machine()}.", "",
             f"Settings: {args.resolution}x{args.resolution} px (scenes in SCENE_SETTINGS: "
             "their own, in their tables), "
             f"{args.threads} threads, "
             "bounces " + ("" if args.filter_type else "and pixel filter ")
             + "from each scene file"
             + (f", pixel filter {args.filter_type} {args.filter_width:g} px" if args.filter_type else "")
             + ", matched in both engines "
             "(blend_scenes/matched_settings.py). Time: wall time of one "
             "bpy.ops.render.render() (sync, BVH, render, result), after a warm-up "
             "render; Blender's start-up excluded. "
             f"Every figure is the mean over {args.seeds} seed{'s' if args.seeds > 1 else ''} per rung "
             "(RMSE from the mean squared error).", ""]
    lines += ["Estimated / true relMSE: Strata's own reference-free estimate (from its "
              "prefix half buffers, the EXR field strata.<layer>.relmse_estimate) over "
              "the true relMSE: the relMSE against the reference minus the reference's own "
              "(the reference floor; independent errors add), not judged where that floor is "
              f"above {REF_FLOOR_SHARE:.0%} of it; issue 3 asks for 0.5-2. Mrays/s: "
              "strata.<layer>.rays_per_second (camera, bounce and shadow rays traced / the "
              "core's render time, so shading, sampling and film work count against it)"
              + (f", and in brackets its fraction of the Embree limit (raw rtcIntersect1 / "
                 f"rtcOccluded1 throughput, incoherent rays: random origins in the middle "
                 f"half of the bounding box, random directions, {args.threads} threads) "
                 f"measured in this run on the scene's own triangles (in each table) and "
                 f"on a {sphere_limit['triangles']}-triangle sphere ({sphere_limit['output']})"
                 if sphere_limit else "")
              + ".", ""]
    rows_by_scene = {}
    t0 = time.perf_counter()
    for path in scenes:
        name = os.path.splitext(os.path.basename(path))[0]
        sargs = scene_args(name, args)
        ref, floor, ref_seconds, ref_passes = reference(path, sargs)
        limit = None
        if sphere_limit:
            limit = dict(scene_limit(args.embree_limit, path, sargs), sphere=sphere_limit)
        rows = run_ladder(path, sargs, ref, floor, ref_passes)
        rows_by_scene[name] = rows
        d = derived(rows)
        lines += table(name, sargs, rows, floor, ref_seconds, d, limit)
        lines += pass_table(rows)
        if limit:
            lines += [f"Embree limit on this scene's {limit['triangles']} triangles: "
                      f"{limit['output']}.", ""]
        png = os.path.join(args.out, f"{name}_error_vs_time{suffix}.png")
        plot(name, rows, floor, png)
        lines += [f"Plot: `{os.path.relpath(png, REPO)}`", ""]
        if rows[0]["regions"]:
            png = os.path.join(args.out, f"{name}_regions_error_vs_time{suffix}.png")
            lines += region_table(sargs, rows) + [f"Plot: `{os.path.relpath(png, REPO)}`", ""]
            region_plot(name, rows, png)
    lines.append(f"Total bench time {time.perf_counter() - t0:.0f} s.")
    md = os.path.join(args.out, f"compare_cycles{suffix}.md")
    with open(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    bad = check_estimates(rows_by_scene)
    with open(md, "a") as f:
        f.write("\nError estimate check (factor %g): %s\n"
                % (ESTIMATE_FACTOR, "; ".join(bad) if bad else "every rung within"))
    print("\n".join(lines))
    print(f"bench: wrote {md}")
    U.check(not bad, "bench: error estimate outside a factor %g of the true relMSE: %s"
            % (ESTIMATE_FACTOR, "; ".join(bad)))

if __name__ == "__main__":   # bench/adaptive.py imports this file for its helpers
    main()
