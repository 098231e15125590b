"""Shared code of the in-Blender add-on tests (test_addon_*.py, run by run.py).

Each test builds a scene in memory and checks what the exporters put into a
SceneDesc (read back through SceneDesc.*_info), what the render job writes, or how
the add-on registers. `check()` records a failed check and goes on, so one test
reports all of its failed checks; AddonTestCase fails the test at its end listing
them (the same messages the checks print as they fail).
"""
import math
import os
import sys
import tempfile
import unittest

import bpy
import numpy as np

import strata.engine as strata_engine
from strata import export

core = strata_engine._core
assert core is not None, strata_engine.import_error()

_failures = []


def args():
    """The arguments after `--` on Blender's command line."""
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


def timing():
    """True with `-- --timing`: the tests that measure also print their times."""
    return "--timing" in args()


def check(condition, message):
    """Records a failed check (printed at once); the test goes on."""
    if not condition:
        _failures.append(message)
        print(f"FAIL: {message}", flush=True)


def section(title):
    print(f"--- {title}", flush=True)


class AddonTestCase(unittest.TestCase):
    """A test whose check() calls are collected: it fails at its end, listing every
    failed check, so that one broken check does not hide the others."""

    def setUp(self):
        _failures.clear()

    def tearDown(self):
        failed, _failures[:] = list(_failures), []
        if failed:
            self.fail(f"{len(failed)} check(s) failed:\n  " + "\n  ".join(failed))


def reset():
    """An empty file: Strata, 64 x 48 px at 100 %, a new world."""
    bpy.ops.wm.read_homefile(use_empty=True, use_factory_startup=True)
    scene = bpy.context.scene
    scene.render.engine = 'STRATA'
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    scene.render.resolution_percentage = 100
    world = bpy.data.worlds.new("World")
    scene.world = world
    return scene


def add_camera(scene, location=(0, -6, 1), rotation=(math.radians(80), 0, 0)):
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(cam)
    cam.location = location
    cam.rotation_euler = rotation
    scene.camera = cam
    return cam


def render_spying(owner, name, spy):
    """Renders through bpy.ops.render.render with `owner.name` replaced by a call of
    spy(original, *args), which calls the original to keep the render going; puts
    the original back. Returns the operator's result."""
    original = getattr(owner, name)
    setattr(owner, name, lambda *args, **kwargs: spy(original, *args, **kwargs))
    try:
        return bpy.ops.render.render()
    finally:
        setattr(owner, name, original)


def rendered(scene):
    """(SceneDesc, warnings) as a real render (the render depsgraph) exports them:
    renders through bpy.ops.render.render and keeps what the engine exported."""
    captured = {}

    def capture(original, desc, depsgraph, camera, width, height, warn):
        stats = original(desc, depsgraph, camera, width, height, warn)
        captured["desc"], captured["warnings"] = desc, warn.messages
        return stats

    result = render_spying(export, "export_scene", capture)
    check(result == {'FINISHED'}, f"render returned {result}")
    return captured["desc"], captured["warnings"]


def exported(scene):
    """(SceneDesc, warnings) of the scene's current state."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    region = strata_engine.Region(scene.render)
    desc = core.SceneDesc()
    warn = export.Warnings()
    camera = scene.camera.evaluated_get(depsgraph) if scene.camera else None
    export.export_scene(desc, depsgraph, camera, region.full_width, region.full_height, warn)
    return desc, warn.messages


def mesh_by_name(desc, name):
    for i in range(desc.mesh_count):
        if desc.mesh_info(i)["name"] == name:
            return desc.mesh_info(i)
    return None


def surface_tree(owner, output_name="Material Output"):
    """The node tree of `owner` (a material or world) emptied but for its output."""
    tree = owner.node_tree
    for node in list(tree.nodes):
        if node.name != output_name:
            tree.nodes.remove(node)
    return tree, tree.nodes[output_name]


def make_material(name):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    tree, out = surface_tree(mat)
    return mat, tree, out


def saved_render_result(scene):
    """The Render Result's pixels, saved as a 32-bit RGBA EXR and read back:
    float32 (h, w, 4), row 0 at the bottom."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "result.exr")
        settings = scene.render.image_settings
        settings.file_format, settings.color_depth, settings.color_mode = 'OPEN_EXR', '32', 'RGBA'
        bpy.data.images["Render Result"].save_render(path, scene=scene)
        image = bpy.data.images.load(path, check_existing=False)
        try:
            w, h = image.size
            pixels = np.empty(w * h * 4, np.float32)
            image.pixels.foreach_get(pixels)
        finally:
            bpy.data.images.remove(image)
    return pixels.reshape(h, w, 4)
