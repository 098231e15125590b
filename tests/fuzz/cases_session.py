"""Render settings (threads, samples, seeds, bounces, filter, time limit, adaptive
sampling, enum strings), the film (sizes and regions at and beyond 32-bit limits) and
the session's life cycle (wait, cancel, delete, read_pass, in orders and from threads
the add-on does not use but a script may)."""
import math
import threading
import time

import numpy as np

from fuzz_support import FILM_SIZE, Violation, case, check_finite, finish, quad_scene, render, settings

# ---- render settings ----------------------------------------------------------------------


def render_settings(core, **overrides):
    render(core, quad_scene(core), settings(core, **overrides))


def integer_setting_variants():
    threads = {"0": 0, "2": 2, "minus_1": -1, "1025": 1025, "65536": 65536, "65537": 65537,
               "int32_max": 2**31 - 1, "2_31": 2**31, "2_63": 2**63, "int64_min": -2**63}
    for label, value in threads.items():
        yield f"threads/{label}", dict(threads=value)
    for label, value in {"0": 0, "minus_1": -1, "2_32": 2**32, "2_63": 2**63, "2_64": 2**64}.items():
        yield f"samples/{label}", dict(samples=value)
    yield "samples/uint32_max_time_limit", dict(samples=2**32 - 1, time_limit=0.2)
    for label, value in {"minus_1": -1, "2_32": 2**32, "2_63": 2**63, "2_64": 2**64, "int64_min": -2**63}.items():
        yield f"seed/{label}", dict(seed=value)
    for field in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces"):
        for label, value in {"minus_1": -1, "1024": 1024, "1025": 1025, "2_31": 2**31}.items():
            yield f"{field}/{label}", dict(**{field: value})
    for label, value in {"2_32": 2**32, "minus_1": -1, "2_63": 2**63}.items():
        yield f"adaptive_min_samples/{label}", dict(adaptive_min_samples=value, use_adaptive_sampling=True)


def float_setting_variants():
    for label, value in {"nan": math.nan, "inf": math.inf, "1e-30": 1e-30, "denormal": 5e-324, "1000": 1000.0,
                         "1001": 1001.0, "0": 0.0}.items():
        yield f"filter_width/{label}", dict(filter_width=value)
    for label, value in {"inf": math.inf, "nan": math.nan, "minus_1": -1.0, "1e300": 1e300, "1e10": 1e10,
                         "denormal": 5e-324}.items():
        yield f"time_limit/{label}", dict(time_limit=value)
    yield "time_limit/1e-300_many_samples", dict(time_limit=1e-300, samples=1_000_000)
    for label, value in {"nan": math.nan, "1e-30": 1e-30, "1": 1.0, "2": 2.0, "0": 0.0}.items():
        yield f"adaptive_threshold/{label}", dict(adaptive_threshold=value, use_adaptive_sampling=True, samples=16)


def string_setting_variants():
    for field in ("filter", "sampler", "shading_normals", "light_sampling", "normal_map_mode"):
        for label, value in {"empty": "", "unknown": "NOPE", "surrogate": "\udcff"}.items():
            yield f"{field}/{label}", dict(**{field: value})
    for field in ("general_kernel", "film_transparent", "use_adaptive_sampling", "flatten_meshes"):
        yield f"{field}/int_1", dict(**{field: 1})
    yield "general_kernel/with_every_feature", dict(general_kernel=True, watertight_intersection=True,
                                                    flatten_meshes=False, sampler="INDEPENDENT")


def positional_settings(core):
    core.RenderSettings(16)


def settings_cases():
    for label, kwargs in [*integer_setting_variants(), *float_setting_variants(), *string_setting_variants()]:
        wrong_type = label.endswith("/int_1")
        yield case(f"settings/{label}", render_settings, wrong_type=wrong_type, **kwargs)
    yield case("settings/positional", positional_settings, wrong_type=True)


# ---- film ----------------------------------------------------------------------------------


def render_film(core, size, region):
    render(core, quad_scene(core), settings(core, samples=1), core.FilmDesc(*size, **region))


def film_variants():
    """(full size, region keywords, needs tens of GB) of FilmDesc."""
    yield "full_65536_square", (65536, 65536), {}, True
    yield "strip_65536x1", (65536, 1), {}, False
    yield "strip_1x65536", (1, 65536), {}, False
    yield "one_pixel", (1, 1), {}, False
    yield "width_65537", (65537, 1), {}, False
    yield "zero", (0, 0), {}, False
    yield "negative", (-1, 8), {}, False
    yield "width_2_31", (2**31, 8), {}, False
    yield "width_int32_max", (2**31 - 1, 8), {}, False
    yield "region_corner_pixel", (8, 8), dict(x0=7, y0=7), False
    yield "region_width_negative", (8, 8), dict(width=-1), False
    yield "region_x0_negative", (8, 8), dict(x0=-1), False
    yield "region_x0_int32_max", (8, 8), dict(x0=2**31 - 1), False
    yield "region_overflows_int32", (65536, 65536), dict(x0=65535, y0=65535, width=2**31 - 1, height=2**31 - 1), True
    yield "region_width_overflows_int32", (65536, 8), dict(x0=1, width=2**31 - 1), True
    yield "region_height_int32_max", (8, 8), dict(y0=1, height=2**31 - 1), True
    yield "region_2_31", (8, 8), dict(width=2**31), False
    yield "region_none_explicit", (8, 8), dict(width=None, height=None), False
    yield "region_float", (8, 8), dict(width=2.5), False


def film_cases():
    for label, size, region, big in film_variants():
        yield case(f"film/{label}", render_film, size=size, region=region, big_memory=big,
                   wrong_type=label == "region_float")


# ---- session life cycle --------------------------------------------------------------------


def new_session(core, samples=2, threads=1, passes=None):
    return core.Session(quad_scene(core), settings(core, samples=samples, threads=threads, passes=passes),
                        core.FilmDesc(FILM_SIZE, FILM_SIZE))


def long_session(core, threads=1):
    """A session that renders for minutes unless cancelled."""
    return new_session(core, samples=2**31, threads=threads)


def wait_before_start(core):
    new_session(core).wait(0.0)


def start_twice(core):
    session = new_session(core)
    session.start()
    session.start()
    finish(session)
    check_finite(session)


def cancel_before_start(core):
    session = new_session(core)
    session.cancel()
    session.start()
    finish(session)
    check_finite(session)


def cancel_twice_while_rendering(core):
    session = long_session(core)
    session.start()
    time.sleep(0.05)
    session.cancel()
    session.cancel()
    expect_within(session, 3.0, "cancel did not stop the render within 3 s")
    check_finite(session)


def cancel_after_finish(core):
    session = new_session(core)
    session.start()
    finish(session)
    session.cancel()
    session.cancel()
    check_finite(session)


def expect_within(session, seconds, message):
    """Waits in steps up to `seconds`; a Violation if the render has not ended by then."""
    deadline = time.monotonic() + seconds
    while not session.wait(0.1):
        if time.monotonic() > deadline:
            raise Violation(message)


def wait_long_timeout(core, timeout):
    """wait(timeout) with a timeout far beyond the render must return True once it ends
    (the render lasts long enough for wait() to be called while it runs)."""
    session = new_session(core, samples=500)
    session.start()
    started = time.monotonic()
    if not session.wait(timeout):
        raise Violation(f"wait({timeout!r}) returned False after {time.monotonic() - started:.3f} s, "
                        "before the render finished")
    check_finite(session)


def wait_odd_timeout(core, timeout):
    session = new_session(core)
    session.start()
    session.wait(timeout)
    finish(session)


def waiters(session, count, timeout, results):
    """Threads calling session.wait(timeout); each appends what it returned or raised."""
    def wait():
        try:
            results.append(session.wait(timeout))
        except Exception as error:  # noqa: BLE001 - reported by the caller
            results.append(f"{type(error).__name__}: {error}")

    threads = [threading.Thread(target=wait, daemon=True) for _ in range(count)]
    for thread in threads:
        thread.start()
    return threads


def join_all(threads, seconds, message):
    deadline = time.monotonic() + seconds
    for thread in threads:
        thread.join(max(0.0, deadline - time.monotonic()))
        if thread.is_alive():
            raise Violation(message)


def concurrent_waits_until_done(core, count, rounds=20):
    """Python threads already waiting when a short render ends all return True; in
    several rounds, since what goes wrong depends on which waiter wakes first."""
    for round_number in range(rounds):
        session = new_session(core, samples=200)
        session.start()
        results = []
        join_all(waiters(session, count, 30.0, results), 3.0,
                 f"round {round_number}: {count} threads in wait(30) on a short render: not all returned within 3 s")
        if results != [True] * count:
            raise Violation(f"round {round_number}: wait(30) from {count} threads returned {results}")
        check_finite(session)


def concurrent_waits_time_out(core, count):
    """Python threads waiting briefly on a long render all return False on time."""
    session = long_session(core)
    session.start()
    results = []
    join_all(waiters(session, count, 0.2, results), 3.0,
             f"{count} threads in wait(0.2) on a long render: not all returned within 3 s")
    session.cancel()
    expect_within(session, 3.0, "cancel did not stop the render within 3 s")
    if results != [False] * count:
        raise Violation(f"wait(0.2) on an unfinished render returned {results}")


def busy_threads_while_rendering(core):
    """Threads polling progress and reading passes while the render runs, then a cancel.
    (Several threads in wait() are the wait_from_* cases.)"""
    session = new_session(core, samples=2000, threads=2, passes=[("DiffCol", "DiffCol", "")])
    session.start()
    stop = time.monotonic() + 0.5
    non_finite = []

    def poll():
        while time.monotonic() < stop:
            session.progress()
            if not np.isfinite(session.read_pass("DiffCol")).all():
                non_finite.append(True)
            time.sleep(0.001)

    threads = [threading.Thread(target=poll, daemon=True) for _ in range(4)]
    for thread in threads:
        thread.start()
    join_all(threads, 3.0, "threads polling a rendering session did not finish within 3 s")
    if non_finite:
        raise Violation("a pass read during the render is not finite")
    session.cancel()
    expect_within(session, 3.0, "cancel did not stop the render within 3 s")
    check_finite(session)


def delete_while_rendering(core, delay):
    session = long_session(core, threads=2)
    session.start()
    time.sleep(delay)
    del session


def delete_unstarted(core):
    session = new_session(core)
    del session


def create_and_delete_many(core):
    for _ in range(50):
        session = new_session(core, samples=1)
        session.start()
        del session


def concurrent_sessions(core):
    sessions = [new_session(core, samples=4) for _ in range(4)]
    for session in sessions:
        session.start()
    for session in sessions:
        finish(session)
        check_finite(session)


def read_pass_named(core, name, when):
    """read_pass (or pass_channels) of `name` before start or while rendering."""
    session = new_session(core)
    if when == "rendering":
        session.start()
    if when == "channels":
        session.pass_channels(name)
    else:
        pixels = session.read_pass(name)
        if not np.isfinite(pixels).all():
            raise Violation(f"read_pass({name!r}) {when} is not finite")


def write_render_pass(core, pointer):
    session = new_session(core)
    session.start()
    finish(session)
    if session.write_render_pass("Combined", pointer, FILM_SIZE, FILM_SIZE, 4):
        raise Violation(f"write_render_pass wrote to pointer {pointer}")


def write_render_pass_wrong_header(core):
    """A zeroed struct of the right size: the header check must refuse it."""
    fake = np.zeros(core.RENDER_PASS_STRUCT_SIZE, np.uint8)
    write_render_pass(core, fake.ctypes.data)


def mutate_scene_after_session(core):
    scene = quad_scene(core)
    session = core.Session(scene, settings(core), core.FilmDesc(FILM_SIZE, FILM_SIZE))
    scene.add_mesh("late", np.zeros((3, 3), np.float32), np.array([[0, 1, 2]], np.int32))
    scene.set_camera(half_width=1e30, half_height=1e30)
    session.start()
    finish(session)
    check_finite(session)


def empty_scene(core, with_world):
    scene = core.SceneDesc()
    if with_world:
        scene.set_world(background=(0.5, 0.5, 0.5))
    render(core, scene)


def life_cycle_cases():
    yield case("session/wait_before_start", wait_before_start)
    yield case("session/start_twice", start_twice)
    yield case("session/cancel_before_start", cancel_before_start)
    yield case("session/cancel_twice_while_rendering", cancel_twice_while_rendering)
    yield case("session/cancel_after_finish", cancel_after_finish)
    for label, timeout in {"1e10": 1e10, "1e15": 1e15, "1e300": 1e300, "inf": math.inf}.items():
        yield case(f"session/wait_timeout_{label}", wait_long_timeout, timeout=timeout)
    for label, timeout in {"nan": math.nan, "minus_1": -1.0, "minus_0": -0.0, "denormal": 5e-324,
                           "str": "1", "none": None}.items():
        yield case(f"session/wait_timeout_{label}", wait_odd_timeout, timeout=timeout,
                   wrong_type=label in ("str", "none"))
    for count in (2, 8):
        yield case(f"session/wait_from_{count}_threads_until_done", concurrent_waits_until_done, count=count)
        yield case(f"session/wait_from_{count}_threads_timing_out", concurrent_waits_time_out, count=count)
    yield case("session/busy_threads_while_rendering", busy_threads_while_rendering)
    for label, delay in {"at_once": 0.0, "after_50ms": 0.05}.items():
        yield case(f"session/delete_while_rendering_{label}", delete_while_rendering, delay=delay)
    yield case("session/delete_unstarted", delete_unstarted)
    yield case("session/create_and_delete_50", create_and_delete_many)
    yield case("session/four_concurrent_sessions", concurrent_sessions)
    yield case("session/scene_mutated_after_construction", mutate_scene_after_session)
    yield case("session/empty_scene", empty_scene, with_world=False)
    yield case("session/empty_scene_with_world", empty_scene, with_world=True)


def access_cases():
    for label, name in {"unknown": "NoSuchPass", "empty": "", "surrogate": "\udcff", "internal": "__DiffCol"}.items():
        for when in ("before_start", "rendering", "channels"):
            yield case(f"session/read_pass/{label}/{when}", read_pass_named, name=name, when=when)
    yield case("session/read_pass/combined/before_start", read_pass_named, name="Combined", when="before_start")
    yield case("session/write_render_pass/null", write_render_pass, pointer=0)
    yield case("session/write_render_pass/negative", write_render_pass, pointer=-1)
    yield case("session/write_render_pass/zeroed_struct", write_render_pass_wrong_header)
    for label, arguments in {"scene_none": (None, "settings", "film"), "settings_str": ("scene", "x", "film"),
                             "film_tuple": ("scene", "settings", (8, 8))}.items():
        yield case(f"session/construct/{label}", construct_with, arguments=arguments, wrong_type=True)


def construct_with(core, arguments):
    """Session() with some arguments replaced by values of the wrong type."""
    real = {"scene": quad_scene(core), "settings": settings(core), "film": core.FilmDesc(FILM_SIZE, FILM_SIZE)}
    core.Session(*(real.get(a, a) if isinstance(a, str) else a for a in arguments))


def cases():
    yield from settings_cases()
    yield from film_cases()
    yield from life_cycle_cases()
    yield from access_cases()
