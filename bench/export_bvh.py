"""Scene export + BVH build time for a 1M-triangle mesh: Strata against Cycles.

    blender -b --factory-startup --addons strata --python bench/export_bvh.py -- \
        [--quick] [--triangles 1000000] [--repeats 3] [--threads 2] [--out bench/results]

The scene (built here, nothing read from disk): a heightfield grid of
--triangles triangles (quads, which both engines split into two triangles each;
a wavy surface so the BVH is not degenerate), a sun lamp, a camera, a black world.

Method: each engine renders the scene at 16 x 16 pixels with 1 sample, so the
render itself costs next to nothing and the wall time of bpy.ops.render.render() is
dominated by the work that depends on the mesh: reading it from Blender (Strata:
depsgraph export with foreach_get; Cycles: its sync), building the BVH, freeing it.
The same render with the mesh hidden (hide_render) is the baseline for everything
else (engine start-up, result allocation, the 1-sample render). Export + BVH =
median(with mesh) - median(without mesh) over --repeats renders each, after one
warm-up render per engine. Cycles also reports its own "synchronization_time" in
the render's metadata (read from the saved EXR); it is printed alongside as a
check of the subtraction (it covers Cycles' sync including its BVH build, the
closest Cycles has to "export + BVH"). With STRATA_VERBOSE=1 in the environment
(bench/run.sh sets it) the add-on prints its own export and session (BVH build)
times, shown likewise for Strata.
The ratio reported is Strata / Cycles (below 1: Strata is faster).

Peak memory (unless --no-memory): three fresh Blenders build the same scene; one
stops there (baseline), one renders it with Strata, one with Cycles. Reported: the
render's peak RSS above the RSS before it (VmHWM reset through /proc/self/clear_refs
once the scene is built, so the build's temporaries do not hide it), each
process's peak RSS (wait4), Strata's own accounting
(strata.<layer>.memory_bytes in the EXR header) and Cycles' own peak (its status
line's "Peak:").

--quick: 20,000 triangles and 1 repeat, to check the script runs.
"""
import argparse
import contextlib
import io
import os
import re
import shlex
import subprocess
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "tests", "blender"))
import strata_test_utils as U  # noqa: E402


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="export_bvh.py")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--triangles", type=int)
    p.add_argument("--repeats", type=int)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    p.add_argument("--no-memory", action="store_true", help="skip the peak memory runs")
    p.add_argument("--memory-child", help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.triangles is None:
        a.triangles = 20_000 if a.quick else 1_000_000
    if a.repeats is None:
        a.repeats = 1 if a.quick else 3
    a.command = "blender -b --factory-startup --addons strata --python bench/export_bvh.py -- " \
        + " ".join(shlex.quote(x) for x in argv)
    return a


def heightfield(name, triangles):
    """A grid of n x n quads (2 n^2 >= triangles) over [-1, 1]^2 with a wavy height,
    built with foreach_set (no Python loop per vertex)."""
    n = int(np.ceil(np.sqrt(triangles / 2.0)))
    v = n + 1
    xs = np.linspace(-1.0, 1.0, v)
    gx, gy = np.meshgrid(xs, xs, indexing="xy")
    gz = 0.05 * np.sin(9.0 * gx) * np.cos(7.0 * gy)
    co = np.stack([gx, gy, gz], axis=-1).astype(np.float32).ravel()
    i = np.arange(n)
    base = (i[None, :] + i[:, None] * v).ravel()           # lower-left vertex of each quad
    quads = np.stack([base, base + 1, base + v + 1, base + v], axis=-1).astype(np.int32)
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(v * v)
    mesh.vertices.foreach_set("co", co)
    mesh.loops.add(quads.size)
    mesh.loops.foreach_set("vertex_index", quads.ravel())
    mesh.polygons.add(n * n)
    mesh.polygons.foreach_set("loop_start", np.arange(0, quads.size, 4, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(n * n, 4, dtype=np.int32))
    mesh.update()
    mesh.validate()
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    return ob, 2 * n * n


def seconds_of(stamp):
    """Blender's "MM:SS.ss" or "HH:MM:SS.ss" time stamps in seconds."""
    total = 0.0
    for part in stamp.split(":"):
        total = total * 60.0 + float(part)
    return total


def build_scene(args):
    scene = U.empty_scene()
    U.world(scene, (0.0, 0.0, 0.0))
    mesh_ob, tris = heightfield("Heightfield", args.triangles)
    mesh_ob.data.materials.append(U.diffuse_material("Grey", (0.5, 0.5, 0.5)))
    sun = bpy.data.lights.new("Sun", 'SUN')
    sun.energy = 3.0
    sun_ob = bpy.data.objects.new("Sun", sun)
    scene.collection.objects.link(sun_ob)
    U.camera(scene, (0.0, -3.0, 2.0), (np.radians(56), 0.0, 0.0), lens=35.0)
    U.matched_settings.apply(scene, samples=1, seed=0, resolution=(16, 16),
                             threads=args.threads, filter_type='BOX', filter_width=1.0)
    return scene, mesh_ob, tris


# ---- peak memory (issue 3) ---------------------------------------------------------------

MEMORY_TAG = "bench-memory:"


def memory_child(args):
    """In a fresh Blender: build the scene and render it once with args.memory_child
    (NONE: build only, the baseline). Prints the engine's own figures."""
    scene, _, tris = build_scene(args)
    engine = args.memory_child
    import gc
    gc.collect()
    # Reset the process's peak RSS (VmHWM) to its current RSS (Linux >= 4.0), so the
    # peak read after the render is the render's, not the scene build's.
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    before = proc_status_kib("VmRSS")
    if engine == "NONE":
        print(f"{MEMORY_TAG} triangles {tris} rss_before_kib {before} "
              f"hwm_after_kib {proc_status_kib('VmHWM')}", flush=True)
        return
    _, seconds = U.render(scene, engine)
    peak = proc_status_kib("VmHWM")
    meta = U.render_metadata(prefix="strata." if engine == "STRATA" else "cycles.")
    print(f"{MEMORY_TAG} triangles {tris} seconds {seconds:.3f} rss_before_kib {before} "
          f"hwm_after_kib {peak} " + " ".join(f"{k} {v}" for k, v in meta.items()), flush=True)


def proc_status_kib(field):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"no {field} in /proc/self/status")


def memory_runs(args):
    """Peak resident memory of a fresh Blender that builds the 1M-triangle scene and
    renders it once, per engine, against one that only builds it; plus each
    engine's own figure: Strata's memory_bytes (its accounting of scene, BVH and
    film, EXR field strata.<layer>.memory_bytes), Cycles' "Peak:" from its status
    line (its own device-memory accounting) and Blender's guarded-allocator peak
    "(Peak ...)" of the same lines."""
    out = {}
    for engine in ("NONE", "STRATA", "CYCLES"):
        cmd = [bpy.app.binary_path, "-b", "--factory-startup", "--addons", "strata",
               "--python-exit-code", "1", "--python", os.path.abspath(__file__), "--",
               "--memory-child", engine, "--triangles", str(args.triangles),
               "--threads", str(args.threads)]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, env=dict(os.environ))
        text = proc.stdout.read()
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        U.check(proc.returncode == 0, f"memory run {engine} failed:\n{text[-3000:]}")
        line = next((l for l in text.splitlines() if l.startswith(MEMORY_TAG)), "")
        fields = line[len(MEMORY_TAG):].split()
        own = dict(zip(fields[0::2], fields[1::2]))
        cycles_peaks = [float(m) for m in re.findall(r"Peak:\s*([0-9.]+)M", text)]
        blender_peaks = [float(m) for m in re.findall(r"\(Peak ([0-9.]+)M\)", text)]
        out[engine] = dict(rss_mib=usage.ru_maxrss / 1024.0, own=own,
                           cycles_peak_mib=max(cycles_peaks) if cycles_peaks else None,
                           blender_peak_mib=max(blender_peaks) if blender_peaks else None)
        print(f"bench: memory {engine}: peak RSS {out[engine]['rss_mib']:.1f} MiB, {own}, "
              f"Cycles Peak {out[engine]['cycles_peak_mib']}, Blender peak "
              f"{out[engine]['blender_peak_mib']}", flush=True)
    for r in out.values():
        r["render_peak_mib"] = (int(r["own"]["hwm_after_kib"]) -
                                int(r["own"]["rss_before_kib"])) / 1024.0
    s, c, n = out["STRATA"], out["CYCLES"], out["NONE"]
    strata_own = float(s["own"].get("memory_bytes", "nan")) / 2**20
    strata_peak = float(s["own"].get("peak_memory_bytes", "nan")) / 2**20
    tris = int(s["own"].get("triangles", args.triangles))
    lines = ["", "### Peak memory of one render of the scene above", "",
             "Each in a fresh `blender -b` that builds the scene and, but for the baseline, "
             "renders it once (16 x 16 px, 1 sample). Render peak = the process's peak RSS "
             "during the render (VmHWM, reset with /proc/self/clear_refs after the scene was "
             "built) - its RSS before the render. Process peak RSS (wait4) includes the "
             "scene build's temporaries.", "",
             "| | render peak above RSS before (MiB) | process peak RSS (MiB) | "
             "engine's own figure (MiB) |",
             "|---|---:|---:|---:|",
             f"| baseline (scene built, no render) | {n['render_peak_mib']:.1f} | "
             f"{n['rss_mib']:.1f} | |",
             f"| Strata | {s['render_peak_mib']:.1f} | {s['rss_mib']:.1f} | {strata_peak:.1f} peak "
             f"(peak_memory_bytes: scene description, scene with the BVH at its build peak, "
             f"film), {strata_own:.1f} while rendering (memory_bytes; "
             f"{strata_own * 2**20 / tris:.0f} B per triangle) |",
             f"| Cycles | {c['render_peak_mib']:.1f} | {c['rss_mib']:.1f} | "
             f"{fmt_mib(c['cycles_peak_mib'])} (its status line's Peak) |", "",
             f"Strata's own peak / its render peak: "
             f"{ratio_or_na(strata_peak, s['render_peak_mib'])} (the rest is Blender's side of "
             f"the export: evaluated meshes, loop triangles, numpy arrays); "
             f"Strata / Cycles, render peak: "
             f"{ratio_or_na(s['render_peak_mib'], c['render_peak_mib'])}"
             + (f", own peaks: {strata_peak / c['cycles_peak_mib']:.2f}"
                if c['cycles_peak_mib'] else "") + ".", ""]
    return lines


def ratio_or_na(a, b):
    """a / b, or n/a when b is within RSS noise (below 1 MiB)."""
    return f"{a / b:.2f}" if b >= 1.0 else "n/a (below 1 MiB)"


def fmt_mib(x):
    return "n/a" if x is None else f"{x:.1f}"


def main():
    args = parse_args()
    U.require_strata()
    if args.memory_child:
        memory_child(args)
        return
    scene, mesh_ob, tris = build_scene(args)

    results = {}
    for engine in ("STRATA", "CYCLES"):
        scene.render.engine = engine
        mesh_ob.hide_render = False
        U.render(scene, engine)   # warm-up
        times = {}
        sync = []   # the engine's own figure, seconds
        for with_mesh in (True, False):
            mesh_ob.hide_render = not with_mesh
            ts = []
            for _ in range(args.repeats):
                out = io.StringIO()
                with contextlib.redirect_stdout(out):
                    _, t = U.render(scene, engine)
                sys.stdout.write(out.getvalue())
                ts.append(t)
                own = re.search(r"Strata: export ([0-9.]+) ms, session ([0-9.]+) ms",
                                out.getvalue())
                if engine == "STRATA" and with_mesh and own:
                    sync.append((float(own.group(1)) + float(own.group(2))) / 1e3)
                if engine == "CYCLES" and with_mesh:
                    path = U.tmp_path("cycles_meta.exr")
                    U.save_render_result(scene, path)
                    attrs = U.exr_strings(path)
                    stamp = next((v for k, v in attrs.items()
                                  if k.endswith("synchronization_time")), None)
                    if stamp:
                        sync.append(seconds_of(stamp))
            times[with_mesh] = float(np.median(ts))
            print(f"bench: {engine} {'with' if with_mesh else 'without'} the mesh: "
                  f"{', '.join(f'{t:.3f}' for t in ts)} s", flush=True)
        results[engine] = dict(with_mesh=times[True], without=times[False],
                               export_bvh=times[True] - times[False],
                               sync=float(np.median(sync)) if sync else None)

    s, c = results["STRATA"], results["CYCLES"]
    lines = ["## Scene export + BVH build: Strata against Cycles", "",
             f"Command: `{args.command}`", "",
             f"{tris:,} triangles ({tris // 2:,} quads), 16 x 16 px, 1 sample, "
             f"{args.threads} threads, median of {args.repeats} render(s) each after a warm-up. "
             "Export + BVH = render time with the mesh - render time with the mesh hidden.", "",
             "| engine | with mesh (s) | without (s) | export + BVH (s) | "
             "engine's own figure (s): Strata export + session, Cycles synchronization |",
             "|---|---:|---:|---:|---:|"]
    for engine, label in (("STRATA", "Strata"), ("CYCLES", "Cycles")):
        r = results[engine]
        own = f"{r['sync']:.3f}" if r["sync"] is not None else "n/a"
        lines.append(f"| {label} | {r['with_mesh']:.3f} | {r['without']:.3f} | "
                     f"{r['export_bvh']:.3f} | {own} |")
    ratio = s["export_bvh"] / c["export_bvh"] if c["export_bvh"] > 0 else float("nan")
    lines += ["", f"Ratio Strata / Cycles (export + BVH): {ratio:.3f}", ""]
    if not args.no_memory:
        lines += memory_runs(args)
    os.makedirs(args.out, exist_ok=True)
    md = os.path.join(args.out, "export_bvh_quick.md" if args.quick else "export_bvh.md")
    with open(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"bench: wrote {md}")


main()
