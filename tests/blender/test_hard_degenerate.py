"""Hard case: degenerate input renders with warnings naming the objects, never a crash
or a NaN (blend_scenes/hard/degenerate.py).

The broken scene (a NaN and an Inf vertex in a flat and in a smooth grid, zero-area
triangles beside a sliver, a zero-area and a zero-strength lamp, zero-radius point and
spot lights) is rendered with every pass (48 x 48, 32 samples): no pass may hold a
NaN or Inf, and no sample may have been dropped as non-finite (the core's warning);
the warnings must name each mesh object with the number of triangles dropped
(counted here from Blender's own mesh data), the smooth grid's broken corner
normals, and both useless lamps, and must not name the zero-radius lamps (point
lights, as in Cycles). The control scene, which leaves out exactly what must be
dropped, rendered with the same seed, must match: mean per channel within 1 %,
4 x 4-block relMSE below 1e-3 (the scale test's bound; identical geometry gives far
less)."""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402  (also puts blend_scenes/hard on the path)
import degenerate  # noqa: E402

MEAN_TOLERANCE = 0.01
BLOCK_RELMSE_TOLERANCE = 1e-3

U.require_strata()


def render(broken):
    scene = degenerate.build(broken)
    with U.strata_reports() as reports:
        passes = U.render_all_passes(scene, samples=32, resolution=(48, 48))
    return scene, passes, reports.warnings()


def dropped_triangles(name):
    """Blender's own count of the triangles of object `name` a renderer cannot use:
    a non-finite vertex, or zero area."""
    mesh = bpy.data.objects[name].data
    mesh.calc_loop_triangles()
    co = np.array([v.co for v in mesh.vertices], dtype=np.float64)
    tris = np.array([t.vertices[:] for t in mesh.loop_triangles])
    p = co[tris]
    finite = np.isfinite(p).all(axis=(1, 2))
    with np.errstate(invalid="ignore", over="ignore"):
        area = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    return int((~finite).sum() + (finite & ~(area > 0)).sum()), len(tris)


scene, passes, warnings = render(broken=True)
U.log("warnings:\n  " + "\n  ".join(warnings))
U.check_finite_passes(passes, "degenerate scene")
checks = U.Checks()


def expect_warning(text, why):
    if not any(text in w for w in warnings):
        checks.fail(f"no warning containing {text!r} ({why})")


for name in ("NaNVertexGrid", "SmoothNaNGrid", "ZeroAreaFaces"):
    dropped, total = dropped_triangles(name)
    U.check(dropped > 0, f"{name}: the scene has no bad triangles to drop")
    expect_warning(f"object '{name}': dropped {dropped} of {total} triangles", "mesh defects")
if not any("'SmoothNaNGrid'" in w and "corner normals" in w for w in warnings):
    checks.fail("no warning about SmoothNaNGrid's corner normals")
for lamp in ("ZeroAreaLamp", "ZeroStrengthLamp"):
    expect_warning(f"light '{lamp}'", "a lamp that emits nothing")
# The core drops a non-finite sample with a warning: none may have been needed.
checks.fail(*[f"samples were dropped: {w}" for w in warnings if "non-finite" in w])
for lamp in ("ZeroRadiusLamp", "ZeroRadiusSpot"):
    if any(f"'{lamp}'" in w for w in warnings):
        checks.fail(f"{lamp} is a valid point light but was warned about")

_, control, control_warnings = render(broken=False)
U.check(not control_warnings, f"the control scene has warnings: {control_warnings}")
checks.fail(*U.same_within_noise(passes["Combined"], control["Combined"], "against the control",
                                  MEAN_TOLERANCE, BLOCK_RELMSE_TOLERANCE))
checks.finish()
U.log("passed")
