"""Meshes (add_mesh: values, dtypes, shapes, strides, optional arrays, names) and object
transforms (add_instance: matrices, mesh and material indices), each rendered when
accepted: alone, unflattened, and on a mesh shared by two objects."""
import array
import math

import numpy as np

from fuzz_support import (BAD_FLOATS, IDENTITY, QUAD_POSITIONS, QUAD_TRIANGLES, Lazy, case, cube_mesh, quad_scene,
                          render, scaling, settings, translation, with_row)

# ---- meshes -----------------------------------------------------------------------


def render_mesh(core, positions=QUAD_POSITIONS, triangles=QUAD_TRIANGLES, name="fuzzed", **optional):
    """Adds the mesh as a second object just in front of the quad and renders."""
    scene = quad_scene(core)
    mesh = scene.add_mesh(name, positions, triangles, **optional)
    scene.add_instance("Fuzzed", mesh, translation(0.0, 0.0, 0.1), [0])
    render(core, scene)


def float32(values):
    """A float32 array of possibly out-of-range doubles (they round to Inf or 0 as they do
    when Blender hands such coordinates over)."""
    with np.errstate(over="ignore", under="ignore"):
        return np.array(values, dtype=np.float64).astype(np.float32)


def poisoned_positions():
    """One coordinate or every coordinate replaced by a bad value."""
    for label, value in BAD_FLOATS.items():
        one = QUAD_POSITIONS.astype(np.float64)
        one[2, 1] = value
        yield f"one_{label}", float32(one)
        yield f"all_{label}", float32(np.full((4, 3), value))
    yield "scaled_1e19", float32(QUAD_POSITIONS * 1e19)  # cross products overflow
    yield "scaled_1e-38", float32(QUAD_POSITIONS * 1e-38)  # areas underflow
    yield "max_float_spread", float32([[-3.4e38, -3.4e38, 0], [3.4e38, -3.4e38, 0], [3.4e38, 3.4e38, 0],
                                       [-3.4e38, 3.4e38, 0]])
    yield "far_away_1e30", float32(QUAD_POSITIONS + 1e30)
    yield "sliver", float32([[0, 0, 0], [1, 0, 0], [2, 1e-30, 0], [3, 0, 0]])


def offset_view(data, dtype, offset):
    """An unaligned view: the buffer starts `offset` bytes into a bytes object."""
    raw = b"\0" * offset + np.ascontiguousarray(data, dtype=dtype).tobytes()
    return np.frombuffer(raw, dtype=dtype, offset=offset).reshape(np.shape(data))


def layout_variants(data, dtype):
    """The same values under strides, orders and containers the buffer reader must handle."""
    doubled = np.repeat(np.asarray(data, dtype), 2, axis=0)
    yield "strided_rows", doubled[::2]
    yield "reversed_rows", np.asarray(data, dtype)[::-1]
    yield "reversed_columns", np.asarray(data, dtype)[:, ::-1]
    yield "fortran", np.asfortranarray(np.asarray(data, dtype))
    yield "transposed", np.asarray(data, dtype).T
    yield "broadcast_row", np.broadcast_to(np.asarray(data, dtype)[0], np.shape(data))
    yield "readonly", np.asarray(data, dtype).copy()
    yield "unaligned", offset_view(data, dtype, 1)
    yield "big_endian", np.asarray(data, dtype).astype(np.dtype(dtype).newbyteorder(">"))
    yield "flat", np.asarray(data, dtype).ravel()
    yield "extra_axis", np.asarray(data, dtype)[..., None]
    yield "list", np.asarray(data).tolist()
    yield "memoryview", memoryview(np.ascontiguousarray(data, dtype))
    yield "memoryview_bytes", memoryview(np.ascontiguousarray(data, dtype)).cast("B")
    yield "bytes", np.ascontiguousarray(data, dtype).tobytes()
    yield "array_module", array.array(np.dtype(dtype).char, np.asarray(data, dtype).ravel().tolist())
    yield "empty", np.zeros((0, 3), dtype)
    yield "empty_flat", np.zeros(0, dtype)
    yield "scalar", np.asarray(data, dtype).ravel()[0]
    yield "zero_dim", np.array(np.asarray(data, dtype).ravel()[0])


def dtype_variants(data):
    for dtype in ("float64", "float16", "int32", "int64", "uint8", "bool", "complex64", "object", "U4"):
        yield dtype, np.asarray(data).astype(dtype)


def shape_variants(data):
    flat = np.asarray(data).ravel()
    yield "width_2", flat[:8].reshape(4, 2)
    yield "width_4", np.concatenate([flat, flat[:4]]).reshape(4, 4)
    yield "flat_length_10", flat[:10]
    yield "grid_2x2x3", flat.reshape(2, 2, 3)
    yield "one_row", flat[:3].reshape(1, 3)


def mesh_position_cases():
    for label, positions in poisoned_positions():
        yield case(f"mesh/positions/{label}", render_mesh, positions=positions)
    for label, positions in layout_variants(QUAD_POSITIONS, np.float32):
        yield case(f"mesh/positions/{label}", render_mesh, positions=positions)
    for label, positions in [*dtype_variants(QUAD_POSITIONS), *shape_variants(QUAD_POSITIONS)]:
        yield case(f"mesh/positions/{label}", render_mesh, positions=positions)
    for label, positions in {"none": None, "str": "0 0 0", "int": 5, "dict": {}}.items():
        yield case(f"mesh/positions/{label}", render_mesh, positions=positions, wrong_type=True)


def bad_triangles():
    for label, value in {"one_past_end": 4, "int32_max": 2**31 - 1, "minus_1": -1, "int32_min": -2**31}.items():
        yield label, np.array([[0, 1, 2], [0, 2, value]], np.int64).astype(np.int32)
    yield "uint32_max", np.array([[0, 1, 2], [0, 2, 2**32 - 1]], np.uint32)
    yield "uint32_2_31", np.array([[0, 1, 2], [0, 2, 2**31]], np.uint32)
    yield "all_zero", np.zeros((2, 3), np.int32)
    yield "repeated_vertex", np.array([[0, 0, 1], [2, 2, 2]], np.int32)
    for dtype in ("int64", "uint64", "int16", "uint8", "float32", "float64", "bool", "object"):
        yield dtype, QUAD_TRIANGLES.astype(dtype)
    yield "int64_2_40", np.array([[0, 1, 2], [0, 2, 2**40]], np.int64)
    yield "width_2", QUAD_TRIANGLES.ravel()[:6].reshape(3, 2)
    yield "width_4", np.array([[0, 1, 2, 3], [0, 2, 3, 1]], np.int32)
    yield "flat_length_5", QUAD_TRIANGLES.ravel()[:5]
    yield "hundred_thousand_overlapping", Lazy(lambda: np.tile(QUAD_TRIANGLES, (50_000, 1)))


def mesh_triangle_cases():
    for label, triangles in bad_triangles():
        yield case(f"mesh/triangles/{label}", render_mesh, triangles=triangles)
    for label, triangles in layout_variants(QUAD_TRIANGLES, np.int32):
        yield case(f"mesh/triangles/{label}", render_mesh, triangles=triangles)
    for label, triangles in {"none": None, "str": "0 1 2", "float": 1.5}.items():
        yield case(f"mesh/triangles/{label}", render_mesh, triangles=triangles, wrong_type=True)


def per_corner(item_shape, value=0.0, dtype=np.float32, triangles=2):
    return float32(np.full((triangles, 3, *item_shape), value)).astype(dtype)


def optional_array_variants():
    """Bad values and shapes of the per-corner and per-triangle arrays."""
    up = np.tile(np.array([0, 0, 1], np.float32), (2, 3, 1))
    for label, value in {"nan": math.nan, "inf": math.inf, "1e39": 1e39, "zero": 0.0, "denormal": 1e-45}.items():
        yield f"corner_normals/{label}", dict(corner_normals=per_corner((3,), value))
        yield f"corner_uvs/{label}", dict(corner_uvs=per_corner((2,), value))
        yield f"corner_tangents/{label}", dict(corner_tangents=per_corner((4,), value))
    yield "corner_normals/wrong_count", dict(corner_normals=per_corner((3,), 1.0, triangles=3))
    yield "corner_normals/width_2", dict(corner_normals=per_corner((2,), 1.0))
    yield "corner_normals/reversed", dict(corner_normals=up[::-1])
    yield "corner_normals/broadcast", dict(corner_normals=np.broadcast_to(up[0, 0], (2, 3, 3)))
    yield "corner_normals/float64", dict(corner_normals=up.astype(np.float64))
    yield "corner_uvs/wrong_count", dict(corner_uvs=per_corner((2,), 0.5, triangles=1))
    yield "corner_uvs/width_3", dict(corner_uvs=per_corner((3,), 0.5))
    yield "corner_tangents/width_3", dict(corner_tangents=per_corner((3,), 1.0))
    yield "corner_tangents/sign_zero", dict(corner_tangents=per_corner((4,), 0.0) + np.float32([1, 0, 0, 0]))
    for label, slots in {"out_of_range": [5, 0], "minus_1": [-1, 0], "int32_max": [2**31 - 1, 0]}.items():
        yield f"material_slots/{label}", dict(material_slots=np.array(slots, np.int32))
    yield "material_slots/uint32_max", dict(material_slots=np.array([2**32 - 1, 0], np.uint32))
    yield "material_slots/wrong_count", dict(material_slots=np.zeros(3, np.int32))
    yield "material_slots/float", dict(material_slots=np.zeros(2, np.float32))
    for label, space in {"nan": [[math.nan] * 3, [1] * 3], "zero_size": [[0] * 3, [0] * 3],
                         "inf": [[0] * 3, [math.inf] * 3], "huge": [[1e39] * 3, [1e39] * 3],
                         "length_5": [0.0] * 5}.items():
        yield f"texture_space/{label}", dict(texture_space=space)


def polygon_variants():
    """Polygon lists for Blender-style smooth normals: valid, broken and half given."""
    quad = dict(polygon_corners=np.array([0, 1, 2, 3], np.int32), polygon_starts=np.array([0], np.int32))
    yield "valid_quad", quad
    yield "start_beyond_corners", dict(quad, polygon_starts=np.array([5], np.int32))
    yield "starts_decreasing", dict(quad, polygon_starts=np.array([2, 0], np.int32))
    yield "starts_empty", dict(quad, polygon_starts=np.zeros(0, np.int32))
    yield "corner_out_of_range", dict(quad, polygon_corners=np.array([0, 1, 9], np.int32))
    yield "corners_empty", dict(quad, polygon_corners=np.zeros(0, np.int32))
    yield "two_corner_polygons", dict(polygon_corners=np.array([0, 1, 2, 3], np.int32),
                                      polygon_starts=np.array([0, 2], np.int32))
    yield "start_int32_max", dict(quad, polygon_starts=np.array([2**31 - 1], np.int32))
    yield "corners_only", dict(polygon_corners=quad["polygon_corners"])
    yield "with_corner_normals", dict(quad, corner_normals=per_corner((3,), 1.0))
    yield "smooth_value_2", dict(quad, smooth_triangles=np.array([2, 1], np.int32))
    yield "smooth_wrong_count", dict(quad, smooth_triangles=np.array([1], np.int32))
    yield "smooth_without_polygons", dict(smooth_triangles=np.array([1, 1], np.int32))
    yield "nan_vertex", dict(quad, positions=float32([[0, 0, 0], [1, 0, 0], [math.nan, 1, 0], [0, 1, 0]]))


def mesh_optional_cases():
    for label, kwargs in optional_array_variants():
        yield case(f"mesh/{label}", render_mesh, **kwargs)
    for label, kwargs in polygon_variants():
        yield case(f"mesh/polygons/{label}", render_mesh, **kwargs)


def mesh_name_cases():
    names = {"empty": "", "non_ascii": "Würfel ☃", "surrogate": "\udcff", "nul": "a\0b",
             "megabyte": Lazy(lambda: "m" * 1_000_000), "invalid_utf8_bytes": b"\xff\xfe"}
    for label, name in names.items():
        yield case(f"mesh/name/{label}", render_mesh, name=name)


# ---- object transforms ------------------------------------------------------------


def render_instance(core, matrix, layout="single", mesh=None, materials=(0,), **instance_kwargs):
    """Places a cube with `matrix` where the camera sees it: as the only user of its mesh
    (flattened, or not: layout 'single' and 'unflattened') or sharing its mesh with an
    untransformed cube behind it ('shared')."""
    scene = quad_scene(core, quad=False)
    own_mesh = scene.add_mesh("cube", *cube_mesh())
    if layout == "shared":
        scene.add_instance("Neighbour", own_mesh, translation(0.0, 0.0, -4.0), [0])
    scene.add_instance("Fuzzed", own_mesh if mesh is None else mesh, matrix, list(materials), **instance_kwargs)
    render(core, scene, settings(core, flatten_meshes=layout != "unflattened"))


def bad_matrices():
    """Degenerate, non-finite, out-of-float-range and non-affine object matrices."""
    lifted = IDENTITY
    for label, value in {"nan": math.nan, "inf": math.inf, "1e39": 1e39, "3e38": 3e38}.items():
        yield f"translation_{label}", translation(0.0, 0.0, value)
        yield f"diagonal_{label}", with_row(lifted, 0, (value, 0.0, 0.0, 0.0))
        yield f"last_row_{label}", with_row(lifted, 3, (0.0, 0.0, 0.0, value))
    yield "zero_scale_z", scaling(1.0, 1.0, 0.0)
    yield "zero_scale_x", scaling(0.0, 1.0, 1.0)
    yield "zero_scale_all", scaling(0.0, 0.0, 0.0)
    yield "zero_matrix", ((0.0,) * 4,) * 4
    yield "rank_1", ((1.0, 1.0, 1.0, 0.0),) * 3 + ((0.0, 0.0, 0.0, 1.0),)
    yield "scale_1e-30", scaling(1e-30, 1e-30, 1e-30)
    yield "scale_1e-45", scaling(1e-45, 1e-45, 1e-45)
    yield "scale_1e19", scaling(1e19, 1e19, 1e19)
    yield "scale_1e30_z", scaling(1.0, 1.0, 1e30)
    yield "mirrored", scaling(-1.0, 1.0, 1.0)
    yield "shear_1e20", with_row(lifted, 0, (1.0, 1e20, 0.0, 0.0))
    yield "translation_1e30", translation(1e30, 1e30, 1e30)
    yield "non_affine_perspective", with_row(lifted, 3, (0.0, 0.0, 1.0, 1.0))
    yield "non_affine_zero_row", with_row(lifted, 3, (0.0, 0.0, 0.0, 0.0))
    yield "non_affine_w_2", with_row(lifted, 3, (0.0, 0.0, 0.0, 2.0))
    yield "non_affine_w_minus_1", with_row(lifted, 3, (0.0, 0.0, 0.0, -1.0))


def malformed_matrices():
    """Matrices of the wrong shape or element type."""
    yield "rows_3x3", tuple(r[:3] for r in IDENTITY[:3])
    yield "rows_4x3", tuple(r[:3] for r in IDENTITY)
    yield "rows_5x5", tuple(tuple(float(i == j) for j in range(5)) for i in range(5))
    yield "flat_16", sum(IDENTITY, ())
    yield "flat_15", sum(IDENTITY, ())[:15]
    yield "ragged", (IDENTITY[0], IDENTITY[1][:2], IDENTITY[2], IDENTITY[3])
    yield "numpy_float32", np.array(IDENTITY, np.float32)
    yield "numpy_reversed", np.array(IDENTITY)[::-1]
    yield "numpy_strided", np.repeat(np.array(IDENTITY), 2, axis=1)[:, ::2]
    yield "string_rows", ("1 0 0 0", "0 1 0 0", "0 0 1 0", "0 0 0 1")
    yield "str", "identity"
    yield "none", None


def transform_matrix_cases():
    for label, matrix in bad_matrices():
        for layout in ("single", "unflattened", "shared"):
            yield case(f"transform/{label}/{layout}", render_instance, matrix=matrix, layout=layout)
    for label, matrix in malformed_matrices():
        yield case(f"transform/malformed/{label}", render_instance, matrix=matrix, wrong_type=label in ("str", "none"))


def transform_argument_cases():
    for label, mesh in {"minus_1": -1, "one_past_end": 2, "int32_max": 2**31 - 1, "int64_max": 2**63 - 1,
                        "int64_min": -2**63, "2_63": 2**63, "2_64": 2**64}.items():
        yield case(f"instance/mesh_index/{label}", render_instance, matrix=IDENTITY, mesh=mesh)
    for label, materials in {"out_of_range": [5], "minus_1": [-1], "2_32": [2**32], "2_64": [2**64],
                             "str": ["a"], "none_item": [None], "thousand_slots": [0] * 1000}.items():
        yield case(f"instance/materials/{label}", render_instance, matrix=IDENTITY, materials=materials)
    for label, index in {"minus_1": -1, "2_31": 2**31, "int32_min_minus_1": -2**31 - 1}.items():
        yield case(f"instance/pass_index/{label}", render_instance, matrix=IDENTITY, pass_index=index)
    for label, value in {"nan": math.nan, "inf": math.inf, "minus_1": -1.0, "2": 2.0, "1e-300": 1e-300}.items():
        yield case(f"instance/shadow_terminator_offset/{label}", render_instance, matrix=IDENTITY,
                   shadow_terminator_offset=value)
        yield case(f"instance/shadow_terminator_geometry_offset/{label}", render_instance, matrix=IDENTITY,
                   shadow_terminator_geometry_offset=value)


def cases():
    yield from mesh_position_cases()
    yield from mesh_triangle_cases()
    yield from mesh_optional_cases()
    yield from mesh_name_cases()
    yield from transform_matrix_cases()
    yield from transform_argument_cases()
