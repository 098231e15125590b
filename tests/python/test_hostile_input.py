"""Input that once crashed or hung the process: each case raises ValueError naming the
field, or renders finite pixels. Cases that could kill the interpreter run in a forked
child, so a regression fails its own test instead of the whole suite."""
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

from conftest import IDENTITY, QUAD_POSITIONS, QUAD_TRIANGLES, quad_scene, translation
from test_textures import TEXELS, png_bytes, quadrant_means, render as render_textured, textured_quad


def in_child(fn, timeout=60.0):
    """Runs fn() in a forked child; returns its exit status (0: fn returned), or fails
    the test on a signal or a hang."""
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            fn()
            code = 0
        except BaseException as e:  # noqa: BLE001 - reported through the exit code
            print(f"child: {type(e).__name__}: {e}", flush=True)
        os._exit(code)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            assert not os.WIFSIGNALED(status), f"killed by {signal.Signals(os.WTERMSIG(status)).name}"
            return os.WEXITSTATUS(status)
        time.sleep(0.01)
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    pytest.fail(f"hung for more than {timeout} s")


def render(core, scene, samples=4, size=16, **settings):
    settings.setdefault("threads", 2)
    session = core.Session(scene, core.RenderSettings(samples=samples, **settings), core.FilmDesc(size, size))
    session.start()
    assert session.wait(60.0)
    return session


def assert_all_passes_finite(session):
    for name in session.pass_names():
        assert np.isfinite(session.read_pass(name)).all(), name


def scaled(sx, sy, sz, at=(0.0, 0.0, 0.0)):
    return ((sx, 0.0, 0.0, at[0]), (0.0, sy, 0.0, at[1]), (0.0, 0.0, sz, at[2]), (0.0, 0.0, 0.0, 1.0))


def shared_quad_scene(core, matrix):
    """The quad seen from above, twice: once as given by `matrix`, once moved far aside,
    so the mesh is instanced, never flattened."""
    scene = quad_scene(core)
    scene.add_instance("Elsewhere", 0, translation(50.0, 0.0, 0.0))
    scene.add_instance("Scaled", 0, matrix)
    return scene


@pytest.mark.parametrize("matrix", [
    scaled(1, 1, 0), scaled(1e-30, 1e-30, 1e-30), scaled(1, 0, 0),
    ((1.0, 1.0, 1.0, 0.0), (1.0, 1.0, 1.0, 0.0), (1.0, 1.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0)),  # rank 1
], ids=["flat-z", "1e-30", "rank-2-line", "rank-1"])
def test_zero_scaled_instance_renders(core, matrix):
    def case():
        assert_all_passes_finite(render(core, shared_quad_scene(core, matrix)))
    assert in_child(case) == 0


def test_plane_scaled_to_zero_along_its_normal_still_shows(core):
    # A quad in z = 0 scaled (1, 1, 0) is unchanged: it must render as the unscaled one,
    # shading normals and all.
    flat = render(core, shared_quad_scene(core, scaled(1, 1, 0))).read_pass("Combined")
    plain = render(core, shared_quad_scene(core, IDENTITY)).read_pass("Combined")
    np.testing.assert_allclose(flat, plain, rtol=1e-5, atol=1e-6)


CAMERA_EXTREMES = [  # (the field the message must name, the camera's values)
    ("half_width", dict(projection="ORTHO", half_width=1.8e18, half_height=1.0)),
    ("half_width", dict(half_width=1e39, half_height=1.0)),
    ("shift_x", dict(shift_x=1e39)),
    ("aperture_radius", dict(aperture_radius=1e19, focus_distance=5.0)),
    ("focus_distance", dict(aperture_radius=0.1, focus_distance=1e39)),
    ("aperture_rotation", dict(aperture_radius=0.1, focus_distance=5.0, aperture_blades=5, aperture_rotation=1e300)),
    ("aperture_ratio", dict(aperture_radius=0.1, focus_distance=5.0, aperture_ratio=1e-300)),
    ("focus_distance", dict(aperture_radius=0.1, focus_distance=1e-300)),  # renders: Embree saw a negative tnear
    ("focus_distance", dict(projection="ORTHO", half_width=1.0, aperture_radius=0.1, focus_distance=5e-324)),
]


@pytest.mark.parametrize("field, camera", CAMERA_EXTREMES, ids=lambda c: str(c))
def test_extreme_camera_is_rejected_naming_the_field(core, field, camera):
    def case():
        scene = quad_scene(core)
        args = dict(projection="PERSP", matrix=translation(0.0, 0.0, 5.0), half_width=0.15, half_height=0.1)
        args.update(camera)
        try:
            scene.set_camera(**args)
        except ValueError as e:
            assert str(e).startswith(f"camera: {field}"), str(e)
            return
        assert_all_passes_finite(render(core, scene))
    assert in_child(case) == 0


def test_camera_at_the_limit_still_renders(core):
    scene = quad_scene(core)
    scene.set_camera(projection="ORTHO", matrix=translation(0.0, 0.0, 5.0), half_width=1e9, half_height=1e9,
                     aperture_radius=0.1, focus_distance=5.0, aperture_blades=6, aperture_rotation=1e300 % 7)
    assert_all_passes_finite(render(core, scene))


@pytest.mark.parametrize("threads", [-1, 1025, 65537, 2**31, 2**63, 2**70])
def test_threads_out_of_range_named(core, threads):
    with pytest.raises(ValueError, match=r"threads .*\[0, 1024\]"):
        core.RenderSettings(threads=threads)


@pytest.mark.parametrize("field, value", [("samples", 0), ("samples", 2**32), ("samples", 2**64),
                                          ("seed", 2**64), ("max_bounces", 2**40), ("adaptive_min_samples", -1)])
def test_integers_out_of_range_named(core, field, value):
    with pytest.raises(ValueError, match=f"render settings: {field}"):
        core.RenderSettings(**{field: value})


@pytest.mark.parametrize("args", [dict(full_width=2**31 - 1, full_height=8), dict(full_width=8, full_height=2**40),
                                  dict(full_width=8, full_height=8, x0=4, width=2**31 - 1),
                                  dict(full_width=8, full_height=8, y0=2**31 - 1)])
def test_film_sizes_beyond_int_are_rejected(core, args):
    with pytest.raises(ValueError, match="film: "):
        core.FilmDesc(**args)


def test_time_limit_inf_says_finite(core):
    with pytest.raises(ValueError, match="finite"):
        core.RenderSettings(time_limit=math.inf)


def test_two_threads_wait_at_once(core):
    def case():
        session = core.Session(quad_scene(core), core.RenderSettings(samples=64, threads=1), core.FilmDesc(32, 32))
        session.start()
        results = []
        waiters = [threading.Thread(target=lambda: results.append(session.wait(30.0))) for _ in range(2)]
        for w in waiters:
            w.start()
        for w in waiters:
            w.join()
        assert results == [True, True]
    assert in_child(case, timeout=40.0) == 0


def test_wait_accepts_huge_and_infinite_timeouts(core, quad):
    session = render(core, quad)
    assert session.wait(1e10) is True
    assert session.wait(math.inf) is True
    with pytest.raises(ValueError, match="timeout"):
        session.wait(math.nan)


def test_non_affine_matrix_is_rejected(core):
    scene = quad_scene(core)
    projective = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.5, 1.0))
    with pytest.raises(ValueError, match="object 'Skewed': matrix: not an affine"):
        scene.add_instance("Skewed", 0, projective)
    with pytest.raises(ValueError, match="light 'Lamp2': matrix: not an affine"):
        scene.add_light("Lamp2", "POINT", projective, (10.0, 10.0, 10.0))


@pytest.mark.parametrize("view", ["reversed", "every-other", "2d-transposed"])
def test_packed_bytes_from_strided_views(core, view):
    data = png_bytes(TEXELS)
    raw = np.frombuffer(data, dtype=np.uint8)
    if view == "reversed":
        buffer = raw[::-1]
    elif view == "every-other":
        buffer = np.repeat(raw, 2)[::2]  # the same bytes, through a stride of 2
    else:
        buffer = np.pad(raw, (0, -len(raw) % 4)).reshape(4, -1).T.copy().T  # Fortran-ordered
    def case():
        scene = textured_quad(core, dict(path="packed.png", data=buffer, colorspace="Non-Color",
                                         interpolation="Closest"))
        session = render_textured(core, scene)
        if view == "reversed":  # not a PNG any more: pink, with a warning naming the image
            assert any("'Checker'" in w for w in session.warnings())
        else:
            assert session.warnings() == []
            np.testing.assert_allclose(quadrant_means(session.read_pass("Combined"))[(0, 0)], [1, 0, 0], atol=0.02)
    assert in_child(case) == 0


def test_packed_image_without_extension_is_decoded(core):
    scene = textured_quad(core, dict(path="", data=png_bytes(TEXELS), colorspace="Non-Color",
                                     interpolation="Closest"))
    session = render_textured(core, scene)
    assert session.warnings() == []
    np.testing.assert_allclose(quadrant_means(session.read_pass("Combined"))[(0, 0)], [1, 0, 0], atol=0.02)


def test_hdr_header_claiming_a_huge_image_renders_pink(core):
    header = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2000000000 +X 2000000000\n" + bytes(64)
    scene = textured_quad(core, dict(path="huge.hdr", data=header))
    session = render_textured(core, scene)
    assert any("'Checker'" in w and "pink" in w for w in session.warnings()), session.warnings()
    np.testing.assert_allclose(session.read_pass("Combined")[..., :3].reshape(-1, 3).mean(axis=0), [1, 0, 1],
                               atol=0.02)


@pytest.mark.parametrize("where", ["emission", "background", "base_color", "lamp"])
def test_colours_near_float_max_never_give_non_finite_passes(core, where):
    big = (3e38, 3e38, 3e38)
    def case():
        scene = core.SceneDesc()
        try:
            kwargs = {"emission": big} if where == "emission" else {"base_color": big} if where == "base_color" else {}
            mat = scene.add_material("Hot", **kwargs)
            mesh = scene.add_mesh("quad", QUAD_POSITIONS, QUAD_TRIANGLES)
            scene.add_instance("Quad", mesh, IDENTITY, [mat])
            scene.add_light("Lamp", "POINT", translation(0.3, 0.0, 2.0), big if where == "lamp" else (100.0,) * 3)
            scene.set_world(background=big if where == "background" else (0.1, 0.1, 0.1))
        except ValueError as e:
            assert "not finite" not in str(e) and "above" in str(e), str(e)
            return
        scene.set_camera(matrix=translation(0.0, 0.0, 5.0), half_width=0.3, half_height=0.3)
        passes = [(n, "PATH", e) for n, e, _ in core.default_path_passes()] + \
                 [(k, k, "") for k in ("DiffDir", "DiffInd", "DiffCol", "Denoising Albedo")]
        session = core.Session(scene, core.RenderSettings(samples=4, threads=2, passes=passes), core.FilmDesc(8, 8))
        session.start()
        assert session.wait(60.0)
        assert_all_passes_finite(session)
    assert in_child(case) == 0


def test_scene_integers_out_of_range_named(core):
    scene = quad_scene(core)
    with pytest.raises(ValueError, match="object 'Big': pass_index: must be an integer in"):
        scene.add_instance("Big", 0, IDENTITY, pass_index=2**40)
    with pytest.raises(ValueError, match="object 'Far': mesh index beyond 64 bits out of range"):
        scene.add_instance("Far", 2**70, IDENTITY)
    with pytest.raises(ValueError, match="material 'Big': pass_index: must be an integer in"):
        scene.add_material("Big", pass_index=-1)
    with pytest.raises(ValueError, match="material 'Far': .*'color': texture index beyond 64 bits"):
        scene.add_material("Far", closures=[{"type": "DIFFUSE", "textures": {"color": 2**70}}])
    with pytest.raises(ValueError, match="image 'Tiles': UDIM tile .* is not a tile number"):
        scene.add_texture("Tiles", udim_tiles=[(2**70, 0)])
    with pytest.raises(TypeError, match="image 'Tiles': udim_tiles must be a list of"):
        scene.add_texture("Tiles", udim_tiles=[("1001", 0)])
