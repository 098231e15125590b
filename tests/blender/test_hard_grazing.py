"""Hard case: a large plane seen edge-on and a mirror floor at grazing view show no
stripes or moire (blend_scenes/hard/grazing.py, where both have a closed-form image).

Each scene is rendered at 96 x 64, 8 samples, with the wide and the telephoto view. Pixels whose whole filter footprint
(eroded by 2 px) sees the plane, found by intersecting the camera's pixel rays with
z = 0 here, must have the closed-form radiance, those that see only sky the sky's:
every such pixel within 1e-3 relative (the images are noise-free: the sun is a delta
light and the world is black for the diffuse plane; the mirror's only bounce reaches
the uniform world). Stripes are also looked for as structure along rows and columns:
the row means and column means of the plane pixels against the closed form (their
largest relative deviation), and the largest non-constant Fourier amplitude of the
row means (periodic banding), both within 1e-3."""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "blend_scenes", "hard"))
import strata_test_utils as U  # noqa: E402
import grazing  # noqa: E402

TOLERANCE = 1e-3
WIDTH, HEIGHT = 96, 64

U.require_strata()
failures = []
for kind, telephoto in (("plane", False), ("mirror", False), ("plane", True), ("mirror", True)):
    scene = grazing.build(kind, telephoto)
    view = "telephoto" if telephoto else "wide"
    U.matched_settings.apply(scene, samples=8, seed=0, resolution=(WIDTH, HEIGHT), threads=2)
    image, _ = U.render(scene, 'STRATA')
    L = U.rgb(image).mean(axis=2)
    ground, sky = grazing.expected(kind)
    origin, dirs = U.camera_rays(scene, WIDTH, HEIGHT)
    points, t = U.ray_plane_hit(origin, dirs, 2, 0.0)
    on_plane = np.isfinite(t) & (np.abs(points[..., :2]) < grazing.SIZE / 2).all(axis=-1)
    plane_px, sky_px = U.erode(on_plane, 2), U.erode(~on_plane, 2)
    U.check(plane_px.sum() > 0.3 * L.size and sky_px.sum() > 0.1 * L.size,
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
    grazing_deg = np.degrees(np.arcsin(np.abs(dirs[..., 2][plane_px])))
    U.log(f"{kind}, {view} view: incidence {grazing_deg.min():.2f}..{grazing_deg.max():.2f} deg from grazing, "
          f"distance up to {t[plane_px].max():.0f} m")
    U.log(f"{kind}, {view}: plane {ground:.5f} expected, pixels {L[plane_px].min():.5f}..{L[plane_px].max():.5f} "
          f"(max deviation {pixel_dev:.2e}, {int(plane_px.sum())} px); sky max deviation {sky_dev:.2e}; "
          f"row means {row_dev:.2e}, column means {col_dev:.2e}, periodic amplitude {periodic:.2e} "
          f"over {len(rows)} rows")
    for what, value in (("pixel", pixel_dev), ("sky", sky_dev), ("row mean", row_dev),
                        ("column mean", col_dev), ("periodic amplitude", periodic)):
        if value > TOLERANCE:
            failures.append(f"{kind}, {view}: {what} deviation {value:.2e} > {TOLERANCE:.0e}")
U.check(not failures, "; ".join(failures))
U.log("passed")
