"""Session: a minimal valid scene renders to finite pixels of the right shape; the
core's own validation errors arrive as ValueError naming the object; progress,
cancel and wait behave."""
import math
import threading
import time

import numpy as np
import pytest

from conftest import IDENTITY, QUAD_POSITIONS, QUAD_TRIANGLES, quad_scene, translation


def render(core, scene, samples=4, width=24, height=16, **film):
    settings = core.RenderSettings(samples=samples, threads=2)
    session = core.Session(scene, settings, core.FilmDesc(width, height, **film))
    session.start()
    assert session.wait(60.0), "a tiny render did not finish within 60 s"
    return session


def test_minimal_scene_renders(core, quad):
    session = render(core, quad)
    assert session.pass_names()[0] == "Combined"
    assert session.pass_channels("Combined") == 4
    pixels = session.read_pass("Combined")
    assert pixels.shape == (16, 24, 4) and pixels.dtype == np.float32
    assert np.isfinite(pixels).all()
    # The lit quad fills the view: every pixel receives light, alpha is 1.
    assert (pixels[..., :3] > 0).all()
    np.testing.assert_allclose(pixels[..., 3], 1.0)
    progress = session.progress()
    assert progress.finished and not progress.cancelled
    assert progress.samples_done == progress.samples_total == 4
    assert progress.rays_traced > 0 and progress.memory_bytes > 0
    assert 0 < progress.bvh_memory_bytes < progress.memory_bytes
    # The peak adds the scene description (its mesh arrays) held while building.
    mesh_bytes = np.asarray(QUAD_POSITIONS, np.float32).nbytes + np.asarray(QUAD_TRIANGLES, np.uint32).nbytes
    assert progress.peak_memory_bytes >= progress.memory_bytes + mesh_bytes
    d = progress.as_dict()
    assert d["samples_done"] == 4 and d["finished"] is True and "relmse_estimate" in d


def test_brightness_follows_light_power(core):
    dim = render(core, quad_scene(core, light_power=100.0), samples=8).read_pass("Combined")
    bright = render(core, quad_scene(core, light_power=400.0), samples=8).read_pass("Combined")
    # Direct light only (no other geometry): radiance is linear in the lamp's power.
    ratio = bright[..., :3].mean() / dim[..., :3].mean()
    assert ratio == pytest.approx(4.0, rel=0.05)


def test_render_region(core, quad):
    session = render(core, quad, width=32, height=32, x0=8, y0=4, )
    assert session.read_pass("Combined").shape == (28, 24, 4)
    film = session.film
    assert (film.full_width, film.x0, film.y0, film.width, film.height) == (32, 8, 4, 24, 28)


def test_empty_world_renders_background(core):
    scene = core.SceneDesc()
    scene.set_camera(projection="PERSP", matrix=IDENTITY, half_width=0.5, half_height=0.5)
    scene.set_world(background=(0.25, 0.5, 1.0))
    pixels = render(core, scene).read_pass("Combined")
    np.testing.assert_allclose(pixels[..., :3].reshape(-1, 3), [[0.25, 0.5, 1.0]] * pixels[..., 0].size,
                               rtol=1e-5)


def test_core_errors_are_value_errors(core, quad):
    """strata::Error thrown by the core (not the bindings) arrives as ValueError."""
    scene = quad_scene(core)
    # The bindings accept any finite affine matrix; the core rejects a degenerate camera.
    zero = ((0.0,) * 4,) * 3 + ((0.0, 0.0, 0.0, 1.0),)
    scene.set_camera(projection="PERSP", matrix=zero, half_width=0.5, half_height=0.5)
    with pytest.raises(ValueError, match="camera: its matrix is degenerate"):
        core.Session(scene, core.RenderSettings(samples=1), core.FilmDesc(8, 8))
    session = core.Session(quad, core.RenderSettings(samples=1), core.FilmDesc(8, 8))
    with pytest.raises(ValueError, match=r"wait\(\) before start\(\)"):
        session.wait(0.0)


def test_mesh_defects_are_counted_and_the_rest_renders(core):
    """A NaN vertex and a zero-area triangle are dropped, not fatal; the session says
    which mesh and how many (the add-on names the objects)."""
    scene = quad_scene(core)
    positions = np.array([[0, 0, 0.1], [1, 0, 0.1], [0, 1, 0.1], [np.nan, 0, 0]], np.float32)
    bad = scene.add_mesh("bad", positions, np.array([[0, 1, 3], [0, 1, 1], [0, 1, 2]], np.int32))
    scene.add_instance("Bad", bad, IDENTITY, [])
    session = render(core, scene)
    assert np.isfinite(session.read_pass("Combined")).all()
    assert session.mesh_defects() == [dict(mesh=bad, triangles=3, non_finite_triangles=1,
                                           degenerate_triangles=1, bad_normals=0)]
    assert render(core, quad_scene(core)).mesh_defects() == []


def test_unknown_pass(core, quad):
    session = render(core, quad)
    with pytest.raises(ValueError):
        session.read_pass("NoSuchPass")
    with pytest.raises(ValueError):
        session.pass_channels("NoSuchPass")


def test_wait_validation(core, quad):
    session = core.Session(quad, core.RenderSettings(samples=1), core.FilmDesc(8, 8))
    session.start()
    for bad in (-1.0, math.nan):
        with pytest.raises(ValueError, match="timeout"):
            session.wait(bad)
    assert session.wait(30.0)


def test_cancel_keeps_partial_image(core, quad):
    settings = core.RenderSettings(samples=1 << 20, threads=2)
    session = core.Session(quad, settings, core.FilmDesc(64, 64))
    session.start()
    time.sleep(0.3)
    session.cancel()
    t0 = time.monotonic()
    assert session.wait(10.0), "cancel did not stop the render"
    assert time.monotonic() - t0 < 5.0
    progress = session.progress()
    assert progress.finished and progress.cancelled
    assert 0 < progress.samples_done < progress.samples_total
    pixels = session.read_pass("Combined")
    assert np.isfinite(pixels).all() and pixels[..., :3].mean() > 0


def test_wait_releases_the_gil(core, quad):
    """While wait() blocks, another Python thread keeps running."""
    settings = core.RenderSettings(samples=1 << 20, threads=1)
    session = core.Session(quad, settings, core.FilmDesc(64, 64))
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    thread = threading.Thread(target=tick)
    session.start()
    thread.start()
    session.wait(0.5)
    stop.set()
    thread.join()
    session.cancel()
    session.wait(10.0)
    assert len(ticks) > 50


def test_session_outlives_scene_description(core):
    scene = quad_scene(core)
    session = core.Session(scene, core.RenderSettings(samples=2), core.FilmDesc(8, 8))
    del scene
    session.start()
    assert session.wait(30.0)
    assert np.isfinite(session.read_pass("Combined")).all()


def test_deterministic_across_thread_counts(core, quad):
    def run(threads):
        s = core.Session(quad, core.RenderSettings(samples=8, seed=5, threads=threads),
                         core.FilmDesc(20, 12))
        s.start()
        assert s.wait(60.0)
        return s.read_pass("Combined")
    np.testing.assert_array_equal(run(1), run(2))


def test_destroying_a_running_session(core, quad):
    session = core.Session(quad, core.RenderSettings(samples=1 << 20), core.FilmDesc(32, 32))
    session.start()
    time.sleep(0.1)
    del session  # cancels and joins; must neither hang nor crash


def test_settings_argument_types(core, quad):
    with pytest.raises(TypeError):
        core.Session(quad, "settings", core.FilmDesc(8, 8))
    with pytest.raises(TypeError):
        core.Session(None, core.RenderSettings(), core.FilmDesc(8, 8))
