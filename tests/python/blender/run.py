"""Runs the in-Blender add-on tests (test_addon_*.py here) as unittest test cases.

Run: BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \\
         --addons strata --python-exit-code 1 --python run.py \\
         [-- [NAME ...] [--exclude NAME ...] [--timing]]

NAME: a module (test_addon_camera, or just camera), or a class or test in one
(camera.CameraTest.test_depth_of_field); without names every module runs.
`--exclude NAME` leaves a module out. `--timing`: the tests that measure print their
times (the pixel write at 1920 x 1080 on a STRATA_TIMING line; the tangents' export
time of a 1M-triangle grid). Exits with status 1 when a test fails.

ctest: addon_export (every module but textures) and addon_textures.
"""
import glob
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import harness  # noqa: E402

# The order the modules run in; any other test_addon_*.py runs after them.
# Registration disables and enables the add-on again, so the modules that patch the
# add-on's functions through their import of it run before it.
ORDER = ("camera", "meshes", "instancing", "lights", "world", "materials", "render_region",
         "registration", "panels", "cancel", "passes", "metadata", "pixel_write", "textures")


def full_name(name):
    return name if name.startswith("test_addon_") else "test_addon_" + name


def module_names():
    """test_addon_*.py in this folder, in ORDER."""
    found = [os.path.basename(p)[:-3] for p in glob.glob(os.path.join(HERE, "test_addon_*.py"))]
    rank = {full_name(name): i for i, name in enumerate(ORDER)}
    return sorted(found, key=lambda name: (rank.get(name, len(ORDER)), name))


def parse(argv):
    """(names to run, module names to leave out) from the arguments after `--`."""
    names, excluded = [], set()
    it = iter(argv)
    for arg in it:
        if arg == "--exclude":
            excluded.add(full_name(next(it)))
        elif arg != "--timing":  # harness.timing() reads it
            names.append(full_name(arg))
    return names, excluded


def suite(names, excluded):
    loader = unittest.TestLoader()
    if names:
        return loader.loadTestsFromNames(names)
    return unittest.TestSuite(loader.loadTestsFromName(name) for name in module_names()
                              if name not in excluded)


def main():
    names, excluded = parse(harness.args())
    runner = unittest.TextTestRunner(stream=sys.stdout, verbosity=2)
    result = runner.run(suite(names, excluded))
    if not result.wasSuccessful():
        sys.exit(1)


main()
