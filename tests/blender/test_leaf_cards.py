"""Alpha cut-outs from an image, as Cycles renders them: leaf cards.

The scene (built here, 48 x 48 px, 256 samples, both engines matched): a white floor lit
by an area lamp, and over it three cards textured by one 64 x 64 RGBA PNG (a disc of
alpha 1 with a soft edge in a transparent square; its colour a green-to-yellow ramp):
- a Mix Shader of Transparent and a green Diffuse, its Fac the texture's Alpha;
- a Principled BSDF whose Base Color is the texture's Color and Alpha its Alpha;
- a Mix Shader whose Fac is the texture's Color (as a float: its luminance).
Checks, each against Cycles at the same settings:
- the image mean within 2 %, and every 8 x 8 block mean within 3 times Cycles against
  itself at another seed (plus 1 % of the block); the cards' shadows are cut out too;
- without the floor, with Film > Transparent, the alpha mean within 0.003 of Cycles'.
Without textured weights (`-- --constant-factor`: each factor is its socket's own
value, as before) the checks fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_leaf_cards.py [-- --constant-factor]
"""
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata.export.material as M  # noqa: E402

RES = 48
SAMPLES = 256
SIZE = 64
if "--constant-factor" in U.args():
    M._Surface.textured = lambda self, factor, emission_scale: self.scaled(
        1.0 - emission_scale if factor["invert"] else emission_scale)


def leaf_image():
    """A disc of alpha 1 (soft edge) in a transparent square; colour a ramp."""
    image = bpy.data.images.new("Leaf", SIZE, SIZE, alpha=True)
    y, x = np.mgrid[0:SIZE, 0:SIZE] + 0.5
    r = np.hypot(x - SIZE / 2, y - SIZE / 2) / (SIZE / 2)
    alpha = np.clip((0.85 - r) / 0.1, 0.0, 1.0)
    rgba = np.stack([0.2 + 0.7 * x / SIZE, np.full_like(x, 0.8), np.full_like(x, 0.1), alpha], axis=-1)
    image.pixels.foreach_set(rgba.astype(np.float32).ravel())
    image.filepath_raw = U.tmp_path("leaf.png")
    image.file_format = 'PNG'
    image.save()
    return image


def texture(nodes, image):
    node = nodes.new("ShaderNodeTexImage")
    node.image = image
    return node


def mix_card(image, output):
    def build(nodes, links):
        mix = nodes.new("ShaderNodeMixShader")
        links.new(texture(nodes, image).outputs[output], mix.inputs["Fac"])
        links.new(nodes.new("ShaderNodeBsdfTransparent").outputs[0], mix.inputs[1])
        diffuse = nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Color"].default_value = (0.1, 0.7, 0.1, 1.0)
        links.new(diffuse.outputs[0], mix.inputs[2])
        return mix
    return build


def principled_card(image):
    def build(nodes, links):
        node = nodes.new("ShaderNodeBsdfPrincipled")
        tex = texture(nodes, image)
        links.new(tex.outputs["Color"], node.inputs["Base Color"])
        links.new(tex.outputs["Alpha"], node.inputs["Alpha"])
        return node
    return build


def card(name, mat, location):
    U.add_mesh(bpy.ops.mesh.primitive_plane_add, name, mat, size=1.2, location=location,
               rotation=(0.0, 0.0, math.radians(20)))


def build_scene(with_floor=True):
    scene = U.empty_scene()
    U.world(scene, (0.05, 0.05, 0.06))
    image = leaf_image()
    if with_floor:
        bpy.ops.mesh.primitive_plane_add(size=8.0)
        bpy.context.object.data.materials.append(U.diffuse_material("White", (0.8, 0.8, 0.8)))
    card("MixAlpha", U.node_material("MixAlpha", mix_card(image, "Alpha")), (-1.0, -0.7, 1.0))
    card("Principled", U.node_material("PrincipledAlpha", principled_card(image)), (1.0, -0.7, 1.0))
    card("MixColor", U.node_material("MixColor", mix_card(image, "Color")), (0.0, 1.0, 1.0))
    bpy.ops.object.light_add(type='AREA', location=(0.3, 0.2, 3.0))
    bpy.context.object.data.energy = 300.0
    U.camera_above(scene, 6.0, lens=24.0)
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RES, RES), threads=2,
                             transparent_bounces=8)
    return scene


def main():
    checks = U.Checks()
    scene = build_scene()
    cycles, strata, cycles_other = U.render_with_cycles_noise(scene)
    ratio = strata[..., :3].mean() / cycles[..., :3].mean()
    checks.check(abs(ratio - 1) < 0.02, f"image mean Strata / Cycles {ratio:.4f}")
    U.compare_within_cycles_noise(checks, strata[..., :3], cycles[..., :3], cycles_other[..., :3])

    scene = build_scene(with_floor=False)
    scene.render.film_transparent = True
    cycles, strata = U.render_against_cycles(scene, 'STRATA')
    da = float(strata[..., 3].mean() - cycles[..., 3].mean())
    checks.check(abs(da) < 0.003,
                 f"alpha mean {strata[..., 3].mean():.4f} in Strata, {cycles[..., 3].mean():.4f} in Cycles")

    checks.finish("{count} leaf card check(s) failed: ")
    U.log("leaf cards: all checks passed")


if __name__ == "__main__":  # bench/converged_agreement.py imports the scene
    main()
