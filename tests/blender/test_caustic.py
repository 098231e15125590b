"""The caustic scene (blend_scenes/caustic.blend): Strata's Caustic pass shows the
light the glass sphere focuses, the path classes land where the geometry says, and
Strata's diffuse light agrees with Cycles'.

Both engines render the file's scene at 80 x 80 pixels, SAMPLES samples, 2 threads,
matched settings (blend_scenes/matched_settings.py; Cycles with caustics on, filter
glossy 0, no clamping), into 32-bit multilayer EXRs read back from disk. Strata
renders its default path-class passes and the Cycles-compatible light passes,
Cycles its light passes (DiffDir, DiffInd, DiffCol, ...).

Regions come from the geometry, not from the images: camera rays through the pixel
centres (strata_test_utils.camera_rays, checked against world_to_camera_view)
meet the floor, the back wall or the spheres (centres and radii from caustic.py).
- spot: floor points within 0.3 m of caustic.CAUSTIC_CENTRE (where the ray from the
  lamp's centre through the glass sphere's centre meets the floor) whose camera ray
  passes clear of both spheres (more than 1.05 radii from their centres);
- control: floor points within 0.5 m of (-2.0, 1.0, 0), the front-left corner
  under and behind the lamp, which the glass sphere's focused light does not reach
  (light leaves the sphere away from the lamp) and the mirror sphere's spreads thin;
- spheres: pixels whose ray meets a sphere (first vertex specular);
- walls: pixels whose ray passes more than 1.1 radii from both centres (first vertex
  diffuse);
the sphere and wall masks are shrunk by 2 pixels, beyond the pixel filter's reach
(Blackman-Harris 1.5 px blends samples up to 1.5 px away).

Checks and tolerances:
1. Path classes (Strata, exact): on sphere pixels Diffuse Direct, Diffuse Indirect
   and Caustic are exactly 0; on wall pixels Glossy Direct and Glossy Indirect are
   exactly 0 (a path is classified by the lobe sampled at each vertex).
2. The caustic (Strata): mean Caustic over the spot > 10 x its mean over the
   control region, and > 3 x Diffuse Direct over the spot (the spot lies in the
   sphere's shadow). Measured at 1024 samples: ratios printed in the log.
3. Strata's Diffuse Direct + Diffuse Indirect + Caustic against Cycles'
   (DiffDir + DiffInd) x DiffCol (both: all light whose first vertex is diffuse):
   mean per channel within 2 % over the image and within 3 % over the spot;
   relMSE of 8 x 8 pixel block means below 1e-3. Noise at 1024 samples: between two
   Cycles seeds 0.03 % (image mean), 0.4 % (spot mean) and 2.4e-4 (blocks);
   Strata against Cycles 0.1 %, 1.2 %, 2.9e-4.
4. Strata's own DiffCol mean within 0.5 % of Cycles' (albedo: almost noiseless).
5. Strata's own Cycles-compatible passes recombine as Cycles' do: per pixel,
   (DiffDir + DiffInd) x DiffCol equals Diffuse Direct + Diffuse Indirect + Caustic
   of the same render to 1e-4 relative (Cycles writes Direct and Indirect as the
   pixel's sum of light divided by the pixel's sum of Color, so the product gives the
   light back exactly).
Wrong cases checked by hand (1024 samples): `-- --wrong-ior=1.3` renders Strata's
glass with IOR 1.3 (Cycles keeps 1.5): the spot's diffuse light drops to 0.58 x
Cycles', blocks 3.6e-2: fails 3; `-- --without-caustic` leaves Caustic out of
Strata's sum: image mean 0.77-0.80 x, fails 3; `-- --caustic-pass="Diffuse Direct"`
takes the wrong pass for the caustic: fails 2 (0.0 on the spot, 1.29 on the control).

6. Likewise (GlossDir + GlossInd) x GlossCol + (TransDir + TransInd) x TransCol
   equals Glossy Direct + Glossy Indirect per pixel (all light whose first vertex is
   glossy or specular, reflected or transmitted), to 1e-4 relative.
The glossy and transmission passes are compared with Cycles' in the log (means),
not asserted.

Status with the core at e160477: 1-5 pass (5 failed before e160477, which made
Direct/Indirect the pixel's light over the pixel's Color); 6 fails: recombined,
Strata's glossy + transmission light passes give a red mean of 0.143 where its own
Glossy Direct + Indirect give 0.168 and Cycles' recombined passes 0.167 (its
GlossCol / TransCol means are 0.061 / 0.110 against Cycles' 0.071 / 0.099).

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_caustic.py [-- --samples 1024] [--cycles-seed-check]

--cycles-seed-check compares Cycles with Cycles (a second seed) instead of Strata
for 3, to measure the noise the tolerances sit on.
"""
import argparse
import os
import sys

import bpy
import numpy as np
from bpy_extras.object_utils import world_to_camera_view

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402
import caustic  # noqa: E402  (blend_scenes/caustic.py: geometry of the scene)

RES = 80
MEAN_TOL = 0.02
SPOT_MEAN_TOL = 0.03
BLOCK = 8
BLOCK_RELMSE_TOL = 1e-3
COLOR_MEAN_TOL = 0.005
RECOMBINE_REL_TOL = 1e-4
SPOT_OVER_CONTROL = 10.0
SPOT_OVER_DIRECT = 3.0
SPOT_RADIUS = 0.3    # m, on the floor
FILTER_MARGIN = 2    # pixels

p = argparse.ArgumentParser(prog="test_caustic.py")
p.add_argument("--samples", type=int, default=1024)
p.add_argument("--cycles-seed-check", action="store_true")
p.add_argument("--wrong-ior", type=float)
p.add_argument("--without-caustic", action="store_true")
p.add_argument("--caustic-pass", default="Caustic")
opts = p.parse_args(U.args())
U.require_strata()

bpy.ops.wm.open_mainfile(filepath=os.path.join(U.SCENES, "caustic.blend"))
scene = bpy.context.scene
U.check(scene.render.engine == 'STRATA', f"caustic.blend has engine {scene.render.engine}")
layer = bpy.context.view_layer
U.check(layer.strata.use_pass_path_classes and layer.use_pass_diffuse_direct,
        "caustic.blend does not enable the path-class and light passes")
U.matched_settings.apply(scene, samples=opts.samples, seed=0, resolution=(RES, RES), threads=2)
scene.render.use_compositing = False
U.log("settings: " + U.matched_settings.describe(scene) + f", {opts.samples} samples")

cycles, t_cycles = U.render_multilayer(scene, 'CYCLES')[:2]
if opts.cycles_seed_check:
    scene.cycles.seed = 1
    test, t_test = U.render_multilayer(scene, 'CYCLES')[:2]
    test["Diffuse Direct"] = test["DiffDir"] * test["DiffCol"]
    test["Diffuse Indirect"] = test["DiffInd"] * test["DiffCol"]
    test["Caustic"] = np.zeros_like(test["DiffCol"])
else:
    if opts.wrong_ior is not None:
        bpy.data.materials["Glass"].node_tree.nodes["Glass BSDF"].inputs["IOR"].default_value = \
            opts.wrong_ior
    test, t_test = U.render_multilayer(scene, 'STRATA')[:2]
U.log(f"Cycles {t_cycles:.1f} s, {'Cycles seed 1' if opts.cycles_seed_check else 'Strata'} "
      f"{t_test:.1f} s")
for name, passes in (("Cycles", cycles), ("test", test)):
    for pass_name, a in passes.items():
        U.check_finite(a, f"{name} pass {pass_name}")

# ---- regions from the geometry ------------------------------------------------------
origin, dirs = U.camera_rays(scene, RES, RES)
cam_ob = scene.camera
ndc = world_to_camera_view(scene, cam_ob, caustic.CAUSTIC_CENTRE)
spot_px = (ndc.x * RES - 0.5, ndc.y * RES - 0.5)
floor_pts, _ = U.ray_plane_hit(origin, dirs, 2, 0.0)
# camera_rays agrees with world_to_camera_view: the pixel whose ray meets the floor
# nearest the caustic's centre is where world_to_camera_view puts that centre.
d_centre = np.linalg.norm(floor_pts - np.array(caustic.CAUSTIC_CENTRE), axis=-1)
iy, ix = np.unravel_index(np.argmin(d_centre), d_centre.shape)
U.check(abs(ix - spot_px[0]) <= 1.0 and abs(iy - spot_px[1]) <= 1.0,
        f"camera rays put the caustic centre at pixel ({ix}, {iy}), world_to_camera_view at "
        f"({spot_px[0]:.1f}, {spot_px[1]:.1f})")
dist = {name: U.ray_sphere_distance(origin, dirs, c) / r for name, c, r in (
    ("glass", caustic.GLASS_CENTRE, caustic.GLASS_RADIUS),
    ("mirror", caustic.MIRROR_CENTRE, caustic.MIRROR_RADIUS))}
# The pixel filter (Blackman-Harris 1.5 px: a 3 px footprint) blends samples of
# neighbouring pixels: the sphere and wall masks keep FILTER_MARGIN pixels apart.
clear = U.erode((dist["glass"] > 1.1) & (dist["mirror"] > 1.1), FILTER_MARGIN)
spheres = U.erode((dist["glass"] < 1.0) | (dist["mirror"] < 1.0), FILTER_MARGIN)
# The spot needs no margin: blended sphere samples only dim it (they carry no Caustic).
spot = (dist["glass"] > 1.05) & (dist["mirror"] > 1.05) & (d_centre < SPOT_RADIUS)
control = clear & (np.linalg.norm(floor_pts - np.array((-2.0, 1.0, 0.0)), axis=-1) < 0.5)
U.log(f"caustic centre at pixel ({spot_px[0]:.1f}, {spot_px[1]:.1f}); pixels: spot "
      f"{int(spot.sum())}, control {int(control.sum())}, spheres {int(spheres.sum())}, "
      f"walls {int(clear.sum())}")
U.check(spot.sum() >= 12 and control.sum() >= 12 and spheres.sum() > 200,
        "regions too small: the scene or camera changed")

checks = U.Checks()


def mean(a, mask=None):
    a = a[..., :3].astype(np.float64)
    return a.mean(axis=(0, 1)) if mask is None else a[mask].mean(axis=0)


# ---- 1. path classes where the geometry says -----------------------------------------
if not opts.cycles_seed_check:
    for pass_name in ("Diffuse Direct", "Diffuse Indirect", "Caustic"):
        worst = float(np.abs(test[pass_name][spheres]).max())
        if worst != 0.0:
            checks.fail(f"1: {pass_name} is {worst:.4g} on a pixel that sees a sphere "
                        "(first vertex specular): expected exactly 0")
    for pass_name in ("Glossy Direct", "Glossy Indirect"):
        worst = float(np.abs(test[pass_name][clear]).max())
        if worst != 0.0:
            checks.fail(f"1: {pass_name} is {worst:.4g} on a pixel that sees a diffuse "
                        "wall: expected exactly 0")

# ---- 2. the caustic ----------------------------------------------------------------
    caustic_pass = test[opts.caustic_pass]
    c_spot, c_control = mean(caustic_pass, spot).mean(), mean(caustic_pass, control).mean()
    d_spot = mean(test["Diffuse Direct"], spot).mean()
    U.log(f"2: mean {opts.caustic_pass}: spot {c_spot:.4f}, control {c_control:.4f} (ratio "
          f"{c_spot / max(c_control, 1e-12):.1f}); Diffuse Direct on the spot {d_spot:.4f} "
          f"(caustic / direct {c_spot / max(d_spot, 1e-12):.1f})")
    if not c_spot > SPOT_OVER_CONTROL * c_control:
        checks.fail(f"2: {opts.caustic_pass} on the spot {c_spot:.4f} is not "
                    f"{SPOT_OVER_CONTROL:g} x the control region's {c_control:.4f}")
    if not c_spot > SPOT_OVER_DIRECT * d_spot:
        checks.fail(f"2: {opts.caustic_pass} on the spot {c_spot:.4f} is not "
                    f"{SPOT_OVER_DIRECT:g} x Diffuse Direct there ({d_spot:.4f})")

# ---- 3. diffuse light against Cycles -----------------------------------------------------
cyc_diffuse = (cycles["DiffDir"].astype(np.float64) + cycles["DiffInd"]) * cycles["DiffCol"]
test_diffuse = test["Diffuse Direct"].astype(np.float64) + test["Diffuse Indirect"]
if not opts.without_caustic:
    test_diffuse = test_diffuse + test["Caustic"]
for what, mask, tol in (("image", None, MEAN_TOL), ("spot", spot, SPOT_MEAN_TOL)):
    mc, mt = mean(cyc_diffuse, mask), mean(test_diffuse, mask)
    ratio = mt / mc
    U.log(f"3: diffuse light, mean over the {what}: Cycles {mc.round(4)}, test {mt.round(4)}, "
          f"ratio {ratio.round(4)} (tolerance {tol:.0%})")
    if (np.abs(ratio - 1.0) > tol).any():
        checks.fail(f"3: diffuse light mean over the {what}: test / Cycles = "
                    f"{ratio.round(4)}, tolerance {tol:.0%}")
block = U.rel_mse(U.block_mean(test_diffuse, BLOCK), U.block_mean(cyc_diffuse, BLOCK))
U.log(f"3: diffuse light relMSE per pixel {U.rel_mse(test_diffuse, cyc_diffuse):.3e}, on "
      f"{BLOCK}x{BLOCK} blocks {block:.3e} (tolerance {BLOCK_RELMSE_TOL:.0e})")
if block > BLOCK_RELMSE_TOL:
    checks.fail(f"3: diffuse light relMSE on {BLOCK}x{BLOCK} blocks {block:.3e} > "
                f"{BLOCK_RELMSE_TOL:.0e}")

if not opts.cycles_seed_check:
    # ---- 4. the diffuse colour ------------------------------------------------------
    ratio = mean(test["DiffCol"]) / mean(cycles["DiffCol"])
    U.log(f"4: DiffCol mean Strata / Cycles {ratio.round(5)}")
    if (np.abs(ratio - 1.0) > COLOR_MEAN_TOL).any():
        checks.fail(f"4: DiffCol mean Strata / Cycles = {ratio.round(5)}, tolerance "
                    f"{COLOR_MEAN_TOL:.1%}")

    # ---- 5. Strata's Cycles-compatible passes recombine ----------------------------------
    recombined = (test["DiffDir"].astype(np.float64) + test["DiffInd"]) * test["DiffCol"]
    exact = (test["Diffuse Direct"].astype(np.float64) + test["Diffuse Indirect"]
             + test["Caustic"])
    err = np.abs(recombined - exact)
    bad = err > RECOMBINE_REL_TOL * np.abs(exact) + 1e-6
    U.log(f"5: (DiffDir + DiffInd) x DiffCol against Diffuse Direct + Indirect + Caustic: "
          f"means {mean(recombined).round(4)} / {mean(exact).round(4)}, "
          f"{int(bad.any(axis=-1).sum())} of {RES * RES} pixels differ")
    if bad.any():
        y, x, c = (int(i) for i in np.argwhere(bad)[0])
        checks.fail(
            f"5: Strata's (DiffDir + DiffInd) x DiffCol differs from its Diffuse Direct + "
            f"Diffuse Indirect + Caustic at {int(bad.any(axis=-1).sum())} of {RES * RES} pixels "
            f"(first x={x} y={y}: {recombined[y, x, c]:.5g} against {exact[y, x, c]:.5g}, "
            f"DiffCol {test['DiffCol'][y, x, c]:.4g}); worst ratio "
            f"{float(np.nanmin((recombined / np.where(exact > 1e-3, exact, np.nan))[bad])):.3f}")

    # ---- 6. the glossy and transmission passes recombine likewise -------------------------
    recombined = sum((test[a].astype(np.float64) + test[b]) * test[col] for a, b, col in (
        ("GlossDir", "GlossInd", "GlossCol"), ("TransDir", "TransInd", "TransCol")))
    exact = test["Glossy Direct"].astype(np.float64) + test["Glossy Indirect"]
    bad = np.abs(recombined - exact) > RECOMBINE_REL_TOL * np.abs(exact) + 1e-6
    U.log(f"6: (GlossDir + GlossInd) x GlossCol + (TransDir + TransInd) x TransCol against "
          f"Glossy Direct + Glossy Indirect: means {mean(recombined).round(4)} / "
          f"{mean(exact).round(4)}, {int(bad.any(axis=-1).sum())} of {RES * RES} pixels differ")
    if bad.any():
        y, x, c = (int(i) for i in np.argwhere(bad)[0])
        checks.fail(
            f"6: Strata's glossy + transmission light passes x their Color differ from its "
            f"Glossy Direct + Glossy Indirect at {int(bad.any(axis=-1).sum())} of {RES * RES} "
            f"pixels (first x={x} y={y}: {recombined[y, x, c]:.5g} against {exact[y, x, c]:.5g}); "
            f"means {mean(recombined).round(4)} against {mean(exact).round(4)}")

    # ---- glossy and transmission against Cycles: logged only --------------------------
    for pass_name in ("GlossDir", "GlossInd", "GlossCol", "TransDir", "TransInd", "TransCol",
                      "Emit", "Env"):
        U.log(f"   {pass_name}: mean Strata {mean(test[pass_name]).round(4)}, Cycles "
              f"{mean(cycles[pass_name]).round(4)}")
    for name, passes in (("Strata", test), ("Cycles", cycles)):
        g = sum((passes[a].astype(np.float64) + passes[b]) * passes[col] for a, b, col in (
            ("GlossDir", "GlossInd", "GlossCol"), ("TransDir", "TransInd", "TransCol")))
        U.log(f"   {name}: (GlossDir + GlossInd) x GlossCol + (TransDir + TransInd) x TransCol "
              f"mean {mean(g).round(4)}")
    U.log(f"   Strata Glossy Direct + Glossy Indirect mean "
          f"{mean(test['Glossy Direct'] + test['Glossy Indirect']).round(4)}")

checks.finish(separator="\n")
U.log("passed")
