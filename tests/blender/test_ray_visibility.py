"""Ray visibility and Cycles' per-light settings mean in Strata what they mean in Cycles.

One scene, built here (48 x 48 px, 128 samples, both engines matched): a white diffuse
floor seen from above, an area lamp made by `light_add` (so invisible to the camera,
Blender's default) in the view, a box between the lamp and the floor, a mirror plane,
a glowing red sphere seen in a second mirror, an emissive panel, and a glass pane over a
green cube.
The scene as built must agree with Cycles where the camera would see the hidden lamp.
Each case then changes one setting and renders both engines: the setting's effect on
the mean of the region it affects must be Cycles' effect (within 10 % of it, plus 1 % of
the region's value for noise). Run with `-- --ignore-visibility` (the add-on then
exports every object as visible to every ray, with Cycles' default light settings) and
every case fails.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_ray_visibility.py [-- --ignore-visibility]
"""
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata.export  # noqa: E402  (to ignore visibility on request: the failure check)
import strata.export.light  # noqa: E402

RES = 48
SAMPLES = 128
TOLERANCE = 0.04         # relative, on the scene as built
EFFECT_TOLERANCE = 0.10  # relative to Cycles' change
NOISE = 0.01             # of the region's value: several times Cycles against itself here
IGNORE = "--ignore-visibility" in U.args()

if IGNORE:
    all_visible = {flag: True for flag in strata.export.object.RAY_VISIBILITY}
    strata.export.ray_visibility = lambda ob, parent=None: dict(all_visible)
    strata.export.light.cycles_light_settings = lambda light: dict(strata.export.light.CYCLES_LIGHT_DEFAULTS)


def material(name, color, *, emission=0.0, roughness=0.5, metallic=0.0, glass=False):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    if emission > 0:
        node = nodes.new("ShaderNodeEmission")
        node.inputs["Color"].default_value = (*color, 1.0)
        node.inputs["Strength"].default_value = emission
    elif glass:
        node = nodes.new("ShaderNodeBsdfGlass")
        node.distribution = 'SHARP'
        node.inputs["IOR"].default_value = 1.0  # a pane that bends nothing: the view through it
    elif metallic > 0:
        node = nodes.new("ShaderNodeBsdfGlossy")
        node.distribution = 'SHARP'
        node.inputs["Color"].default_value = (*color, 1.0)
    else:
        node = nodes.new("ShaderNodeBsdfDiffuse")
        node.inputs["Color"].default_value = (*color, 1.0)
    links.new(node.outputs[0], out.inputs["Surface"])
    return mat


def add_mesh(op, name, mat, **kwargs):
    op(**kwargs)
    ob = bpy.context.object
    ob.name = name
    ob.data.materials.append(mat)
    return ob


def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.02, 0.02, 0.02))
    add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", material("White", (0.8, 0.8, 0.8)), size=8.0)
    add_mesh(bpy.ops.mesh.primitive_cube_add, "Occluder", material("Grey", (0.5, 0.5, 0.5)),
             size=0.8, location=(-1.2, -1.2, 1.2))
    # A mirror on the floor under the lamp shows the lamp's emitting side to the camera.
    add_mesh(bpy.ops.mesh.primitive_plane_add, "FloorMirror", material("Mirror", (0.9, 0.9, 0.9), metallic=1.0),
             size=0.7, location=(-0.45, -0.45, 0.02))
    add_mesh(bpy.ops.mesh.primitive_plane_add, "SphereMirror", material("Mirror", (0.9, 0.9, 0.9), metallic=1.0),
             size=1.2, location=(1.2, 1.2, 0.02))
    # Seen in the mirror, and beside it from the camera.
    add_mesh(bpy.ops.mesh.primitive_uv_sphere_add, "RedSphere", material("Red", (1.0, 0.1, 0.1), emission=2.0),
             radius=0.35, location=(1.6, 1.6, 2.0))
    add_mesh(bpy.ops.mesh.primitive_plane_add, "Panel", material("Glow", (1.0, 0.9, 0.7), emission=20.0),
             size=0.8, location=(1.6, -1.4, 0.4))
    add_mesh(bpy.ops.mesh.primitive_cube_add, "GreenCube", material("Green", (0.05, 0.8, 0.05)),
             size=0.5, location=(-1.3, 1.3, 0.25))
    # Between the camera and the cube, clear of the lamp's light on the cube.
    add_mesh(bpy.ops.mesh.primitive_plane_add, "Pane", material("Glass", (1.0, 1.0, 1.0), glass=True),
             size=0.55, location=(-1.1, 1.15, 1.5))
    bpy.ops.object.light_add(type='AREA', location=(-0.6, -0.6, 2.4))
    lamp = bpy.context.object
    lamp.name = "Lamp"
    lamp.data.energy = 120.0
    lamp.data.size = 0.6
    # A small lamp facing the camera, for camera visibility.
    bpy.ops.object.light_add(type='AREA', location=(0.0, -1.9, 0.3), rotation=(math.pi, 0.0, 0.0))
    up = bpy.context.object
    up.name = "UpLamp"
    up.data.energy = 2.0
    up.data.size = 0.5
    U.camera_above(scene, 6.0, lens=22.0)
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RES, RES), threads=2)
    return scene


def region(name, scene):
    """Pixels of the image where object `name` is (its bounding box's projection,
    shrunk by a pixel), as (y0, y1, x0, x1), rows bottom-up."""
    from bpy_extras.object_utils import world_to_camera_view
    from mathutils import Vector
    ob = bpy.data.objects[name]
    # A lamp has no bounding box: its square's corners.
    corners = [(x, y, 0.0) for x in (-0.5, 0.5) for y in (-0.5, 0.5)] if ob.type == 'LIGHT' else ob.bound_box
    scale = ob.data.size if ob.type == 'LIGHT' else 1.0
    xs, ys = [], []
    for corner in corners:
        p = world_to_camera_view(scene, scene.camera, ob.matrix_world @ (Vector(corner) * scale))
        xs.append(p.x * RES)
        ys.append(p.y * RES)
    x0, x1 = max(0, int(min(xs)) + 1), min(RES, int(max(xs)))
    y0, y1 = max(0, int(min(ys)) + 1), min(RES, int(max(ys)))
    return y0, y1, x0, x1


def mean(pixels, box=None):
    if box is not None:
        y0, y1, x0, x1 = box
        pixels = pixels[y0:y1, x0:x1]
    return float(pixels[..., :3].mean())


def lamp(name="Lamp"):
    return bpy.data.objects[name]


def cyc():
    return bpy.data.objects["Lamp"].data.cycles


def ob(name):
    return bpy.data.objects[name]


CASES = [  # (name, the region it changes, what to set)
    ("lamp hidden from the camera (Blender's default)", "UpLamp", lambda: None),
    ("lamp visible to the camera", "UpLamp", lambda: setattr(lamp("UpLamp"), "visible_camera", True)),
    ("lamp hidden from diffuse", "Floor", lambda: setattr(lamp(), "visible_diffuse", False)),
    ("lamp hidden from glossy", "FloorMirror", lambda: setattr(lamp(), "visible_glossy", False)),
    ("lamp without Cast Shadow", "Floor", lambda: setattr(cyc(), "cast_shadow", False)),
    ("lamp without Multiple Importance", "FloorMirror", lambda: setattr(cyc(), "use_multiple_importance_sampling", False)),
    ("lamp with Max Bounces 0", "Pane", lambda: setattr(cyc(), "max_bounces", 0)),
    ("occluder casts no shadow", "Floor", lambda: setattr(ob("Occluder"), "visible_shadow", False)),
    ("occluder hidden from the camera", "Occluder", lambda: setattr(ob("Occluder"), "visible_camera", False)),
    ("occluder hidden from rendering", "Occluder", lambda: setattr(ob("Occluder"), "hide_render", True)),
    ("red sphere hidden from glossy", "SphereMirror", lambda: setattr(ob("RedSphere"), "visible_glossy", False)),
    ("emissive panel hidden from diffuse", "Floor", lambda: setattr(ob("Panel"), "visible_diffuse", False)),
    ("green cube hidden from transmission", "Pane", lambda: setattr(ob("GreenCube"), "visible_transmission", False)),
]

checks = U.Checks()
base = {}  # engine -> pixels of the scene as built
for name, area, change in CASES:
    scene = build_scene()
    change()
    box = region(area, scene)
    rendered = {engine: U.render(scene, engine)[0] for engine in ('CYCLES', 'STRATA')}
    if not base:  # the scene as built: its own values must agree
        base = rendered
        s_box, c_box = mean(rendered['STRATA'], box), mean(rendered['CYCLES'], box)
        U.log(f"{name}: {area} region {s_box:.4f} in Strata, {c_box:.4f} in Cycles")
        if abs(s_box - c_box) > TOLERANCE * c_box:
            checks.fail(f"{name}: the {area} region is {s_box:.4f} in Strata, {c_box:.4f} in Cycles")
        continue
    # The setting's effect on its region in each engine must be Cycles' to within
    # EFFECT_TOLERANCE of it, plus NOISE of the region's value. (Effects, not values:
    # another defect in the region, such as the glass pane's light, must neither hide
    # nor fake one of visibility.)
    effect = {e: mean(rendered[e], box) - mean(base[e], box) for e in rendered}
    allowed = EFFECT_TOLERANCE * abs(effect['CYCLES']) + NOISE * mean(base['CYCLES'], box)
    U.log(f"{name}: {area} region changes by {effect['STRATA']:+.4f} in Strata, {effect['CYCLES']:+.4f} in Cycles "
          f"(allowed difference {allowed:.4f}; base {mean(base['STRATA'], box):.4f} / "
          f"{mean(base['CYCLES'], box):.4f}); image Strata/Cycles {mean(rendered['STRATA']) / mean(rendered['CYCLES']):.3f}")
    if abs(effect['STRATA'] - effect['CYCLES']) > allowed:
        checks.fail(f"{name}: the {area} region changes by {effect['STRATA']:+.4f} in Strata, "
                    f"{effect['CYCLES']:+.4f} in Cycles")

checks.finish("ray visibility differs from Cycles:\n", "\n")
U.log("passed")
