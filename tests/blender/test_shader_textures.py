"""Procedural texture nodes against Cycles at 10 000 points each (shader_oracle.py):
Noise, Voronoi, Musgrave, Wave, Magic, Brick, Checker, Gradient and White Noise in every
dimension, feature, metric, type, direction and profile, with fractional Detail that
runs the fractal loops' last partial octave, and the unlinked Vector (Generated) with
and without the node's own texture mapping. Tolerance: 1e-4 relative, 1e-5 absolute,
at 99 % of the points (the rest: cell and band edges); the summary also gives the share
of points equal to Cycles' to the bit."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
import shader_oracle as so  # noqa: E402

REL, ABS = 1e-4, 1e-5
DIMENSIONS = ["1D", "2D", "3D", "4D"]


class Checks:
    """so.Failures, with each node's lowest agreement kept for a summary."""

    def __init__(self):
        self.failures = so.Failures()
        self.lowest = {}  # node -> (checks, lowest fraction of points agreeing)
        self.exact = {}  # node -> sum over its checks of the fraction of points equal to the bit

    def compare(self, node, what, build):
        cycles, strata, warnings = so.compare_node(build)
        self.failures.close(cycles, strata, f"{node} {what}", rel=REL, abs_tol=ABS, warnings=warnings)
        err = np.abs(cycles - strata)
        ok = (err <= ABS + REL * np.abs(cycles)) | (np.isnan(cycles) & np.isnan(strata))
        fraction = float(ok.all(axis=1).mean())
        count, low = self.lowest.get(node, (0, 1.0))
        self.lowest[node] = (count + 1, min(low, fraction))
        self.exact[node] = self.exact.get(node, 0.0) + float((cycles == strata).all(axis=1).mean())

    def finish(self):
        for node, (count, low) in self.lowest.items():
            print(f"SUMMARY {node}: {count} checks, lowest agreement {100 * low:.2f} % of 10 000 points, "
                  f"{100 * self.exact[node] / count:.1f} % of all points equal to the bit", flush=True)
        self.failures.finish()


def multiply_add(nodes, links, a, b, c):
    """a * b + c with a linked and b, c linked or constant, as a Multiply and an Add node:
    Cycles' Multiply Add node fuses them (one rounding), so its last bit is not
    Strata's, and the hashes of the textures' cells and the steep mortar and high
    octaves see that bit."""
    def math(operation, x, y):
        n = nodes.new('ShaderNodeMath')
        n.operation = operation
        for i, value in enumerate((x, y)):
            if isinstance(value, (int, float)):
                n.inputs[i].default_value = value
            else:
                links.new(value, n.inputs[i])
        return n.outputs[0]
    return math('ADD', math('MULTIPLY', a, b), c)


def coordinates(nodes, links, lo, hi):
    """A vector whose x and y run over [lo, hi] with the plane's UV, and whose z and the
    returned w run across both, so 3D and 4D textures vary along every axis."""
    sep = nodes.new('ShaderNodeSeparateXYZ')
    links.new(so.uv(nodes), sep.inputs[0])
    u, v = sep.outputs[0], sep.outputs[1]
    span = hi - lo
    x = multiply_add(nodes, links, u, span, lo)
    y = multiply_add(nodes, links, v, span, lo)
    z = multiply_add(nodes, links, u, 0.8 * span, multiply_add(nodes, links, v, -0.5 * span, 0.3))
    w = multiply_add(nodes, links, v, 0.7 * span, multiply_add(nodes, links, u, 0.4 * span, -0.2))
    comb = nodes.new('ShaderNodeCombineXYZ')
    for i, s in enumerate((x, y, z)):
        links.new(s, comb.inputs[i])
    return comb.outputs[0], w


def texture(nodes, links, bl_idname, settings, inputs, lo=-1.5, hi=2.0, generated=False):
    """A texture node with `settings` (RNA properties) and `inputs` (socket values), its
    Vector and W fed from `coordinates` unless `generated` (unlinked: Cycles' Generated)."""
    n = nodes.new(bl_idname)
    for key, value in settings.items():
        target = n
        *path, last = key.split(".")
        for p in path:
            target = getattr(target, p)
        setattr(target, last, value)
    for key, value in inputs.items():
        n.inputs[key].default_value = value
    if not generated:
        vector, w = coordinates(nodes, links, lo, hi)
        links.new(vector, n.inputs["Vector"])
        if "W" in n.inputs:
            links.new(w, n.inputs["W"])
    return n


def combined(nodes, links, sockets):
    """Up to three float outputs as one vector, to compare them in one bake."""
    comb = nodes.new('ShaderNodeCombineXYZ')
    for i, s in enumerate(sockets):
        links.new(s, comb.inputs[i])
    return comb.outputs[0]


def output_of(bl_idname, settings, inputs, output, **kw):
    def build(nodes, links):
        n = texture(nodes, links, bl_idname, settings, inputs, **kw)
        if isinstance(output, tuple):
            return combined(nodes, links, [n.outputs[o] for o in output])
        return n.outputs[output]
    return build


def noise_checks(checks):
    configs = [  # (what, inputs, output)
        ("detail 0", {"Scale": 4.0, "Detail": 0.0, "Roughness": 0.5, "Distortion": 0.0}, "Fac"),
        ("detail 3.6", {"Scale": 3.0, "Detail": 3.6, "Roughness": 0.65, "Distortion": 0.0}, "Fac"),
        ("detail 2.3 distortion 1.7 colour", {"Scale": 2.5, "Detail": 2.3, "Roughness": 0.4, "Distortion": 1.7},
         "Color"),
        ("detail 15 distortion -0.6", {"Scale": 1.5, "Detail": 15.0, "Roughness": 0.8, "Distortion": -0.6}, "Fac"),
    ]
    for dim in DIMENSIONS:
        for what, inputs, output in configs:
            checks.compare("Noise", f"{dim} {what} {output}",
                           output_of('ShaderNodeTexNoise', {"noise_dimensions": dim}, inputs, output))


def voronoi_checks(checks):
    base = {"Scale": 2.5, "Randomness": 0.85, "Smoothness": 0.6, "Exponent": 1.5}
    metrics = ["EUCLIDEAN", "MANHATTAN", "CHEBYCHEV", "MINKOWSKI"]
    for dim in DIMENSIONS:
        for feature in ["F1", "F2", "SMOOTH_F1"]:
            for metric in (metrics if dim != "1D" else ["EUCLIDEAN"]):
                settings = {"voronoi_dimensions": dim, "feature": feature, "distance": metric}
                what = f"{dim} {feature} {metric}"
                checks.compare("Voronoi", f"{what} Distance, W",
                               output_of('ShaderNodeTexVoronoi', settings, base, ("Distance", "W")))
                checks.compare("Voronoi", f"{what} Color",
                               output_of('ShaderNodeTexVoronoi', settings, base, "Color"))
                if dim != "1D":
                    checks.compare("Voronoi", f"{what} Position",
                                   output_of('ShaderNodeTexVoronoi', settings, base, "Position"))
        for feature, output in [("DISTANCE_TO_EDGE", "Distance"), ("N_SPHERE_RADIUS", "Radius")]:
            settings = {"voronoi_dimensions": dim, "feature": feature}
            checks.compare("Voronoi", f"{dim} {feature} {output}",
                           output_of('ShaderNodeTexVoronoi', settings, base, output))
    # Randomness 0 (a regular grid) and above 1 (clamped).
    for randomness in (0.0, 1.7):
        inputs = dict(base, Randomness=randomness)
        checks.compare("Voronoi", f"3D F1 randomness {randomness} Distance",
                       output_of('ShaderNodeTexVoronoi', {"voronoi_dimensions": "3D"}, inputs, "Distance"))


def musgrave_checks(checks):
    inputs = {"Scale": 2.0, "Detail": 3.4, "Dimension": 1.3, "Lacunarity": 2.2, "Offset": 0.8, "Gain": 1.3}
    types = ["MULTIFRACTAL", "RIDGED_MULTIFRACTAL", "HYBRID_MULTIFRACTAL", "FBM", "HETERO_TERRAIN"]
    for dim in DIMENSIONS:
        for t in types:
            checks.compare("Musgrave", f"{dim} {t} detail 3.4",
                           output_of('ShaderNodeTexMusgrave', {"musgrave_dimensions": dim, "musgrave_type": t},
                                     inputs, "Fac"))
    for t in types:
        checks.compare("Musgrave", f"3D {t} detail 6, dimension 0.4, offset 1.1, gain 2.5",
                       output_of('ShaderNodeTexMusgrave', {"musgrave_dimensions": "3D", "musgrave_type": t},
                                 dict(inputs, Detail=6.0, Dimension=0.4, Offset=1.1, Gain=2.5), "Fac"))


def wave_checks(checks):
    distorted = {"Scale": 1.3, "Distortion": 2.5, "Detail": 3.3, "Detail Scale": 1.7, "Detail Roughness": 0.6,
                 "Phase Offset": 0.9}
    plain = {"Scale": 1.1, "Distortion": 0.0, "Phase Offset": -0.4}
    directions = [("BANDS", "bands_direction", d) for d in ["X", "Y", "Z", "DIAGONAL"]] + \
                 [("RINGS", "rings_direction", d) for d in ["X", "Y", "Z", "SPHERICAL"]]
    for wave_type, key, direction in directions:
        for profile in ["SIN", "SAW", "TRI"]:
            settings = {"wave_type": wave_type, key: direction, "wave_profile": profile}
            for what, inputs in (("distorted", distorted), ("plain", plain)):
                checks.compare("Wave", f"{wave_type} {direction} {profile} {what}",
                               output_of('ShaderNodeTexWave', settings, inputs, "Fac"))
    checks.compare("Wave", "RINGS SPHERICAL SIN Color",
                   output_of('ShaderNodeTexWave', {"wave_type": "RINGS", "rings_direction": "SPHERICAL"},
                             distorted, "Color"))


def magic_checks(checks):
    for depth in range(11):
        checks.compare("Magic", f"depth {depth} Color",
                       output_of('ShaderNodeTexMagic', {"turbulence_depth": depth},
                                 {"Scale": 2.5, "Distortion": 1.6}, "Color"))
    checks.compare("Magic", "depth 3 Fac",
                   output_of('ShaderNodeTexMagic', {"turbulence_depth": 3}, {"Scale": 2.5, "Distortion": 1.6}, "Fac"))
    checks.compare("Magic", "depth 2 distortion 0 Color",
                   output_of('ShaderNodeTexMagic', {"turbulence_depth": 2}, {"Scale": 4.0, "Distortion": 0.0},
                             "Color"))


def brick_checks(checks):
    colors = {"Color1": (0.8, 0.3, 0.1, 1.0), "Color2": (0.2, 0.6, 0.9, 1.0), "Mortar": (0.05, 0.1, 0.02, 1.0)}
    configs = [
        ("default pattern", {"offset": 0.5, "offset_frequency": 2, "squash": 1.0, "squash_frequency": 2},
         {"Scale": 3.0, "Mortar Size": 0.03, "Mortar Smooth": 0.1, "Bias": 0.0, "Brick Width": 0.5,
          "Row Height": 0.25}),
        ("offset 0.3 every 3rd, squash 1.6 every 2nd", {"offset": 0.3, "offset_frequency": 3, "squash": 1.6,
                                                        "squash_frequency": 2},
         {"Scale": 2.0, "Mortar Size": 0.05, "Mortar Smooth": 0.4, "Bias": 0.3, "Brick Width": 0.6,
          "Row Height": 0.3}),
        ("sharp mortar, bias -0.2, squash 0.5 every 3rd", {"offset": 0.7, "offset_frequency": 1, "squash": 0.5,
                                                           "squash_frequency": 3},
         {"Scale": 4.0, "Mortar Size": 0.02, "Mortar Smooth": 0.0, "Bias": -0.2, "Brick Width": 0.4,
          "Row Height": 0.2}),
    ]
    for what, settings, inputs in configs:
        for output in ("Color", "Fac"):
            checks.compare("Brick", f"{what} {output}",
                           output_of('ShaderNodeTexBrick', settings, dict(inputs, **colors), output))


def checker_checks(checks):
    inputs = {"Color1": (0.9, 0.2, 0.3, 1.0), "Color2": (0.1, 0.4, 0.7, 1.0), "Scale": 3.0}
    for output in ("Color", "Fac"):
        checks.compare("Checker", output, output_of('ShaderNodeTexChecker', {}, inputs, output))


def gradient_checks(checks):
    for t in ["LINEAR", "QUADRATIC", "EASING", "DIAGONAL", "SPHERICAL", "QUADRATIC_SPHERE", "RADIAL"]:
        checks.compare("Gradient", f"{t} Fac",
                       output_of('ShaderNodeTexGradient', {"gradient_type": t}, {}, "Fac", lo=-1.3, hi=1.3))
    checks.compare("Gradient", "RADIAL Color",
                   output_of('ShaderNodeTexGradient', {"gradient_type": "RADIAL"}, {}, "Color", lo=-1.3, hi=1.3))


def white_noise_checks(checks):
    """Fed with the UV itself (and its components as W): a hash of the floats' bits
    needs exactly the bits Cycles has, which arithmetic on them would not keep."""
    def build(dim, output):
        def b(nodes, links):
            n = nodes.new('ShaderNodeTexWhiteNoise')
            n.noise_dimensions = dim
            uv = so.uv(nodes)
            links.new(uv, n.inputs["Vector"])
            sep = nodes.new('ShaderNodeSeparateXYZ')
            links.new(uv, sep.inputs[0])
            links.new(sep.outputs[1 if dim == "4D" else 0], n.inputs["W"])
            return n.outputs[output]
        return b
    for dim in DIMENSIONS:
        for output in ("Value", "Color"):
            checks.compare("White Noise", f"{dim} {output}", build(dim, output))


def generated_checks(checks):
    """The unlinked Vector is Cycles' Generated coordinate, through the node's own
    texture mapping when that is not the identity."""
    unlinked = [
        ('ShaderNodeTexNoise', {}, {"Scale": 3.0, "Detail": 2.5}, "Fac"),
        ('ShaderNodeTexVoronoi', {}, {"Scale": 4.0}, "Distance"),
        ('ShaderNodeTexMusgrave', {}, {"Scale": 3.0, "Detail": 2.5}, "Fac"),
        ('ShaderNodeTexWave', {}, {"Scale": 3.0, "Distortion": 1.0}, "Fac"),
        ('ShaderNodeTexMagic', {}, {"Scale": 3.0}, "Color"),
        ('ShaderNodeTexBrick', {}, {"Scale": 3.0}, "Fac"),
        ('ShaderNodeTexChecker', {}, {"Scale": 3.0}, "Fac"),
        ('ShaderNodeTexGradient', {"gradient_type": "DIAGONAL"}, {}, "Fac"),
    ]
    for bl_idname, settings, inputs, output in unlinked:
        checks.compare("Generated", f"{bl_idname} {output}",
                       output_of(bl_idname, settings, inputs, output, generated=True))
    moved = {"texture_mapping.translation": (0.3, -0.2, 0.5), "texture_mapping.rotation": (0.4, 0.9, -0.3),
             "texture_mapping.scale": (1.5, 0.7, 2.0)}
    mappings = [
        ("POINT", dict(moved, **{"texture_mapping.vector_type": "POINT"})),
        ("TEXTURE", dict(moved, **{"texture_mapping.vector_type": "TEXTURE"})),
        ("VECTOR", dict(moved, **{"texture_mapping.vector_type": "VECTOR"})),
        ("NORMAL", dict(moved, **{"texture_mapping.vector_type": "NORMAL"})),
        ("TEXTURE negative scale", {"texture_mapping.vector_type": "TEXTURE",
                                    "texture_mapping.scale": (2.0, -0.6, 1.0)}),
        ("axes Y Z NONE", {"texture_mapping.mapping_x": "Y", "texture_mapping.mapping_y": "Z",
                           "texture_mapping.mapping_z": "NONE"}),
        ("POINT with clipping (Cycles ignores it)",
         dict(moved, **{"texture_mapping.use_min": True, "texture_mapping.min": (0.9, 0.9, 0.9),
                        "texture_mapping.use_max": True, "texture_mapping.max": (1.0, 1.0, 1.0)})),
    ]
    for what, settings in mappings:
        checks.compare("Texture mapping", f"Noise 3D, {what}",
                       output_of('ShaderNodeTexNoise', settings, {"Scale": 2.0, "Detail": 1.5}, "Fac",
                                 generated=True))
        checks.compare("Texture mapping", f"Voronoi 3D F1 Position, {what}",
                       output_of('ShaderNodeTexVoronoi', settings, {"Scale": 2.0}, "Position", generated=True))


def main():
    start = time.time()
    checks = Checks()
    for family in (noise_checks, voronoi_checks, musgrave_checks, wave_checks, magic_checks, brick_checks,
                   checker_checks, gradient_checks, white_noise_checks, generated_checks):
        family(checks)
    print(f"{sum(c for c, _ in checks.lowest.values())} checks in {time.time() - start:.1f} s", flush=True)
    checks.finish()


main()
