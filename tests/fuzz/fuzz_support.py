"""What every fuzz case shares: the Case record, a small valid scene that a case breaks
one part of, and a render that reads every pass back and insists on finite pixels.

A case is a function of the loaded extension module. It passes when it returns (every
render it made was finite and every promise it checks held) or when the bindings
refuse its input with a Python exception carrying a message."""
import dataclasses
import functools
import math
import zlib
from typing import Callable

import numpy as np

SEED = 31  # the number; change it to explore other random cases
FILM_SIZE = 8
SAMPLES = 2

# A unit quad in the XY plane facing +Z, two triangles.
QUAD_POSITIONS = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
QUAD_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)
IDENTITY = tuple(tuple(float(i == j) for j in range(4)) for i in range(4))


@dataclasses.dataclass(frozen=True)
class Case:
    name: str
    run: Callable
    # The input is of a wrong Python type (a str for a matrix): pybind11's generic
    # "incompatible function arguments" names the expected signature, which is enough.
    wrong_type: bool = False
    # Asks the engine for tens of GB; the sanitizers' allocator cannot refuse that
    # politely, so such cases run only in the plain build.
    big_memory: bool = False


class Violation(Exception):
    """A broken promise that is neither a crash nor a hang, e.g. wait() ignoring its timeout."""


class NonFinitePass(Violation):
    pass


class Lazy:
    """An input built in the child that runs the case: large inputs stay out of the
    parent, whose memory every fork copies."""

    def __init__(self, build):
        self.build = build


def run_with(function, kwargs, core):
    return function(core, **{key: v.build() if isinstance(v, Lazy) else v for key, v in kwargs.items()})


def case(name, function, /, *, wrong_type=False, big_memory=False, **kwargs):
    """A Case running function(core, **kwargs), Lazy arguments built first."""
    return Case(name, functools.partial(run_with, function, kwargs), wrong_type=wrong_type, big_memory=big_memory)


def rng_for(name):
    """The random generator of one case: depends on the seed and the case's name only, so
    a case draws the same input whatever runs before it."""
    return np.random.default_rng([SEED, zlib.crc32(name.encode())])


def translation(x, y, z):
    return ((1.0, 0.0, 0.0, x), (0.0, 1.0, 0.0, y), (0.0, 0.0, 1.0, z), (0.0, 0.0, 0.0, 1.0))


def scaling(x, y, z):
    return ((x, 0.0, 0.0, 0.0), (0.0, y, 0.0, 0.0), (0.0, 0.0, z, 0.0), (0.0, 0.0, 0.0, 1.0))


def with_row(matrix, row, values):
    rows = [list(r) for r in matrix]
    rows[row] = list(values)
    return tuple(tuple(r) for r in rows)


def cube_mesh():
    """A cube of side 2 around the origin, twelve triangles: collapses under any singular
    transform, unlike the flat quad."""
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], np.float32)
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    triangles = [t for a, b, c, d in faces for t in ((a, b, c), (a, c, d))]
    return corners, np.array(triangles, np.int32)


def quad_scene(core, light=True, camera=True, quad=True):
    """A diffuse quad at z = 0 under a point lamp at z = 2, seen from z = 5 and filling
    the view, in a dim grey world. Cases add or replace one part of it."""
    scene = core.SceneDesc()
    white = scene.add_material("white", base_color=(0.8, 0.8, 0.8))
    if quad:
        mesh = scene.add_mesh("quad", QUAD_POSITIONS, QUAD_TRIANGLES)
        scene.add_instance("Quad", mesh, IDENTITY, [white])
    if light:
        scene.add_light("Lamp", "POINT", translation(0.3, 0.0, 2.0), (200.0,) * 3, radius=0.1)
    if camera:
        scene.set_camera(projection="PERSP", matrix=translation(0.0, 0.0, 5.0), half_width=0.15,
                         half_height=0.15, clip_start=0.1, clip_end=100.0)
    scene.set_world(background=(0.1, 0.1, 0.1))
    return scene


@functools.cache
def every_pass(core):
    """Every Cycles pass and the default path-class passes: the kernel with all its
    accumulators, where a NaN in one light component shows."""
    cycles = [(name, name, "") for name, _ in core.cycles_pass_names()]
    paths = [(name, "PATH", expression) for name, expression, _ in core.default_path_passes()]
    return cycles + paths


def settings(core, all_passes=False, **overrides):
    """Tiny, single-threaded render settings, optionally with every pass."""
    kwargs = dict(samples=SAMPLES, threads=1)
    if all_passes:
        kwargs["passes"] = every_pass(core)
    kwargs.update(overrides)
    return core.RenderSettings(**kwargs)


def check_finite(session):
    """Reads every pass back; raises NonFinitePass naming the first non-finite one."""
    for name in session.pass_names():
        pixels = session.read_pass(name)
        bad = ~np.isfinite(pixels)
        if bad.any():
            nan = int(np.isnan(pixels).sum())
            raise NonFinitePass(f"pass '{name}' has {int(bad.sum())} non-finite values "
                                f"({nan} NaN, {int(bad.sum()) - nan} Inf) of {pixels.size}")


def finish(session):
    """Waits in short steps until the render ends; a hang is ended by the runner's timeout."""
    while not session.wait(1.0):
        pass


def render(core, scene, render_settings=None, film=None):
    """Renders the scene tiny and checks every pass; returns the session."""
    render_settings = render_settings or settings(core)
    film = film or core.FilmDesc(FILM_SIZE, FILM_SIZE)
    session = core.Session(scene, render_settings, film)
    session.start()
    finish(session)
    check_finite(session)
    # The diagnostics must survive whatever the scene held.
    session.progress(), session.warnings(), session.kernel(), session.mesh_defects()
    return session


def render_both_kernels(core, scene, **overrides):
    """Renders with the lean Combined-only kernel and with every pass."""
    render(core, scene, settings(core, **overrides))
    render(core, scene, settings(core, all_passes=True, **overrides))


# Float values that break numeric code, by label. FINITE_EXTREMES are accepted by
# bindings that only reject non-finite numbers, so they reach the engine.
NON_FINITE = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}
FINITE_EXTREMES = {"1e39": 1e39, "-1e39": -1e39, "3e38": 3e38, "1e300": 1e300,
                   "1e-30": 1e-30, "1e-300": 1e-300, "denormal": 5e-324, "-0": -0.0, "0": 0.0, "-1": -1.0}
BAD_FLOATS = {**NON_FINITE, **FINITE_EXTREMES}
# Python values of wrong types where a number is expected.
WRONG_TYPES = {"str": "1.0", "none": None, "list": [1.0], "complex": 1j, "object": object()}
