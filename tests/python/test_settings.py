"""RenderSettings and FilmDesc: defaults as Cycles names them, keyword construction,
and validation of every field."""
import math

import pytest


def test_render_settings_defaults(core):
    s = core.RenderSettings()
    assert (s.samples, s.seed, s.max_bounces, s.diffuse_bounces, s.glossy_bounces,
            s.transmission_bounces) == (64, 0, 12, 4, 4, 12)
    assert s.filter == "BLACKMAN_HARRIS" and s.filter_width == pytest.approx(1.5)
    assert (s.threads, s.time_limit, s.film_transparent) == (0, 0.0, False)
    assert s.light_sampling == "TREE"


def test_render_settings_keywords(core):
    s = core.RenderSettings(samples=7, seed=3, max_bounces=5, diffuse_bounces=1, glossy_bounces=2,
                            transmission_bounces=3, filter="GAUSSIAN", filter_width=2.0, threads=2,
                            time_limit=1.5, film_transparent=True)
    assert (s.samples, s.seed, s.max_bounces, s.diffuse_bounces, s.glossy_bounces,
            s.transmission_bounces, s.filter, s.filter_width, s.threads, s.time_limit,
            s.film_transparent) == (7, 3, 5, 1, 2, 3, "GAUSSIAN", 2.0, 2, 1.5, True)
    assert core.RenderSettings(filter="BOX").filter == "BOX"
    assert core.RenderSettings(light_sampling="POWER").light_sampling == "POWER"


def test_render_settings_are_read_only(core):
    s = core.RenderSettings()
    with pytest.raises(AttributeError):
        s.samples = 0


@pytest.mark.parametrize("kwargs,message", [
    (dict(samples=0), r"samples: must be an integer in \[1, 4294967295\], got 0"),
    (dict(samples=-5), "samples: must be an integer in"),
    (dict(max_bounces=-1), r"max_bounces: must be an integer in \[0, 1024\]"),
    (dict(diffuse_bounces=5000), "diffuse_bounces: must be an integer in"),
    (dict(filter="MITCHELL"), r"filter: unknown value 'MITCHELL' \(expected one of 'BLACKMAN_HARRIS', 'GAUSSIAN', 'BOX'\)"),
    (dict(filter_width=0.0), "filter_width must be in"),
    (dict(filter_width=math.nan), "filter_width must be in"),
    (dict(threads=-1), r"threads \(0: all cores\): must be an integer in \[0, 1024\]"),
    (dict(time_limit=-1.0), "time_limit must be a finite number of seconds >= 0"),
    (dict(time_limit=math.inf), "time_limit must be a finite number"),
    (dict(light_sampling="UNIFORM"), r"light_sampling: unknown value 'UNIFORM' \(expected one of 'TREE', 'POWER'\)"),
])
def test_render_settings_validation(core, kwargs, message):
    with pytest.raises(ValueError, match=message):
        core.RenderSettings(**kwargs)


def test_render_settings_positional_arguments_rejected(core):
    with pytest.raises(TypeError):
        core.RenderSettings(16)


def test_film_defaults_to_full_frame(core):
    f = core.FilmDesc(64, 48)
    assert (f.full_width, f.full_height, f.x0, f.y0, f.width, f.height) == (64, 48, 0, 0, 64, 48)
    g = core.FilmDesc(64, 48, x0=10, y0=8)
    assert (g.width, g.height) == (54, 40)
    h = core.FilmDesc(full_width=64, full_height=48, x0=10, y0=8, width=20, height=30)
    assert (h.x0, h.y0, h.width, h.height) == (10, 8, 20, 30)


@pytest.mark.parametrize("args,kwargs,message", [
    ((0, 10), {}, r"film: full_width: must be an integer in \[1, 65536\]"),
    ((10, -1), {}, "film: full_height: must be an integer in"),
    ((10, 10), dict(x0=-1), r"film: x0: must be an integer in \[0, 9\]"),
    ((10, 10), dict(y0=10), r"film: y0: must be an integer in \[0, 9\], got 10"),
    ((10, 10), dict(width=0), r"film: width: must be an integer in \[1, 10\]"),
    ((10, 10), dict(x0=5, width=6), r"film: width: must be an integer in \[1, 5\], got 6"),
    ((10, 10), dict(y0=2, height=9), r"film: height: must be an integer in \[1, 8\]"),
])
def test_film_validation(core, args, kwargs, message):
    with pytest.raises(ValueError, match=message):
        core.FilmDesc(*args, **kwargs)
