"""User light path expressions on a view layer: each becomes a pass of its name (a
compositor socket of the Render Layers node and a layer of the multilayer EXR)
holding the light of the paths it matches; a malformed one fails the render with a
message naming the pass and the position of the error.

On caustic.blend at 64 x 64 pixels, 64 samples, with the default path-class passes
and four custom ones:
    "Specular Reflection"  C <RS> .* L       light whose first vertex is a mirror-like
                                             reflection (the mirror sphere, the glass
                                             sphere's Fresnel reflection)
    "All Light"            C .* [LB]         every path: must equal Combined
    "First Diffuse"        C D .* [LB]       must equal Diffuse Direct + Diffuse
                                             Indirect + Caustic
    "Through Glass"        C .* <TS> .* [LB] paths refracted at least once
Checks (tolerances as in test_pass_sum.py: 1e-6 relative + 1e-7, float rounding):
- every custom name is an output socket of a Render Layers node for the layer and a
  pass in the EXR;
- "All Light" = Combined and "First Diffuse" = Diffuse Direct + Diffuse Indirect +
  Caustic per pixel;
- "Specular Reflection" is exactly 0 on pixels that see a diffuse wall (2 px clear of
  the spheres' outlines, the pixel filter's reach), above 0.05 on average over the
  mirror sphere, and nowhere above Glossy Direct + Glossy Indirect (it is a subset);
- "Through Glass" is > 0 on the glass sphere and on the caustic spot.
A malformed expression, 'C D (L' in a pass named "Broken":
- bpy.ops.render.render raises, with "Broken" and "position 6" in the message (run
  in a fresh Blender: a failed render sets Blender's exit status to 1);
- a fresh `blender -b broken.blend -o ... -f 1` (a farm's command) exits non-zero,
  prints the same message and writes no image.
Checked by hand with wrong cases: `-- --wrong` swaps the expressions of "All Light"
and "First Diffuse" (both sum checks fail), and makes "Broken" valid ('C D L': the
malformed-expression checks fail).

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_custom_passes.py [-- --wrong]
"""
import os
import re
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
import caustic  # noqa: E402  (blend_scenes/caustic.py: geometry of the scene)

REL_TOLERANCE = 1e-6
ABS_TOLERANCE = 1e-7
RES = 64
WRONG = "--wrong" in U.args()

CUSTOM = {
    "Specular Reflection": "C <RS> .* L",
    "All Light": "C D .* [LB]" if WRONG else "C .* [LB]",
    "First Diffuse": "C .* [LB]" if WRONG else "C D .* [LB]",
    "Through Glass": "C .* <TS> .* [LB]",
}
BROKEN_NAME, BROKEN_EXPRESSION, BROKEN_POSITION = "Broken", ("C D L" if WRONG else "C D (L"), 6

U.require_strata()
checks = U.Checks()


def open_scene():
    bpy.ops.wm.open_mainfile(filepath=os.path.join(U.SCENES, "caustic.blend"))
    scene = bpy.context.scene
    U.matched_settings.apply(scene, samples=64, seed=0, resolution=(RES, RES), threads=2)
    scene.render.use_compositing = False
    layer = bpy.context.view_layer
    layer.strata.use_pass_path_classes = True
    layer.strata.light_path_passes.clear()
    return scene, layer


def add_pass(layer, name, expression):
    item = layer.strata.light_path_passes.add()
    item.name, item.expression, item.use = name, expression, True
    return item


def same(a, b, what):
    a, b = a.astype(np.float64), b.astype(np.float64)
    err = np.abs(a - b)
    bad = err > REL_TOLERANCE * (np.abs(a) + np.abs(b)) + ABS_TOLERANCE
    U.log(f"{what}: largest difference {err.max():.3g}")
    if bad.any():
        y, x, c = (int(i) for i in np.argwhere(bad)[0])
        checks.fail(f"{what}: differ at {int(bad.sum())} pixel channels, first x={x} y={y}: "
                    f"{a[y, x, c]:.7g} against {b[y, x, c]:.7g}")


# ---- custom passes render ------------------------------------------------------------
scene, layer = open_scene()
for name, expression in CUSTOM.items():
    add_pass(layer, name, expression)

# Compositor sockets: a Render Layers node shows the layer's registered passes.
scene.use_nodes = True
tree = scene.node_tree
node = tree.nodes.new("CompositorNodeRLayers")
node.scene, node.layer = scene, layer.name
layer.update_render_passes()
sockets = {s.name for s in node.outputs if s.enabled}
missing = [n for n in CUSTOM if n not in sockets]
U.log(f"Render Layers sockets: {sorted(sockets)}")
if missing:
    checks.fail(f"no compositor socket for {missing} (sockets: {sorted(sockets)})")

passes, seconds, exr = U.render_multilayer(scene, 'STRATA')
U.log(f"rendered in {seconds:.1f} s: {sorted(passes)}")
missing = [n for n in CUSTOM if n not in passes]
U.check(not missing, f"{exr} has no pass {missing}: {sorted(passes)}")
for name, a in passes.items():
    U.check_finite(a, name)

same(passes["All Light"], passes["Combined"][..., :3], "'All Light' (C .* [LB]) against Combined")
same(passes["First Diffuse"],
     passes["Diffuse Direct"] + passes["Diffuse Indirect"] + passes["Caustic"],
     "'First Diffuse' (C D .* [LB]) against Diffuse Direct + Indirect + Caustic")

origin, dirs = U.camera_rays(scene, RES, RES)
glass = U.ray_sphere_distance(origin, dirs, caustic.GLASS_CENTRE) / caustic.GLASS_RADIUS
mirror = U.ray_sphere_distance(origin, dirs, caustic.MIRROR_CENTRE) / caustic.MIRROR_RADIUS
walls = U.erode((glass > 1.0) & (mirror > 1.0), 2)
on_mirror, on_glass = U.erode(mirror < 1.0, 2), U.erode(glass < 1.0, 2)
floor_pts, _ = U.ray_plane_hit(origin, dirs, 2, 0.0)
spot = (glass > 1.05) & (mirror > 1.05) & (
    np.linalg.norm(floor_pts - np.array(caustic.CAUSTIC_CENTRE), axis=-1) < 0.3)

spec = passes["Specular Reflection"]
worst_wall = float(np.abs(spec[walls]).max())
mirror_mean = float(spec[on_mirror].mean())
glossy = passes["Glossy Direct"].astype(np.float64) + passes["Glossy Indirect"]
excess = float((spec - glossy - REL_TOLERANCE * glossy - ABS_TOLERANCE).max())
U.log(f"'Specular Reflection': max on walls {worst_wall:.3g}, mean on the mirror sphere "
      f"{mirror_mean:.4f}, largest excess over Glossy Direct + Indirect {excess:.3g}")
if worst_wall != 0.0:
    checks.fail(f"'Specular Reflection' is {worst_wall:.4g} on a diffuse wall pixel")
if not mirror_mean > 0.05:
    checks.fail(f"'Specular Reflection' mean on the mirror sphere {mirror_mean:.4f} <= 0.05")
if excess > 0.0:
    checks.fail("'Specular Reflection' exceeds Glossy Direct + Glossy Indirect")
through = passes["Through Glass"]
tg, ts = float(through[on_glass].mean()), float(through[spot].mean())
U.log(f"'Through Glass': mean on the glass sphere {tg:.4f}, on the caustic spot {ts:.4f}")
if not (tg > 0.0 and ts > 0.0):
    checks.fail(f"'Through Glass' is empty on the glass sphere ({tg}) or the spot ({ts})")

# ---- a malformed expression fails the render -------------------------------------------
scene, layer = open_scene()
add_pass(layer, BROKEN_NAME, BROKEN_EXPRESSION)
expected = re.compile(rf"pass '{BROKEN_NAME}'.*position {BROKEN_POSITION}")
blend = U.tmp_path("broken.blend")
U.save_blend(blend)
# The render operator, in a fresh Blender (a failed render leaves Blender's exit status
# at 1, which would fail this test's own process).
probe = ("import bpy\ntry:\n    bpy.ops.render.render()\n    print('OPERATOR: FINISHED')\n"
         "except RuntimeError as exc:\n    print('OPERATOR: RuntimeError:', exc)\n")
status, output = U.blender_subprocess(["--factory-startup", "--addons", "strata", blend,
                                       "--python-expr", probe])
line = next((l for l in output.splitlines() if l.startswith("OPERATOR:")), "OPERATOR: (nothing)")
U.log(f"render operator: {line}")
if "RuntimeError" not in line:
    checks.fail(f"the render operator with pass {BROKEN_NAME!r} = {BROKEN_EXPRESSION!r} "
                f"did not raise: {line}")
elif not expected.search(line):
    checks.fail(f"the render failed without naming the pass and position: {line}")

out = U.tmp_path("broken_out_")
status, output = U.blender_subprocess(
    ["--factory-startup", "--addons", "strata", blend, "-o", out, "-F", "PNG", "-f", "1"])
line = next((l for l in output.splitlines() if BROKEN_NAME in l and "position" in l), None)
U.log(f"blender -b -f 1: exit status {status}; message: {line}")
written = [f for f in os.listdir(os.path.dirname(out)) if f.startswith("broken_out_")]
if status == 0:
    checks.fail(f"`blender -b broken.blend -f 1` exited 0 with pass {BROKEN_NAME!r} = "
                f"{BROKEN_EXPRESSION!r}")
if line is None or not expected.search(line):
    checks.fail("`blender -b -f 1` did not print the pass name and position")
if written:
    checks.fail(f"`blender -b -f 1` wrote {written} despite the error")

checks.finish(separator="\n")
U.log("passed")
