"""Emission that varies over a surface is a light next-event estimation samples, as
Cycles samples it (its shader evaluated at each light sample's point, combined with
BSDF sampling by MIS).

The scene (built here, 48 x 48 px, 128 samples, both engines matched): under a black
world, a card (an 8 x 8 grid) whose Emission Strength is 16 max(u - 0.4, 0) of its UV
(dark on part of it, so triangles whose estimate is zero must still be chosen) lights a
grey diffuse floor; the camera looks down on both. Checks against Cycles at the same
settings: the image mean within 2 %, every 8 x 8 block mean within 3 times Cycles
against itself at another seed (plus 1 % of the block), the floor's mean within 1.5 % of
Cycles at 4x the samples, and the floor's noise (RMS against that) at most 3 times Cycles' own at equal samples and at
most a quarter of Strata's with BSDF sampling alone.

Strata's floor noise is above Cycles' even for constant emission (2.7x here): Cycles
3.4 picks the triangle with the light sample's own random number, rescaled, which keeps
the samples stratified over the whole card; Strata draws the choice apart.

With `-- --no-program-nee` (the card is found by BSDF sampling only, as before it was
an emitter) the noise checks fail.

    blender -b --factory-startup --addons strata --python-exit-code 1 \
        --python test_program_emission.py [-- --no-program-nee]
"""
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strata_test_utils as U  # noqa: E402

U.require_strata()
import strata._core as core  # noqa: E402

NO_NEE = "--no-program-nee" in U.args()
core.set_program_emitters(not NO_NEE)

RES = 48
SAMPLES = 128
REFERENCE_SAMPLES = 4 * SAMPLES
CARD_SIZE = 1.0
# Strata's floor noise may exceed Cycles' own by this factor (both are measured against
# Cycles at 4x the samples, whose own noise both include), and must be below BSDF
# sampling's alone by the other.
NOISE_FACTOR = 3.0
NEE_GAIN = 4.0
# The floor's mean against Cycles at 4x the samples: the light samples must carry the
# emission at their point (the selection estimate in its place makes it 1.04).
FLOOR_MEAN_TOLERANCE = 0.015


def math_node(nodes, links, op, a, value):
    n = nodes.new("ShaderNodeMath")
    n.operation = op
    links.new(a, n.inputs[0])
    n.inputs[1].default_value = value
    return n.outputs[0]


def glowing_card(nodes, links):
    uv = nodes.new("ShaderNodeTexCoord").outputs["UV"]
    sep = nodes.new("ShaderNodeSeparateXYZ")
    links.new(uv, sep.inputs[0])
    ramp = math_node(nodes, links, "MAXIMUM", math_node(nodes, links, "SUBTRACT", sep.outputs[0], 0.4), 0.0)
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (1.0, 0.85, 0.6, 1.0)
    links.new(math_node(nodes, links, "MULTIPLY", ramp, 16.0), emission.inputs["Strength"])
    return emission


def build_scene():
    scene = U.empty_scene()
    U.world(scene, (0.0, 0.0, 0.0))
    U.add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", U.diffuse_material("Grey", (0.7, 0.7, 0.7)), size=6.0)
    card = U.add_mesh(bpy.ops.mesh.primitive_grid_add, "Card", U.node_material("Glow", glowing_card),
                      x_subdivisions=8, y_subdivisions=8, size=CARD_SIZE, location=(0.6, -0.3, 0.8),
                      rotation=(math.radians(150), 0.0, math.radians(-30)))
    U.camera_above(scene, 5.0, lens=24.0)
    U.matched_settings.apply(scene, samples=SAMPLES, seed=0, resolution=(RES, RES), threads=2)
    return scene, card


def floor_mask(scene, card):
    """The pixels that see the floor and not the card, 4 pixels clear of its edge (the
    engines' pixel filters blend the bright card into its neighbours differently)."""
    origin, dirs = U.camera_rays(scene, RES, RES)
    to_card = np.array(card.matrix_world.inverted())
    o = to_card[:3, :3] @ origin + to_card[:3, 3]
    d = dirs @ to_card[:3, :3].T
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -o[2] / d[..., 2]
    p = o + np.where(np.isfinite(t), t, 0.0)[..., None] * d
    on_card = (t > 0) & (np.abs(p[..., 0]) <= 0.5 * CARD_SIZE) & (np.abs(p[..., 1]) <= 0.5 * CARD_SIZE)
    _, t_floor = U.ray_plane_hit(origin, dirs, 2, 0.0)
    return U.erode(np.isfinite(t_floor) & ~on_card, 4)


def floor_rms(a, reference, mask):
    return float(np.sqrt(np.mean((U.rgb(a)[mask] - U.rgb(reference)[mask]) ** 2)))


def bsdf_sampling_only(scene):
    """Strata's render with the card found by BSDF sampling alone."""
    core.set_program_emitters(False)
    try:
        return U.render(scene, 'STRATA')[0]
    finally:
        core.set_program_emitters(not NO_NEE)


def main():
    checks = U.Checks()
    scene, card = build_scene()
    cycles, strata, cycles_other = U.render_with_cycles_noise(scene)
    without_nee = bsdf_sampling_only(scene)
    scene.cycles.samples = REFERENCE_SAMPLES
    scene.cycles.seed = 2
    reference, _ = U.render(scene, 'CYCLES')
    ratio = strata[..., :3].mean() / cycles[..., :3].mean()
    checks.check(abs(ratio - 1) < 0.02, f"image mean Strata / Cycles {ratio:.4f}")
    U.compare_within_cycles_noise(checks, strata[..., :3], cycles[..., :3], cycles_other[..., :3])
    mask = floor_mask(scene, card)
    floor_ratio = U.rgb(strata)[mask].mean() / U.rgb(reference)[mask].mean()
    checks.check(abs(floor_ratio - 1) < FLOOR_MEAN_TOLERANCE,
                 f"floor mean Strata / Cycles at {REFERENCE_SAMPLES} samples {floor_ratio:.4f}")
    noise = {what: floor_rms(a, reference, mask)
             for what, a in (("Strata", strata), ("Cycles", cycles), ("BSDF sampling only", without_nee))}
    U.log(f"floor noise (RMS against Cycles at {REFERENCE_SAMPLES} samples, {int(mask.sum())} px): "
          + ", ".join(f"{what} {rms:.5f}" for what, rms in noise.items()))
    checks.check(noise["Strata"] <= NOISE_FACTOR * noise["Cycles"],
                 f"floor noise Strata / Cycles {noise['Strata'] / noise['Cycles']:.3f} <= {NOISE_FACTOR}")
    checks.check(NEE_GAIN * noise["Strata"] <= noise["BSDF sampling only"],
                 f"floor noise BSDF sampling only / Strata {noise['BSDF sampling only'] / noise['Strata']:.2f} "
                 f">= {NEE_GAIN}")
    checks.finish("{count} program emission check(s) failed: ")
    U.log("program emission: all checks passed")


if __name__ == "__main__":
    main()
