"""The lean kernel (issue 7): samples per second of the path tracer specialised for a
scene against the general one, and against Cycles; Strata's rays per second as a
fraction of the Embree limit on the scene's own triangles.

    blender -b --factory-startup --addons strata --python bench/kernel_variants.py -- \
        [--quick] [--scenes cornell,caustic] [--resolution 128] [--samples 256] \
        [--repeats 5] [--threads 2] [--passes] [--embree-limit PATH] [--out bench/results]

Each scene (blend_scenes/, as bench/compare_cycles.py picks them, with its matched
settings) renders once per engine to warm up, then --repeats times in turn:
Strata with the kernel its scene gets (the render's metadata names the variant,
strata.<layer>.kernel), Strata with scene.strata.debug_general_kernel (every scene
feature compiled in: textures, normal maps, dielectrics, first-hit data; the same
image), and Cycles, so all three see the same machine load. --instanced adds the
specialised kernel with every object an Embree instance
(scene.strata.debug_flatten_meshes off: two-level traversal, as before single-user
meshes were flattened). Combined only by
default (the variant then also drops the first-hit data); --passes turns on the
passes compare_cycles.py matches. With --embree-limit, the limit is measured on the
scene's triangles once per round, and its median is the one rays/s are compared with. Reported per configuration: median wall time of
bpy.ops.render.render() and Msamples/s, Strata's core render time and rays/s, and
the ratios of the medians of adjacent runs; nothing is asserted about speed.

--quick (ctest bench_kernel_variants_quick): 32 x 32 px, 8 samples, 1 repeat, Cornell
box, to check the harness runs.
"""
import argparse
import os
import shlex
import statistics
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import compare_cycles as C  # noqa: E402  (scene list, matched preparation, Embree limit)

U = C.U
# (label, engine, general kernel, flatten single-user meshes)
CONFIGS = (("specialised", "STRATA", False, True), ("general", "STRATA", True, True), ("Cycles", "CYCLES", False, True))
INSTANCED = ("instanced", "STRATA", False, False)


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="kernel_variants.py")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--scenes", default="")
    p.add_argument("--resolution", type=int)
    p.add_argument("--samples", type=int)
    p.add_argument("--repeats", type=int)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--passes", action="store_true", help="the matched passes on, as compare_cycles.py")
    p.add_argument("--embree-limit", metavar="PATH")
    p.add_argument("--instanced", action="store_true",
                   help="also the specialised kernel with every object an Embree instance")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    quick = dict(scenes="cornell", resolution=32, samples=8, repeats=1)
    full = dict(scenes="cornell", resolution=128, samples=256, repeats=5)
    for k, v in (quick if a.quick else full).items():
        if not getattr(a, k):
            setattr(a, k, v)
    a.given = {"resolution", "samples"}
    a.filter_type = a.filter_width = None
    a.command = "blender -b --factory-startup --addons strata --python bench/kernel_variants.py -- " \
        + " ".join(shlex.quote(x) for x in argv)
    return a


def prepare(path, args, general, flatten=True):
    scene = C.prepare(path, args, args.samples, 0)
    if not args.passes:
        layer = bpy.context.view_layer
        for toggle in U.ALL_PASS_TOGGLES:
            setattr(layer, toggle, False)
        layer.strata.use_pass_path_classes = False
        layer.strata.light_path_passes.clear()
    scene.strata.debug_general_kernel = general
    scene.strata.debug_flatten_meshes = flatten
    return scene


def render(path, args, name, engine, general, flatten=True):
    scene = prepare(path, args, general, flatten)
    pixels, seconds = U.render(scene, engine)
    U.check_finite(pixels, f"{name} render")
    row = dict(seconds=seconds, msps=pixels.shape[0] * pixels.shape[1] * args.samples / seconds / 1e6)
    if engine == "STRATA":
        meta = U.render_metadata()
        row.update(core=float(meta["render_time"]), rays=float(meta["rays_per_second"]), kernel=meta["kernel"],
                   bvh=int(meta["bvh_memory_bytes"]))
        # A scene that uses every feature (materials.blend) gets the general kernel anyway.
        U.check(not general or ("surface detail" in row["kernel"] and "dielectrics" in row["kernel"]),
                f"{name}: kernel '{row['kernel']}'")
    return row


def main():
    args = parse_args()
    U.require_strata()
    os.makedirs(args.out, exist_ok=True)
    scenes = C.bench_scenes(args.scenes)
    configs = CONFIGS + ((INSTANCED,) if args.instanced else ())
    lines = ["## The lean kernel: specialised against general, and Cycles", "",
             f"Command: `{args.command}`", "", f"Machine: {C.machine()}.", "",
             f"{args.resolution}x{args.resolution} px, {args.samples} samples, {args.threads} threads, "
             f"{'the matched passes' if args.passes else 'Combined only'}, median of {args.repeats} "
             "runs taken in turn. Wall: bpy.ops.render.render(); core: Strata's own render time "
             "(strata.<layer>.render_time), over which its rays/s are counted.", ""]
    for path in scenes:
        name = os.path.splitext(os.path.basename(path))[0]
        sargs = C.scene_args(name, args)
        sargs.samples = args.samples
        for label, engine, general, flatten in configs:
            render(path, sargs, label, engine, general, flatten)   # warm-up
        runs = {label: [] for label, _, _, _ in configs}
        limits = []   # measured in every round too, so it sees the renders' machine load
        for _ in range(args.repeats):
            if args.embree_limit:
                limits.append(C.scene_limit(args.embree_limit, path, sargs))
            for label, engine, general, flatten in configs:
                runs[label].append(render(path, sargs, label, engine, general, flatten))
        limit = None
        if limits:
            limit = {k: statistics.median(x[k] for x in limits) for k in ("intersect", "occluded")}
            limit.update(triangles=limits[0]["triangles"],
                         output=f"median of {len(limits)} runs, intersect "
                                f"{limit['intersect'] / 1e6:.2f} / occluded {limit['occluded'] / 1e6:.2f} Mrays/s; "
                                f"first run: {limits[0]['output']}")
        med = {label: {k: statistics.median(r[k] for r in rows) for k in ("seconds", "msps")}
               for label, rows in runs.items()}
        lines += [f"### {name}", "",
                  "| configuration | kernel | wall (s) | Msamples/s | core (s) | Mrays/s | "
                  "of the Embree limit (intersect / occluded) | BVH bytes |", "|---|---|---:|---:|---:|---:|---:|---:|"]
        for label, _, _, _ in configs:
            rows = runs[label]
            if "kernel" in rows[0]:
                rays = statistics.median(r["rays"] for r in rows)
                frac = (f"{rays / limit['intersect']:.0%} / {rays / limit['occluded']:.0%}" if limit else "n/a")
                strata = (f"{rows[0]['kernel']} | {med[label]['seconds']:.3f} | {med[label]['msps']:.3f} | "
                          f"{statistics.median(r['core'] for r in rows):.3f} | {rays / 1e6:.2f} | {frac} | "
                          f"{rows[0]['bvh']} |")
            else:
                strata = f"(Cycles) | {med[label]['seconds']:.3f} | {med[label]['msps']:.3f} | n/a | n/a | n/a | n/a |"
            lines.append(f"| {label} | {strata}")
        ratio = lambda a, b: statistics.median(x["seconds"] / y["seconds"] for x, y in zip(runs[a], runs[b]))
        lines += ["", f"Time ratios (median over adjacent runs): specialised / general "
                  f"{ratio('specialised', 'general'):.3f}, specialised / Cycles {ratio('specialised', 'Cycles'):.3f}, "
                  f"general / Cycles {ratio('general', 'Cycles'):.3f}"
                  + (f", specialised / instanced {ratio('specialised', 'instanced'):.3f}, "
                     f"instanced / Cycles {ratio('instanced', 'Cycles'):.3f}" if args.instanced else "") + "."]
        if limit:
            lines += ["", f"Embree limit on this scene's {limit['triangles']} triangles: {limit['output']}."]
        lines.append("")
    text = "\n".join(lines)
    print(text, flush=True)
    out = os.path.join(args.out, "kernel_variants" + ("_quick" if args.quick else "") + ".md")
    with open(out, "w") as f:
        f.write(text + "\n")
    print(f"bench: wrote {out}", flush=True)


if __name__ == "__main__":
    main()
