"""Hard case: the shadow terminator of a low-poly smooth sphere under a grazing sun.

blend_scenes/hard/terminator.py: a 12-segment (6-ring) smooth white diffuse sphere,
a sun of strength pi (radiance = cos of the angle between normal and sun) 0.5 deg
wide, black world. Rendered with Cycles' per-object Shadow Terminator Geometry Offset
at 0 (off) and at Cycles' default 0.1 (on), Strata reading the object's setting.

Measured on the band near the terminator: pixels the sphere covers fully (alpha >=
0.999, transparent film) whose expected radiance cos(theta), with the interpolated
normal where the camera ray meets the mesh (computed here from the mesh), lies in
[0.03, 0.35]:
- dark steps: the fraction of band pixels darker than half their expected value (the
  facet-shaped black steps of the terminator);
- ring spread: the RMS over the band of value - expected, relative to the band mean.
Checks: without the offset the artefact shows (dark steps > 5 %: the scene is hard
enough); with it dark steps <= 1 % and spread <= 0.05; the lit side away from the
terminator (expected > 0.5) keeps its value (mean within 2 % of the expected mean,
both renders). Both images go to out/ (terminator_off.exr/.png,
terminator_on.exr/.png) at the repository root. Measured (160 x 160, 32 spp): dark
steps 20.45 % -> 0.00 %, spread 0.291 -> 0.002, lit side 1.0008; Cycles 3.4 on the
same scene (run this file with the engine switched): 20.47 % -> 0.00 %, 0.292 -> 0.004.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_hard_terminator.py
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
from terminator import SUN_DIRECTION, build_terminator  # noqa: E402

SIZE = 160
BAND = (0.03, 0.35)
MIN_DARK_STEPS_WITHOUT = 0.05
MAX_DARK_STEPS = 0.01
MAX_SPREAD = 0.05
LIT_TOLERANCE = 0.02
OUT = os.path.join(U.REPO, "out")

U.require_strata()


def expected_radiance(scene, ob):
    """The smooth shading without any shadowing: cos(n, sun) with n the interpolated
    normal where each camera ray meets the mesh (Moller-Trumbore over all its
    triangles; nan: a miss)."""
    mesh = ob.data
    mesh.calc_loop_triangles()
    mesh.calc_normals_split()
    nt = len(mesh.loop_triangles)
    verts = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", verts)
    tri = np.empty(nt * 3, dtype=np.int64)
    mesh.loop_triangles.foreach_get("vertices", tri)
    normals = np.empty(nt * 9)
    mesh.loop_triangles.foreach_get("split_normals", normals)
    m = np.array(ob.matrix_world)
    verts = verts.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    p0, p1, p2 = (verts[tri.reshape(-1, 3)[:, k]] for k in range(3))
    normals = normals.reshape(nt, 3, 3) @ np.linalg.inv(m[:3, :3])  # rows: n^T M^-1 (normal matrix)
    origin, dirs = U.camera_rays(scene, SIZE, SIZE)
    d = dirs.reshape(-1, 3)
    e1, e2 = p1 - p0, p2 - p0
    pv = np.cross(d[:, None, :], e2[None, :, :])
    det = np.einsum("ptk,tk->pt", pv, e1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        s = origin[None, :] - p0
        u = np.einsum("ptk,tk->pt", pv, s) * inv
        q = np.cross(s, e1)
        v = np.einsum("pk,tk->pt", d, q) * inv
        t = np.einsum("tk,tk->t", e2, q)[None, :] * inv
    ok = (np.abs(det) > 1e-12) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    t = np.where(ok, t, np.inf)
    best = np.argmin(t, axis=1)
    rows = np.arange(len(d))
    hit = np.isfinite(t[rows, best])
    bu, bv = u[rows, best], v[rows, best]
    n = (normals[best, 0] * (1 - bu - bv)[:, None] + normals[best, 1] * bu[:, None]
         + normals[best, 2] * bv[:, None])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    cos = np.maximum(n @ np.array(SUN_DIRECTION), 0.0)
    return np.where(hit, cos, np.nan).reshape(SIZE, SIZE)


def bin_means(image, expected, bins):
    """Per bin [bins[k], bins[k + 1]) of `expected`: the mean red value of the pixels
    the sphere covers fully (alpha >= 0.999) and their count; (nan, 0) for an empty bin."""
    value = U.rgb(image)[..., 0]
    inside = (image[..., 3] >= 0.999) & np.isfinite(expected)
    means, counts = [], []
    for lo, hi in zip(bins[:-1], bins[1:]):
        sel = inside & (expected >= lo) & (expected < hi)
        counts.append(int(sel.sum()))
        means.append(float(value[sel].mean()) if sel.any() else np.nan)
    return np.array(means), np.array(counts)


def save_png(pixels, path):
    image = bpy.data.images.new("strata_terminator_png", SIZE, SIZE, alpha=True, float_buffer=True)
    try:
        image.pixels.foreach_set(np.ascontiguousarray(pixels, dtype=np.float32).ravel())
        image.filepath_raw = path
        image.file_format = 'PNG'
        image.save()
    finally:
        bpy.data.images.remove(image)


def measure(label, geometry_offset):
    scene = bpy.context.scene
    ob = build_terminator(scene, 12, geometry_offset=geometry_offset)
    U.matched_settings.apply(scene, samples=32, seed=0, resolution=(SIZE, SIZE), threads=2)
    scene.render.film_transparent = True
    image, seconds = U.render(scene, 'STRATA')
    U.check_finite(image, label)
    os.makedirs(OUT, exist_ok=True)
    U.write_exr(image, os.path.join(OUT, f"terminator_{label}.exr"), scene)
    save_png(image, os.path.join(OUT, f"terminator_{label}.png"))
    expected = expected_radiance(scene, ob)
    value = U.rgb(image)[..., 0]
    inside = (image[..., 3] >= 0.999) & np.isfinite(expected)
    band = inside & (expected >= BAND[0]) & (expected <= BAND[1])
    lit = inside & (expected > 0.5)
    dark = float(np.mean(value[band] < 0.5 * expected[band]))
    spread = float(np.sqrt(np.mean((value[band] - expected[band]) ** 2)) / expected[band].mean())
    lit_ratio = float(value[lit].mean() / expected[lit].mean())
    U.log(f"geometry offset {geometry_offset}: {band.sum()} band pixels, dark steps {dark:.2%}, "
          f"spread {spread:.3f}, lit side {lit_ratio:.4f} of expected, {seconds:.2f} s")
    return dark, spread, lit_ratio


if __name__ == "__main__":  # test_hard_terminator_shading.py and test_hard_normalmap_terminator.py import from here
    off = measure("off", 0.0)
    on = measure("on", 0.1)
    checks = U.Checks()
    if off[0] < MIN_DARK_STEPS_WITHOUT:
        checks.fail(f"without the offset only {off[0]:.2%} dark steps: the scene no longer shows the artefact")
    if on[0] > MAX_DARK_STEPS:
        checks.fail(f"with the offset {on[0]:.2%} dark steps > {MAX_DARK_STEPS:.0%}")
    if on[1] > MAX_SPREAD:
        checks.fail(f"with the offset the spread is {on[1]:.3f} > {MAX_SPREAD}")
    for label, result in (("off", off), ("on", on)):
        if abs(result[2] - 1) > LIT_TOLERANCE:
            checks.fail(f"{label}: lit side at {result[2]:.4f} of its expected value")
    checks.finish()
    U.log("passed")
