"""Loads the built extension straight from the build tree's add-on package.

The package's __init__.py imports bpy, which plain Python lacks, so the module file
is loaded by path: STRATA_CORE_MODULE (set by ctest) names the _core*.so."""
import importlib.util
import os

import numpy as np
import pytest


def _load_core():
    path = os.environ.get("STRATA_CORE_MODULE")
    if not path:
        raise RuntimeError("STRATA_CORE_MODULE is not set: run these tests through ctest, or "
                           "set it to <build>/addon/strata/_core.cpython-311-x86_64-linux-gnu.so")
    if not os.path.isfile(path):
        raise RuntimeError(f"STRATA_CORE_MODULE={path!r} does not exist: build the project first")
    spec = importlib.util.spec_from_file_location("strata._core", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


core_module = _load_core()

# blender/test_addon_*.py are unittest modules that run inside `blender -b`
# (blender/run.py; ctest addon_export and addon_textures), not here.
collect_ignore = ["blender"]


@pytest.fixture(scope="session")
def core():
    return core_module


# A unit quad in the XY plane facing +Z, two triangles.
QUAD_POSITIONS = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
QUAD_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)
IDENTITY = tuple(tuple(float(i == j) for j in range(4)) for i in range(4))


def translation(x, y, z):
    return ((1.0, 0.0, 0.0, x), (0.0, 1.0, 0.0, y), (0.0, 0.0, 1.0, z), (0.0, 0.0, 0.0, 1.0))


def quad_scene(core, light_power=200.0):
    """A diffuse quad at z = 0 lit by a point lamp at z = 2, seen from z = 5."""
    scene = core.SceneDesc()
    white = scene.add_material("white", base_color=(0.8, 0.8, 0.8))
    mesh = scene.add_mesh("quad", QUAD_POSITIONS, QUAD_TRIANGLES)
    scene.add_instance("Quad", mesh, IDENTITY, [white])
    scene.add_light("Lamp", "POINT", translation(0.3, 0.0, 2.0), (light_power,) * 3)
    scene.set_camera(projection="PERSP", matrix=translation(0.0, 0.0, 5.0),
                     half_width=0.15, half_height=0.1, clip_start=0.1, clip_end=100.0)
    scene.set_world(background=(0.0, 0.0, 0.0))
    return scene


@pytest.fixture
def quad(core):
    return quad_scene(core)
