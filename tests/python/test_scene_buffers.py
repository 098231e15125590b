"""SceneDesc.add_mesh and friends: malformed buffers raise TypeError/ValueError
naming the mesh and the field, never crash, and valid buffers in every accepted
layout are stored exactly."""
import array
import math

import numpy as np
import pytest

from conftest import IDENTITY, QUAD_POSITIONS, QUAD_TRIANGLES


@pytest.fixture
def scene(core):
    return core.SceneDesc()


def add(scene, **overrides):
    args = dict(name="Cube", positions=QUAD_POSITIONS, triangles=QUAD_TRIANGLES)
    args.update(overrides)
    return scene.add_mesh(**args)


# ---- accepted layouts -----------------------------------------------------------

def test_valid_mesh_is_stored_exactly(scene):
    normals = np.tile(np.array([0, 0, 1], np.float32), (2, 3, 1))
    uvs = np.arange(12, dtype=np.float32).reshape(2, 3, 2) / 12
    slots = np.array([0, 1], np.int32)
    index = add(scene, corner_normals=normals, corner_uvs=uvs, material_slots=slots)
    assert index == 0
    assert (scene.mesh_count, scene.triangle_count, scene.vertex_count) == (1, 2, 4)
    info = scene.mesh_info(0)
    assert info["name"] == "Cube"
    np.testing.assert_array_equal(info["positions"], QUAD_POSITIONS)
    np.testing.assert_array_equal(info["triangles"], QUAD_TRIANGLES)
    np.testing.assert_array_equal(info["corner_normals"], normals)
    np.testing.assert_array_equal(info["corner_uvs"], uvs)
    np.testing.assert_array_equal(info["material_slots"], slots)


def test_optional_arrays_absent(scene):
    add(scene)
    info = scene.mesh_info(0)
    assert info["corner_normals"] is None and info["corner_uvs"] is None
    assert info["material_slots"] is None


@pytest.mark.parametrize("layout", ["flat", "nested"])
def test_flat_and_nested_layouts_agree(scene, layout):
    normals = np.random.default_rng(1).normal(size=(2, 3, 3)).astype(np.float32)
    uvs = np.random.default_rng(2).random((2, 3, 2)).astype(np.float32)
    if layout == "flat":
        add(scene, positions=QUAD_POSITIONS.ravel(), triangles=QUAD_TRIANGLES.ravel(),
            corner_normals=normals.ravel(), corner_uvs=uvs.ravel())
    else:
        add(scene, corner_normals=normals.reshape(6, 3), corner_uvs=uvs.reshape(6, 2))
    info = scene.mesh_info(0)
    np.testing.assert_array_equal(info["positions"], QUAD_POSITIONS)
    np.testing.assert_array_equal(info["corner_normals"], normals)
    np.testing.assert_array_equal(info["corner_uvs"], uvs)


def test_uint32_indices_and_array_module_buffers(scene):
    positions = array.array("f", QUAD_POSITIONS.ravel().tolist())
    triangles = array.array("I", QUAD_TRIANGLES.ravel().tolist())
    add(scene, positions=positions, triangles=triangles)
    np.testing.assert_array_equal(scene.mesh_info(0)["triangles"], QUAD_TRIANGLES)


def test_non_contiguous_buffers_are_gathered(scene):
    wide = np.zeros((4, 6), np.float32)
    wide[:, ::2] = QUAD_POSITIONS  # every other column: strided view
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    tris = np.asfortranarray(QUAD_TRIANGLES)
    assert not tris.flags.c_contiguous
    add(scene, positions=strided, triangles=tris)
    info = scene.mesh_info(0)
    np.testing.assert_array_equal(info["positions"], QUAD_POSITIONS)
    np.testing.assert_array_equal(info["triangles"], QUAD_TRIANGLES)


# ---- rejected buffers -----------------------------------------------------------

@pytest.mark.parametrize("field,value,message", [
    ("positions", QUAD_POSITIONS.astype(np.float64), "positions: expected dtype float32, got float64"),
    ("positions", QUAD_POSITIONS.astype(np.float16), "positions: expected dtype float32, got float16"),
    ("triangles", QUAD_TRIANGLES.astype(np.int64), "triangles: expected dtype int32 or uint32, got int64"),
    ("triangles", QUAD_TRIANGLES.astype(np.float32), "triangles: expected dtype int32 or uint32, got float32"),
    ("triangles", QUAD_TRIANGLES.astype(">i4"), r"triangles: expected dtype int32 or uint32, got int32 \(big-endian\)"),
    ("corner_normals", np.zeros((2, 3, 3), np.float64), "corner_normals: expected dtype float32"),
    ("corner_uvs", np.zeros((2, 3, 2), np.int32), "corner_uvs: expected dtype float32"),
    ("material_slots", np.zeros(2, np.float32), "material_slots: expected dtype int32 or uint32"),
    ("material_slots", np.zeros(2, np.int16), "material_slots: expected dtype int32 or uint32, got int16"),
])
def test_wrong_dtype_is_type_error(scene, field, value, message):
    with pytest.raises(TypeError, match="mesh 'Cube': " + message):
        add(scene, **{field: value})
    assert scene.mesh_count == 0


@pytest.mark.parametrize("field,value", [
    ("positions", [[0.0, 0.0, 0.0]] * 4),
    ("triangles", [0, 1, 2]),
    ("positions", "not a buffer"),
])
def test_python_lists_are_rejected(scene, field, value):
    with pytest.raises(TypeError, match=f"mesh 'Cube': {field}: expected a buffer"):
        add(scene, **{field: value})


@pytest.mark.parametrize("field,value,message", [
    ("positions", QUAD_POSITIONS.ravel()[:-1], "positions: wrong length"),
    ("positions", QUAD_POSITIONS[:, :2], r"positions: shape \(4, 2\) not accepted"),
    ("positions", QUAD_POSITIONS.reshape(1, 4, 3), "positions: shape"),
    ("triangles", QUAD_TRIANGLES.ravel()[:5], "triangles: wrong length"),
    ("corner_normals", np.zeros(17, np.float32), "corner_normals: wrong length"),
    ("corner_normals", np.zeros((3, 3, 3), np.float32), "corner_normals: wrong length"),
    ("corner_normals", np.zeros((2, 9), np.float32), "corner_normals: shape"),
    ("corner_uvs", np.zeros((2, 3, 3), np.float32), "corner_uvs: shape"),
    ("corner_uvs", np.zeros(10, np.float32), "corner_uvs: wrong length"),
    ("material_slots", np.zeros(3, np.int32), "material_slots: wrong length"),
    ("material_slots", np.zeros((2, 1), np.int32), "material_slots: shape"),
])
def test_wrong_length_or_shape_is_value_error(scene, field, value, message):
    with pytest.raises(ValueError, match="mesh 'Cube': " + message):
        add(scene, **{field: value})
    assert scene.mesh_count == 0


@pytest.mark.parametrize("triangles,message", [
    (np.array([[0, 1, 4], [0, 2, 3]], np.int32), r"index 4 at item 0 is out of range \(must be < 4\)"),
    (np.array([[0, 1, 2], [0, -1, 3]], np.int32), "index -1 at item 1 is negative"),
    (np.array([[0, 1, 2], [0, 2, 0xFFFFFFFF]], np.uint32), "index 4294967295 at item 1 is out of range"),
])
def test_triangle_index_out_of_range(scene, triangles, message):
    with pytest.raises(ValueError, match="mesh 'Cube': triangles: " + message):
        add(scene, triangles=triangles)


def test_negative_material_slot(scene):
    with pytest.raises(ValueError, match="mesh 'Cube': material_slots: index -3 at item 1 is negative"):
        add(scene, material_slots=np.array([0, -3], np.int32))


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_positions_are_kept_for_the_core(scene, bad):
    """The core drops the triangles that use them and reports it (Session.mesh_defects)."""
    positions = QUAD_POSITIONS.copy()
    positions[2, 1] = bad
    add(scene, positions=positions)
    assert np.array_equal(scene.mesh_info(0)["positions"], positions, equal_nan=True)


def test_non_finite_corner_normals_are_kept_for_the_core(scene):
    normals = np.zeros((2, 3, 3), np.float32)
    normals[1, 2, 0] = np.nan
    add(scene, corner_normals=normals)
    assert np.isnan(scene.mesh_info(0)["corner_normals"]).sum() == 1


def test_non_finite_corner_uvs(scene):
    values = np.zeros((2, 3, 2), np.float32)
    values[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="mesh 'Cube': corner_uvs: value .* of item 1 is NaN"):
        add(scene, corner_uvs=values)


def test_empty_mesh(scene):
    with pytest.raises(ValueError, match="mesh 'Cube': positions is empty"):
        add(scene, positions=np.zeros((0, 3), np.float32), triangles=np.zeros((0, 3), np.int32))
    with pytest.raises(ValueError, match="mesh 'Cube': triangles is empty"):
        add(scene, triangles=np.zeros((0, 3), np.int32))


def test_empty_name(scene):
    with pytest.raises(ValueError, match="name must not be empty"):
        add(scene, name="")


def test_failed_add_leaves_scene_unchanged(scene):
    add(scene)
    with pytest.raises(ValueError):
        add(scene, name="Broken", triangles=np.array([0, 1, 9], np.int32))
    assert scene.mesh_count == 1 and scene.triangle_count == 2


# ---- instances, materials, lights, camera, world --------------------------------

def test_instance_matrix_forms(core, scene):
    add(scene)
    m = [[1.0, 0.0, 0.0, 2.0], [0.0, 1.0, 0.0, 3.0], [0.0, 0.0, 1.0, 4.0], [0.0, 0.0, 0.0, 1.0]]
    scene.add_instance("A", 0, m)
    scene.add_instance("B", 0, np.array(m))
    scene.add_instance("C", 0, np.array(m).ravel())
    scene.add_instance("D", 0, tuple(map(tuple, m)))
    for i in range(4):
        assert scene.instance_info(i)["matrix"] == tuple(map(tuple, m))
    assert scene.instance_count == 4


@pytest.mark.parametrize("matrix,error,message", [
    (np.eye(3), ValueError, "got 3 rows"),
    ([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]], ValueError, "row 0 has 3 entries"),
    (np.eye(4) * np.nan, ValueError, r"matrix entry \(0, 0\) is not finite"),
    ([["a", 0, 0, 0]] * 4, TypeError, "expected a number, got str"),
    (42, TypeError, "expected a 4x4 matrix"),
    ("abcd", TypeError, "expected a 4x4 matrix"),
])
def test_bad_matrix(scene, matrix, error, message):
    add(scene)
    with pytest.raises(error, match="object 'Obj': matrix: .*" + message):
        scene.add_instance("Obj", 0, matrix)
    assert scene.instance_count == 0


def test_instance_mesh_and_material_range(scene):
    add(scene)
    scene.add_material("m")
    with pytest.raises(ValueError, match=r"object 'Obj': mesh index 1 out of range \(1 meshes defined\)"):
        scene.add_instance("Obj", 1, IDENTITY)
    with pytest.raises(ValueError, match="object 'Obj': mesh index -1 out of range"):
        scene.add_instance("Obj", -1, IDENTITY)
    with pytest.raises(ValueError, match=r"object 'Obj': materials: index 1 at position 0 is out of range"):
        scene.add_instance("Obj", 0, IDENTITY, [1])
    scene.add_instance("Obj", 0, IDENTITY, [0, 0])
    assert scene.instance_info(0)["materials"] == [0, 0]


def test_material_colours(scene):
    i = scene.add_material("Lamp", base_color=(0.1, 0.2, 0.3), emission=(4.0, 5.0, 6.0))
    info = scene.material_info(i)
    assert info["base_color"] == pytest.approx((0.1, 0.2, 0.3))
    assert info["emission"] == (4.0, 5.0, 6.0)
    with pytest.raises(ValueError, match="material 'Bad': base_color: expected 3 components"):
        scene.add_material("Bad", base_color=(1.0, 1.0))
    with pytest.raises(ValueError, match="material 'Bad': emission: component 1 is negative"):
        scene.add_material("Bad", emission=(1.0, -1.0, 0.0))
    with pytest.raises(ValueError, match="material 'Bad': base_color: component 2 is not finite"):
        scene.add_material("Bad", base_color=(1.0, 1.0, math.nan))
    assert scene.material_count == 1


def test_lights(scene):
    scene.add_light("Sun", "SUN", IDENTITY, (3.0, 3.0, 3.0), angle=0.1)
    scene.add_light("Area", "AREA", IDENTITY, (10.0, 10.0, 10.0), shape="ELLIPSE", size_x=2.0, size_y=0.5)
    scene.add_light("Spot", "SPOT", IDENTITY, (1.0, 2.0, 3.0), radius=0.1, spot_size=1.0, spot_blend=0.3)
    assert scene.light_count == 3
    area = scene.light_info(1)
    assert (area["type"], area["shape"], area["size_x"], area["size_y"]) == ("AREA", "ELLIPSE", 2.0, 0.5)
    spot = scene.light_info(2)
    assert spot["spot_size"] == pytest.approx(1.0) and spot["spot_blend"] == pytest.approx(0.3)


@pytest.mark.parametrize("kwargs,message", [
    (dict(type="LAMP"), "light 'L': type: unknown value 'LAMP' .*'POINT', 'SPOT', 'SUN', 'AREA'"),
    (dict(shape="CIRCLE"), "light 'L': shape: unknown value 'CIRCLE'"),
    (dict(type="point"), "unknown value 'point'"),
    (dict(radius=-1.0), r"light 'L': radius: -1 is out of range"),
    (dict(spot_blend=1.5), "light 'L': spot_blend: 1.5 is out of range"),
    (dict(spot_size=0.0), "spot_size must be > 0"),
    (dict(spot_size=4.0), "spot_size: 4 is out of range"),
    (dict(angle=math.nan), "light 'L': angle: must be finite"),
    (dict(size_y=-2.0), "light 'L': size_y"),
    (dict(power=(1.0, -1.0, 1.0)), "light 'L': power: component 1 is negative"),
])
def test_bad_light(scene, kwargs, message):
    args = dict(name="L", type="POINT", matrix=IDENTITY, power=(1.0, 1.0, 1.0))
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        scene.add_light(**args)
    assert scene.light_count == 0


def test_camera(scene):
    scene.set_camera(projection="ORTHO", matrix=IDENTITY, half_width=3.0, half_height=2.0,
                     shift_x=0.5, clip_start=0.01, clip_end=50.0, aperture_radius=0.02,
                     focus_distance=4.0, aperture_blades=6, aperture_ratio=2.0)
    cam = scene.camera_info()
    assert cam["projection"] == "ORTHO"
    assert (cam["half_width"], cam["half_height"], cam["shift_x"]) == (3.0, 2.0, 0.5)
    assert (cam["aperture_blades"], cam["aperture_ratio"], cam["focus_distance"]) == (6, 2.0, 4.0)


@pytest.mark.parametrize("kwargs,message", [
    (dict(projection="PANO"), "camera: projection: unknown value 'PANO'"),
    (dict(half_width=0.0), "half_width and half_height must be > 0"),
    (dict(half_height=-1.0), "camera: half_height"),
    (dict(clip_start=10.0, clip_end=1.0), "clip_end .* must be greater than clip_start"),
    (dict(aperture_radius=0.1, focus_distance=0.0), "focus_distance must be > 0"),
    (dict(aperture_ratio=0.0), r"camera: aperture_ratio: 0 is out of range \[0.001, 1000\]"),
    (dict(aperture_blades=-1), r"camera: aperture_blades: must be an integer in \[0, 1024\]"),
    (dict(matrix=np.eye(4)[:3]), "camera: matrix"),
    (dict(shift_x=math.inf), "camera: shift_x: must be finite"),
])
def test_bad_camera(scene, kwargs, message):
    args = dict(projection="PERSP", matrix=IDENTITY, half_width=0.5, half_height=0.5)
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        scene.set_camera(**args)


def test_world(scene):
    scene.set_world(background=(0.5, 0.25, 0.125))
    assert scene.world_info()["background"] == (0.5, 0.25, 0.125)
    with pytest.raises(ValueError, match="world: background: component 0 is negative"):
        scene.set_world(background=(-1.0, 0.0, 0.0))
    with pytest.raises(TypeError, match="world: background: expected an RGB triple"):
        scene.set_world(background=1.0)


# ---- smooth normals from polygons --------------------------------------------------

def test_polygons_give_the_vertex_normals(scene):
    # The quad as one polygon: every corner's normal is the quad's.
    add(scene, polygon_corners=np.array([0, 1, 2, 3], np.int32), polygon_starts=np.array([0], np.int32))
    n = scene.mesh_info(0)["corner_normals"]
    p = np.asarray(QUAD_POSITIONS, np.float64).reshape(-1, 3)
    face = np.cross(p[1] - p[0], p[2] - p[0])
    np.testing.assert_allclose(n.reshape(-1, 3), np.tile(face / np.linalg.norm(face), (6, 1)), atol=1e-6)


@pytest.mark.parametrize("overrides, words", [
    (dict(polygon_corners=np.array([0, 1, 2, 3], np.int32)), "come together"),
    (dict(polygon_corners=np.array([0, 1, 2, 4], np.int32), polygon_starts=np.array([0], np.int32)),
     "polygon_corners"),
    (dict(polygon_corners=np.array([0, 1, 2, 3], np.int32), polygon_starts=np.array([2, 0], np.int32)),
     "polygon 0"),
    (dict(smooth_triangles=np.array([1, 0], np.int32)), "needs polygon_corners"),
    (dict(polygon_corners=np.array([0, 1, 2, 3], np.int32), polygon_starts=np.array([0], np.int32),
          smooth_triangles=np.array([1, 2], np.int32)), "smooth_triangles"),
])
def test_bad_polygons_are_rejected_by_name(scene, overrides, words):
    with pytest.raises(ValueError) as info:
        add(scene, **overrides)
    assert "Cube" in str(info.value) and words in str(info.value)
