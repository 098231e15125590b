"""Lamps of every type and shape (add_light: power, sizes, angles, matrices) and the
camera (set_camera: every field at extreme but finite, non-finite and nonsense values,
perspective and orthographic, with and without depth of field)."""
import math

from fuzz_support import (BAD_FLOATS, IDENTITY, case, quad_scene, render, render_both_kernels, scaling,
                          translation, with_row)

LIGHT_TYPES = ("POINT", "SPOT", "SUN", "AREA")
AREA_SHAPES = ("SQUARE", "RECTANGLE", "DISK", "ELLIPSE")
LIGHT_SIZE_FIELDS = ("radius", "spot_size", "spot_blend", "angle", "size_x", "size_y")
# A lamp 2 m above the quad, pointing down (lamps shine along their -Z).
ABOVE = translation(0.0, 0.0, 2.0)

# ---- lights -----------------------------------------------------------------------


def render_light(core, light_type, matrix=ABOVE, power=(100.0, 100.0, 100.0), **light_kwargs):
    """The quad lit by the fuzzed lamp alone, rendered with both kernels."""
    scene = quad_scene(core, light=False)
    scene.add_light("Fuzzed", light_type, matrix, power, **light_kwargs)
    render_both_kernels(core, scene)


def bad_powers():
    for label, value in BAD_FLOATS.items():
        yield label, (value,) * 3
    yield "one_channel_3e38", (3e38, 0.0, 0.0)
    yield "negative_channel", (-1.0, 1.0, 1.0)
    yield "length_2", (1.0, 2.0)
    yield "str", "white"


def bad_light_matrices():
    yield "zero_scale_z", with_row(scaling(1.0, 1.0, 0.0), 2, (0.0, 0.0, 0.0, 2.0))
    yield "zero_matrix", ((0.0,) * 4,) * 4
    yield "nan", with_row(ABOVE, 0, (math.nan, 0.0, 0.0, 0.0))
    yield "scale_1e39", with_row(ABOVE, 0, (1e39, 0.0, 0.0, 0.0))
    yield "scale_1e-30", with_row(scaling(1e-30, 1e-30, 1e-30), 2, (0.0, 0.0, 1e-30, 2.0))
    yield "non_affine", with_row(ABOVE, 3, (0.0, 0.0, 1.0, 1.0))
    yield "in_the_quad", IDENTITY
    yield "far_1e30", translation(0.0, 0.0, 1e30)


def light_cases():
    for light_type in LIGHT_TYPES:
        prefix = f"light/{light_type.lower()}"
        for label, power in bad_powers():
            yield case(f"{prefix}/power/{label}", render_light, light_type=light_type, power=power)
        for field in LIGHT_SIZE_FIELDS:
            for label, value in BAD_FLOATS.items():
                yield case(f"{prefix}/{field}/{label}", render_light, light_type=light_type, **{field: value})
        for label, matrix in bad_light_matrices():
            yield case(f"{prefix}/matrix/{label}", render_light, light_type=light_type, matrix=matrix)
        yield case(f"{prefix}/power_3e38_radius_0", render_light, light_type=light_type, power=(3e38,) * 3,
                   radius=0.0, size_x=0.0, size_y=0.0, angle=0.0)
    for shape in AREA_SHAPES:
        for label, value in {"0": 0.0, "1e-30": 1e-30, "3e38": 3e38, "1e39": 1e39}.items():
            yield case(f"light/area/{shape.lower()}/sizes_{label}", render_light, light_type="AREA", shape=shape,
                       size_x=value, size_y=value)
    for label, light_type in {"empty": "", "lowercase": "point", "mesh": "MESH", "surrogate": "\udc80"}.items():
        yield case(f"light/type/{label}", render_light, light_type=light_type)
    yield case("light/area/shape/unknown", render_light, light_type="AREA", shape="STAR")


# ---- camera -----------------------------------------------------------------------

CAMERA_FIELDS = ("half_width", "half_height", "shift_x", "shift_y", "clip_start", "clip_end",
                 "aperture_radius", "focus_distance", "aperture_rotation", "aperture_ratio")
# The extreme but finite values, besides the generic ones.
CAMERA_EXTREMES = {"1.8e18": 1.8e18, "1e19": 1e19, "1e150": 1e150, "-1e300": -1e300}


def render_camera(core, projection="PERSP", depth_of_field=False, **camera_kwargs):
    """The quad seen through the fuzzed camera; with depth of field, through a 5-bladed
    aperture focused on the quad."""
    scene = quad_scene(core, camera=False)
    kwargs = dict(projection=projection, matrix=translation(0.0, 0.0, 5.0), half_width=0.15,
                  half_height=0.15, clip_start=0.1, clip_end=100.0)
    if depth_of_field:
        kwargs.update(aperture_radius=0.05, focus_distance=5.0, aperture_blades=5)
    kwargs.update(camera_kwargs)
    scene.set_camera(**kwargs)
    render(core, scene)


def bad_camera_matrices():
    eye = translation(0.0, 0.0, 5.0)
    yield "zero_scale_z", with_row(scaling(1.0, 1.0, 0.0), 2, (0.0, 0.0, 0.0, 5.0))
    yield "rank_1", ((1.0, 1.0, 1.0, 0.0), (1.0, 1.0, 1.0, 0.0), (1.0, 1.0, 1.0, 5.0), (0.0, 0.0, 0.0, 1.0))
    yield "scale_1e-30", with_row(scaling(1e-30, 1e-30, 1e-30), 2, (0.0, 0.0, 1e-30, 5.0))
    yield "scale_1e30", with_row(scaling(1e30, 1e30, 1e30), 2, (0.0, 0.0, 1e30, 5.0))
    yield "nan", with_row(eye, 0, (math.nan, 0.0, 0.0, 0.0))
    yield "inf_translation", translation(0.0, 0.0, math.inf)
    yield "translation_1e39", translation(0.0, 0.0, 1e39)
    yield "translation_1e30", translation(0.0, 0.0, 1e30)
    yield "non_affine", with_row(eye, 3, (0.0, 0.0, 1.0, 1.0))
    yield "mirrored", with_row(scaling(-1.0, 1.0, 1.0), 2, (0.0, 0.0, 1.0, 5.0))


def camera_projection_cases(projection):
    prefix = f"camera/{projection.lower()}"
    for field in CAMERA_FIELDS:
        dof = field.startswith("aperture") or field == "focus_distance"
        for label, value in {**BAD_FLOATS, **CAMERA_EXTREMES}.items():
            yield case(f"{prefix}/{field}/{label}", render_camera, projection=projection, depth_of_field=dof,
                       **{field: value})
    for label, blades in {"minus_1": -1, "1": 1, "2": 2, "1000": 1000, "int32_max": 2**31 - 1,
                          "2_31": 2**31, "2_63": 2**63}.items():
        yield case(f"{prefix}/aperture_blades/{label}", render_camera, projection=projection,
                   depth_of_field=True, aperture_blades=blades)
    for label, matrix in bad_camera_matrices():
        yield case(f"{prefix}/matrix/{label}", render_camera, projection=projection, matrix=matrix)
    clips = {"start_after_end": (10.0, 1.0), "start_equals_end": (1.0, 1.0), "tiny_to_huge": (1e-30, 1e30),
             "end_1e39": (0.1, 1e39), "both_beyond_quad": (50.0, 60.0)}
    for label, (start, end) in clips.items():
        yield case(f"{prefix}/clip/{label}", render_camera, projection=projection, clip_start=start,
                   clip_end=end)


def camera_cases():
    yield from camera_projection_cases("PERSP")
    yield from camera_projection_cases("ORTHO")
    for label, projection in {"pano": "PANO", "empty": "", "lowercase": "persp"}.items():
        yield case(f"camera/projection/{label}", render_camera, projection=projection)
    yield case("camera/orthographic_half_width_1.8e18_both_axes", render_camera, projection="ORTHO",
               half_width=1.8e18, half_height=1.8e18)


def cases():
    yield from light_cases()
    yield from camera_cases()
