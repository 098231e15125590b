"""Transparency and holdouts as Cycles renders them: Transparent BSDF, a Mix Shader of
Transparent and Diffuse (a leaf card), Principled Alpha, transparent shadows,
Transparent Max Bounces, the film's alpha behind them, holdout objects, collections
and the Holdout shader.

The scene (built here, 48 x 48 px, 256 samples, both engines matched): a white floor lit
by an area lamp; over it a red Transparent BSDF pane (a red shadow), a card mixing
Transparent and green Diffuse half and half, a Principled card of Alpha 0.3, and a stack
of five clear panes. Checks, each against Cycles at the same settings:
- the image mean within 2 %, and every 8 x 8 block mean within 3 times Cycles against
  itself at another seed (plus 1 % of the block);
- the floor under the red pane is red (its shadow lets red through): red/green ratio
  as Cycles' within 10 %;
- without the floor, with Film > Transparent, the alpha mean within 0.02 of Cycles';
  with a smooth and a rough glass pane, with and without Transparent Glass (threshold
  0.1), within 0.01;
- the floor through the five-pane stack, with Transparent Max Bounces 8 and 2 (which
  stops the paths inside the stack), within 5 % of Cycles';
- holdouts (the Leaf's own mask, the Card's collection Holdout, a plane with a Holdout
  shader), with and without Film > Transparent: image mean within 2 %, alpha mean within
  0.01 of Cycles';
- every object Transparent BSDF: the render ends and shows the world, as Cycles.
Without transparency and holdouts (`-- --opaque`: Transparent BSDF and Holdout exported
as black Diffuse, no object held out) the checks fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_transparency.py [-- --opaque]
"""
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata.export.material as M  # noqa: E402

RES = 48
SAMPLES = 256
OPAQUE = "--opaque" in U.args()
if OPAQUE:
    import strata.export  # noqa: E402
    original_bsdf = M._bsdf
    M._bsdf = lambda node, value, where, warn: (
        M._closure("DIFFUSE", color=(0.0, 0.0, 0.0), roughness=0.0)
        if node.bl_idname in {'ShaderNodeBsdfTransparent', 'ShaderNodeHoldout'}
        else original_bsdf(node, value, where, warn))
    strata.export.holdout_and_indirect_only = lambda ob, view_layer: (False, False)


def transparent(nodes, links, color=(1.0, 1.0, 1.0)):
    node = nodes.new("ShaderNodeBsdfTransparent")
    node.inputs["Color"].default_value = (*color, 1.0)
    return node


def diffuse(nodes, links, color):
    node = nodes.new("ShaderNodeBsdfDiffuse")
    node.inputs["Color"].default_value = (*color, 1.0)
    return node


def leaf(nodes, links):
    mix = nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = 0.5
    links.new(transparent(nodes, links).outputs[0], mix.inputs[1])
    links.new(diffuse(nodes, links, (0.1, 0.7, 0.1)).outputs[0], mix.inputs[2])
    return mix


def principled(nodes, links):
    node = nodes.new("ShaderNodeBsdfPrincipled")
    node.inputs["Base Color"].default_value = (0.2, 0.3, 0.9, 1.0)
    node.inputs["Alpha"].default_value = 0.3
    return node


def plane(name, mat, size, location, rotation=(0.0, 0.0, 0.0)):
    return U.add_mesh(bpy.ops.mesh.primitive_plane_add, name, mat, size=size, location=location,
                      rotation=rotation)


def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.05, 0.05, 0.06))
    plane("Floor", U.node_material("White", lambda n, l: diffuse(n, l, (0.8, 0.8, 0.8))), 8.0, (0.0, 0.0, 0.0))
    plane("RedPane", U.node_material("Red", lambda n, l: transparent(n, l, (1.0, 0.15, 0.15))), 1.0,
          (-1.0, -0.8, 1.0))
    plane("Leaf", U.node_material("Leaf", leaf), 1.0, (1.0, -0.8, 1.0))
    plane("Card", U.node_material("Card", principled), 1.0, (1.0, 1.0, 1.0))
    clear = U.node_material("Clear", lambda n, l: transparent(n, l, (0.9, 0.9, 0.9)))
    for k in range(5):
        plane(f"Stack{k}", clear, 1.0, (-1.0, 1.0, 0.6 + 0.15 * k))
    bpy.ops.object.light_add(type='AREA', location=(0.0, 0.0, 3.0))
    lamp = bpy.context.object
    lamp.data.energy = 300.0
    lamp.data.size = 1.0
    U.camera_above(scene, 6.0, lens=24.0)
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RES, RES), threads=2,
                             transparent_bounces=8)
    return scene


checks = U.Checks()


# ---- the scene against Cycles, and Cycles against itself ---------------------------
scene = build_scene()
cycles, strata, cycles_other = U.render_with_cycles_noise(scene)
ratio = strata[..., :3].mean() / cycles[..., :3].mean()
checks.check(abs(ratio - 1) < 0.02, f"image mean Strata / Cycles {ratio:.4f}")
U.compare_within_cycles_noise(checks, strata[..., :3], cycles[..., :3], cycles_other[..., :3])

# The red shadow: the floor beside the red pane's shadow, lit through it (rows and
# columns of the lower-left quadrant, away from the panes themselves).
from bpy_extras.object_utils import world_to_camera_view  # noqa: E402
from mathutils import Vector  # noqa: E402
p = world_to_camera_view(scene, scene.camera, Vector((-1.3, -1.1, 0.0)))
y, x = int(p.y * RES), int(p.x * RES)
patch_s, patch_c = strata[y - 2:y + 2, x - 2:x + 2, :3].mean(axis=(0, 1)), cycles[y - 2:y + 2, x - 2:x + 2, :3].mean(axis=(0, 1))
rs, rc = patch_s[0] / max(patch_s[1], 1e-6), patch_c[0] / max(patch_c[1], 1e-6)
checks.check(abs(rs / rc - 1) < 0.10, f"the floor under the red pane: red/green {rs:.3f} in Strata, {rc:.3f} in Cycles")

# ---- alpha behind transparent surfaces ---------------------------------------------
scene = build_scene()
bpy.data.objects.remove(bpy.data.objects["Floor"])  # the panes against the world
scene.render.film_transparent = True
cycles, strata = U.render_against_cycles(scene, 'STRATA')
da = float(strata[..., 3].mean() - cycles[..., 3].mean())
checks.check(abs(da) < 0.02, f"alpha mean {strata[..., 3].mean():.4f} in Strata, {cycles[..., 3].mean():.4f} in Cycles")

# ---- Film > Transparent Glass: a smooth and a rough glass pane against the world ----
def glass(roughness):
    def build(nodes, links):
        node = nodes.new("ShaderNodeBsdfGlass")
        node.distribution = 'GGX'
        node.inputs["Roughness"].default_value = roughness
        node.inputs["IOR"].default_value = 1.45
        return node
    return build


for use_glass in (True, False):
    scene = build_scene()
    bpy.data.objects.remove(bpy.data.objects["Floor"])
    plane("SmoothGlass", U.node_material("Smooth", glass(0.0)), 1.2, (0.0, -1.4, 0.5))
    plane("RoughGlass", U.node_material("Rough", glass(0.6)), 1.2, (0.0, 1.4, 0.5))
    scene.render.film_transparent = True
    scene.cycles.film_transparent_glass = use_glass
    scene.cycles.film_transparent_roughness = 0.1
    scene.strata.film_transparent_glass = use_glass
    scene.strata.film_transparent_roughness = 0.1
    cycles, strata = U.render_against_cycles(scene, 'STRATA')
    da = float(strata[..., 3].mean() - cycles[..., 3].mean())
    checks.check(abs(da) < 0.01, f"Transparent Glass {use_glass}: alpha mean {strata[..., 3].mean():.4f} in Strata, "
                                 f"{cycles[..., 3].mean():.4f} in Cycles")

# ---- Transparent Max Bounces: the floor seen through the five-pane stack -----------
def stack_region(scene):
    p = world_to_camera_view(scene, scene.camera, Vector((-1.0, 1.0, 0.0)))
    y, x = int(p.y * RES), int(p.x * RES)
    return y - 3, y + 3, x - 3, x + 3


region_means = {}
for limit in (8, 2):
    scene = build_scene()
    U.matched_settings.apply(scene, transparent_bounces=limit)
    cycles, strata = U.render_against_cycles(scene, 'STRATA')
    y0, y1, x0, x1 = stack_region(scene)
    region_means[limit] = (strata[y0:y1, x0:x1, :3].mean(), cycles[y0:y1, x0:x1, :3].mean())
(s8, c8), (s2, c2) = region_means[8], region_means[2]
checks.check(abs(s2 / c2 - 1) < 0.05 and abs(s8 / c8 - 1) < 0.05,
             f"through five panes, Transparent Max Bounces 8: {s8:.4f} in Strata, {c8:.4f} in Cycles; "
             f"2: {s2:.4f} / {c2:.4f}")

# ---- holdouts: an object's mask, a collection's, the Holdout shader ------------------
for film_transparent in (True, False):
    scene = build_scene()
    scene.render.film_transparent = film_transparent
    bpy.data.objects["Leaf"].is_holdout = True
    plane("HeldOut", U.node_material("Holdout", lambda n, l: n.new("ShaderNodeHoldout")), 0.8, (0.0, -1.6, 0.5))
    held = bpy.data.collections.new("HeldOutCollection")
    scene.collection.children.link(held)
    card = bpy.data.objects["Card"]
    for collection in list(card.users_collection):
        collection.objects.unlink(card)
    held.objects.link(card)
    bpy.context.view_layer.layer_collection.children["HeldOutCollection"].holdout = True
    cycles, strata = U.render_against_cycles(scene, 'STRATA')
    ratio = strata[..., :3].mean() / cycles[..., :3].mean()
    checks.check(abs(ratio - 1) < 0.02, f"holdouts, Film Transparent {film_transparent}: image mean Strata / Cycles "
                                        f"{ratio:.4f}")
    da = float(strata[..., 3].mean() - cycles[..., 3].mean())
    checks.check(abs(da) < 0.01, f"holdouts, Film Transparent {film_transparent}: alpha mean "
                                 f"{strata[..., 3].mean():.4f} in Strata, {cycles[..., 3].mean():.4f} in Cycles")

# ---- everything transparent --------------------------------------------------------
scene = build_scene()
glass = U.node_material("AllClear", lambda n, l: transparent(n, l))
for ob in bpy.data.objects:
    if ob.type == 'MESH':
        ob.data.materials[0] = glass
cycles, strata = U.render_against_cycles(scene, 'STRATA')
ratio = strata[..., :3].mean() / cycles[..., :3].mean()
checks.check(abs(ratio - 1) < 0.02, f"every object transparent: image mean Strata / Cycles {ratio:.4f}")

# ---- alpha and Mix Fac out of range or NaN: clamped as Cycles' saturate clamps them --
scene = U.empty_scene()
U.world(scene, (0.5, 0.5, 0.5))
for i, (alpha, fac) in enumerate(((float("nan"), None), (2.0, None), (-1.0, None), (None, float("nan")))):
    def odd(nodes, links, alpha=alpha, fac=fac):
        node = principled(nodes, links)
        if alpha is not None:
            node.inputs["Alpha"].default_value = alpha
            return node
        mix = nodes.new("ShaderNodeMixShader")
        mix.inputs["Fac"].default_value = fac
        links.new(transparent(nodes, links).outputs[0], mix.inputs[1])
        links.new(node.outputs[0], mix.inputs[2])
        return mix
    plane(f"Odd{i}", U.node_material(f"Odd{i}", odd), 0.9, (i - 1.5, 0.0, 0.0))
U.camera_above(scene, 5.0).data.type = 'ORTHO'
scene.camera.data.ortho_scale = 4.2
U.matched_settings.apply(scene, samples=16, seed=0, resolution=(40, 10), threads=2)
scene.render.film_transparent = True
cycles, strata = U.render_against_cycles(scene, 'STRATA')
alphas_c, alphas_s = [float(cycles[5, 5 + 10 * i, 3]) for i in range(4)], [float(strata[5, 5 + 10 * i, 3]) for i in range(4)]
checks.check(alphas_s == alphas_c, f"Alpha NaN, 2, -1 and Mix Fac NaN: alpha {alphas_s} in Strata, {alphas_c} in Cycles")

checks.finish("transparency differs from Cycles:\n", "\n")
U.log("passed")
