"""Camera projection: perspective and orthographic, non-square frames, lens shift,
and render regions, checked against Blender's own projection.

Three small emissive spheres (pure red, green and blue, so each colour channel sees
one marker) under a black world. For each camera set-up the centroid of each
channel's light must land where bpy_extras.object_utils.world_to_camera_view puts
the sphere's centre (times the frame size, minus the region's origin when cropped),
within 0.3 px. Cycles, checked with `-- CYCLES`, lands within 0.1 px; a
half-pixel offset of the pixel centres, a swapped sensor fit, a sign error in the
shift (6-16 px here) or a region placed wrongly all fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_camera.py [-- ENGINE]
"""
import math
import os
import sys

import numpy as np
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

TOLERANCE_PX = 0.3
MARKERS = {0: (-1.2, 0.0, 0.6), 1: (0.9, 0.5, -0.4), 2: (0.3, -1.0, 0.9)}  # channel: position

engine = U.engine_arg()
scene = U.empty_scene()
U.world(scene, (0.0, 0.0, 0.0))
for channel, position in MARKERS.items():
    colour = tuple(1.0 if c == channel else 0.0 for c in range(3))
    U.ico_sphere(f"Marker{'RGB'[channel]}", 0.15, 3,
                 U.emission_material(f"Emit{'RGB'[channel]}", colour, 4.0), position)
cam = U.camera(scene, (0.3, -10.0, 0.2), (math.radians(90), 0.0, math.radians(-2)),
               lens=50.0)

# name, camera type, resolution, shift, ortho scale, border (x0, x1, y0, y1), crop
CASES = [
    ("perspective, landscape, shift", 'PERSP', (96, 64), (0.12, -0.08), None, None, True),
    ("perspective, portrait, shift", 'PERSP', (64, 96), (-0.1, 0.06), None, None, True),
    ("orthographic, portrait, shift", 'ORTHO', (64, 96), (-0.1, 0.15), 5.0, None, True),
    ("perspective, shift, region cropped", 'PERSP', (96, 64), (0.12, -0.08), None,
     (0.0625, 0.75, 0.25, 0.875), True),
    ("orthographic, region not cropped", 'ORTHO', (96, 64), (0.05, 0.1), 6.0,
     (0.0625, 0.75, 0.125, 0.875), False),
]

checks = U.Checks()
for name, kind, res, shift, ortho_scale, border, crop in CASES:
    cam.data.type = kind
    cam.data.shift_x, cam.data.shift_y = shift
    if ortho_scale:
        cam.data.ortho_scale = ortho_scale
    U.matched_settings.apply(scene, samples=16, seed=0, resolution=res, threads=2,
                             filter_type='BOX', filter_width=1.0)
    r = scene.render
    r.use_border = border is not None
    r.use_crop_to_border = crop
    origin = np.zeros(2)
    if border:
        r.border_min_x, r.border_max_x, r.border_min_y, r.border_max_y = border
        if crop:
            origin = np.array([border[0] * res[0], border[2] * res[1]])
    a, _ = U.render(scene, engine)
    U.check_finite(a, name)
    h, w = a.shape[:2]
    ys, xs = np.mgrid[0:h, 0:w] + 0.5   # pixel centres
    for channel, position in MARKERS.items():
        ndc = world_to_camera_view(scene, cam, Vector(position))
        expected = np.array([ndc.x * res[0], ndc.y * res[1]]) - origin
        U.check(2 <= expected[0] <= w - 2 and 2 <= expected[1] <= h - 2,
                f"{name}: test set-up error, marker {'RGB'[channel]} is predicted at "
                f"{expected.round(2)}, not inside the {w}x{h} result")
        weight = a[..., channel].astype(np.float64)
        total = weight.sum()
        if total <= 0:
            checks.fail(f"{name}: marker {'RGB'[channel]} not in the image")
            continue
        got = np.array([(weight * xs).sum() / total, (weight * ys).sum() / total])
        err = float(np.hypot(*(got - expected)))
        U.log(f"{name}: marker {'RGB'[channel]} at {got.round(3)}, expected "
              f"{expected.round(3)}, error {err:.3f} px")
        if err > TOLERANCE_PX:
            checks.fail(f"{name}: marker {'RGB'[channel]} at {got.round(2)}, "
                        f"expected {expected.round(2)} ({err:.2f} px off)")
    if border and not crop:
        x0, y0 = int(border[0] * res[0]), int(border[2] * res[1])
        x1, y1 = int(border[1] * res[0]), int(border[3] * res[1])
        outside = a.copy()
        outside[y0:y1, x0:x1] = 0
        if outside.any():
            checks.fail(f"{name}: pixels outside the region are not empty")
checks.finish()
U.log("passed")
