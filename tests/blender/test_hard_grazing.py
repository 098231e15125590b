"""Hard case: a large plane seen edge-on and a mirror floor at grazing view show no
stripes or moire (blend_scenes/hard/grazing.py, where both have a closed-form image).

The ground is tilted by a fraction of a degree and lies at z = -0.37, so its hit
points carry rounding error. Each scene is rendered at 96 x 64, 8 samples, with the wide and the telephoto view. Pixels whose whole filter footprint
(eroded by 2 px) sees the plane, found by intersecting the camera's pixel rays with
z = 0 here, must have the closed-form radiance, those that see only sky the sky's:
every such pixel within 1e-3 relative (the images are noise-free: the sun is a delta
light and the world is black for the diffuse plane; the mirror's only bounce reaches
the uniform world). Stripes are also looked for as structure along rows and columns:
the row means and column means of the plane pixels against the closed form (their
largest relative deviation), and the largest non-constant Fourier amplitude of the
row means (periodic banding), both within 1e-3. Both ray/triangle tests are checked:
Embree's and Strata's watertight one (scene.strata.watertight_intersection)."""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
import grazing  # noqa: E402

TOLERANCE = 1e-3
WIDTH, HEIGHT = 96, 64

U.require_strata()
checks = U.Checks()
cases = [(kind, telephoto, watertight) for watertight in (False, True)
         for kind, telephoto in (("plane", False), ("mirror", False), ("plane", True), ("mirror", True))]
for kind, telephoto, watertight in cases:
    scene = grazing.build(kind, telephoto)
    view = ("telephoto" if telephoto else "wide") + (" (watertight test)" if watertight else "")
    U.matched_settings.apply(scene, samples=8, seed=0, resolution=(WIDTH, HEIGHT), threads=2)
    scene.strata.watertight_intersection = watertight
    image, _ = U.render(scene, 'STRATA')
    L = U.rgb(image).mean(axis=2)
    bpy.context.view_layer.update()
    ground, sky = grazing.expected(kind, scene)
    origin, dirs = U.camera_rays(scene, WIDTH, HEIGHT)
    # Pixel rays against the (tilted) ground square, in its own coordinates.
    to_local = np.array(scene.objects["Ground"].matrix_world.inverted())
    o = to_local[:3, :3] @ origin + to_local[:3, 3]
    d = dirs @ to_local[:3, :3].T
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -o[2] / d[..., 2]
    inside = (np.abs(o[None, None, :2] + t[..., None] * d[..., :2]) < grazing.SIZE / 2).all(axis=-1)
    on_plane = (t > 0) & inside
    incidence = np.degrees(np.arcsin(np.abs(d[..., 2]) / np.linalg.norm(d, axis=-1)))
    plane_px, sky_px = U.erode(on_plane, 2), U.erode(~on_plane, 2)
    U.log(f"{kind}, {view}: {int(plane_px.sum())} plane and {int(sky_px.sum())} sky pixels")
    U.check(plane_px.sum() > 0.3 * L.size and sky_px.sum() > 0.05 * L.size,
            f"{kind}, {view}: the horizon is not where the scene puts it")
    pixel_dev = np.abs(L[plane_px] / ground - 1).max()
    sky_dev = np.abs(L[sky_px] - sky).max() / max(sky, ground)
    rows = [y for y in range(HEIGHT) if plane_px[y].sum() >= 8]
    row_means = np.array([L[y][plane_px[y]].mean() for y in rows])
    cols = [x for x in range(WIDTH) if plane_px[:, x].sum() >= 8]
    col_means = np.array([L[:, x][plane_px[:, x]].mean() for x in cols])
    row_dev = np.abs(row_means / ground - 1).max()
    col_dev = np.abs(col_means / ground - 1).max()
    spectrum = np.abs(np.fft.rfft(row_means / ground - 1)) / len(row_means)
    periodic = spectrum[1:].max()
    U.log(f"{kind}, {view} view: incidence {incidence[plane_px].min():.2f}..{incidence[plane_px].max():.2f} "
          f"deg from grazing, distance up to {t[plane_px].max():.0f} m")
    U.log(f"{kind}, {view}: plane {ground:.5f} expected, pixels {L[plane_px].min():.5f}..{L[plane_px].max():.5f} "
          f"(max deviation {pixel_dev:.2e}, {int(plane_px.sum())} px); sky max deviation {sky_dev:.2e}; "
          f"row means {row_dev:.2e}, column means {col_dev:.2e}, periodic amplitude {periodic:.2e} "
          f"over {len(rows)} rows")
    for what, value in (("pixel", pixel_dev), ("sky", sky_dev), ("row mean", row_dev),
                        ("column mean", col_dev), ("periodic amplitude", periodic)):
        if value > TOLERANCE:
            checks.fail(f"{kind}, {view}: {what} deviation {value:.2e} > {TOLERANCE:.0e}")
checks.finish()
U.log("passed")
