"""Colour and converter nodes against Cycles at 10 000 points each (shader_oracle.py):
the Mix node (float, vector by a float or per component, colour with every blend type,
clamped factor and result or not), the legacy MixRGB, Invert, Gamma, Bright/Contrast,
Hue/Saturation/Value, RGB to BW, Color Ramp (every interpolation and colour mode, one
and 32 stops), RGB, Vector and Float Curves (extrapolated beyond their points, one
point), Separate/Combine Color (RGB, HSV, HSL) and the legacy Separate/Combine RGB and
HSV, Blackbody and Wavelength. Inputs come from the plane's UV and go outside the usual
ranges: negative and bright colours, factors outside [0, 1], hues that wrap."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
import shader_oracle as so  # noqa: E402

BLEND_TYPES = ["MIX", "DARKEN", "MULTIPLY", "BURN", "LIGHTEN", "SCREEN", "DODGE", "ADD", "OVERLAY", "SOFT_LIGHT",
               "LINEAR_LIGHT", "DIFFERENCE", "SUBTRACT", "DIVIDE", "HUE", "SATURATION", "COLOR", "VALUE"]


def by_id(sockets, identifier):
    """The socket of that identifier (names repeat: the Mix node's "A")."""
    return next(s for s in sockets if s.identifier == identifier)


def uv_linear(nodes, links, a, b, c):
    """a u + b v + c over the plane: a float that varies along both UV axes."""
    sep = nodes.new('ShaderNodeSeparateXYZ')
    links.new(so.uv(nodes), sep.inputs[0])
    inner = nodes.new('ShaderNodeMath')
    inner.operation = 'MULTIPLY_ADD'
    links.new(sep.outputs[1], inner.inputs[0])
    inner.inputs[1].default_value = b
    inner.inputs[2].default_value = c
    outer = nodes.new('ShaderNodeMath')
    outer.operation = 'MULTIPLY_ADD'
    links.new(sep.outputs[0], outer.inputs[0])
    outer.inputs[1].default_value = a
    links.new(inner.outputs[0], outer.inputs[2])
    return outer.outputs[0]


def uv_vector(nodes, links, rows):
    """A vector (or colour) whose component i is uv_linear(*rows[i]), or rows[i] itself
    when that is a number."""
    combine = nodes.new('ShaderNodeCombineXYZ')
    for i, row in enumerate(rows):
        if isinstance(row, (int, float)):
            combine.inputs[i].default_value = row
        else:
            links.new(uv_linear(nodes, links, *row), combine.inputs[i])
    return combine.outputs[0]


# Colours over the plane: mostly in [0, 1], with negative and bright parts.
COLOR_A = [(1.6, 0.0, -0.2), (0.0, 1.4, -0.1), (0.8, -0.9, 0.6)]
COLOR_B = [(-0.7, 1.2, 0.1), (1.3, 0.0, -0.15), (0.2, 0.9, 0.05)]
FACTOR = (0.0, 2.0, -0.5)   # over [-0.5, 1.5]: v only, so it is independent of the colours' u
UNIT_FACTOR = (0.3, 0.7, 0.0)


def check(failures, build, what, rel=1e-5, abs_tol=1e-5):
    cycles, strata, warnings = so.compare_node(build)
    failures.close(cycles, strata, what, rel=rel, abs_tol=abs_tol, warnings=warnings)


def check_nan(failures, build, what):
    """A node whose value Cycles' kernel makes NaN (or infinite) at some points:
    Cycles' film writes a non-finite component as 0 (so the bake shows 0), which is
    compared first; then the value's first component goes through Math Maximum with -1,
    which gives -1 for a NaN and 0 for a 0, in Cycles as in Strata, so that the NaN
    itself is compared."""
    cycles, strata, warnings = so.compare_node(build)
    film = np.where(np.isfinite(strata), strata, 0.0)
    failures.close(cycles, film, what + " (as Cycles' film writes it)", warnings=warnings)

    def through_maximum(nodes, links):
        sep = nodes.new('ShaderNodeSeparateXYZ')
        links.new(build(nodes, links), sep.inputs[0])
        maximum = nodes.new('ShaderNodeMath')
        maximum.operation = 'MAXIMUM'
        links.new(sep.outputs[0], maximum.inputs[0])
        maximum.inputs[1].default_value = -1.0
        return maximum.outputs[0]
    cycles, strata, warnings = so.compare_node(through_maximum)
    failures.close(cycles, strata, what + " through Maximum(x, -1)", warnings=warnings)


# Mix and MixRGB.

def mix_color_node(blend, clamp_factor, clamp_result, factor=FACTOR, b=COLOR_B):
    def build(nodes, links):
        n = nodes.new('ShaderNodeMix')
        n.data_type = 'RGBA'
        n.blend_type = blend
        n.clamp_factor = clamp_factor
        n.clamp_result = clamp_result
        links.new(uv_linear(nodes, links, *factor), by_id(n.inputs, "Factor_Float"))
        links.new(uv_vector(nodes, links, COLOR_A), by_id(n.inputs, "A_Color"))
        links.new(uv_vector(nodes, links, b), by_id(n.inputs, "B_Color"))
        return by_id(n.outputs, "Result_Color")
    return build


def mix_rgb_node(blend, use_clamp):
    def build(nodes, links):
        n = nodes.new('ShaderNodeMixRGB')
        n.blend_type = blend
        n.use_clamp = use_clamp
        links.new(uv_linear(nodes, links, *FACTOR), n.inputs["Fac"])
        links.new(uv_vector(nodes, links, COLOR_A), n.inputs["Color1"])
        links.new(uv_vector(nodes, links, COLOR_B), n.inputs["Color2"])
        return n.outputs["Color"]
    return build


def mix_data_node(data_type, factor_mode, clamp_factor):
    def build(nodes, links):
        n = nodes.new('ShaderNodeMix')
        n.data_type = data_type
        n.factor_mode = factor_mode
        n.clamp_factor = clamp_factor
        if data_type == 'FLOAT':
            links.new(uv_linear(nodes, links, *FACTOR), by_id(n.inputs, "Factor_Float"))
            links.new(uv_linear(nodes, links, 3.0, 0.0, -1.0), by_id(n.inputs, "A_Float"))
            links.new(uv_linear(nodes, links, -2.0, 1.0, 0.5), by_id(n.inputs, "B_Float"))
            return by_id(n.outputs, "Result_Float")
        if factor_mode == 'NON_UNIFORM':
            links.new(uv_vector(nodes, links, [FACTOR, (2.0, 0.0, -0.5), (1.0, 1.0, -0.5)]),
                      by_id(n.inputs, "Factor_Vector"))
        else:
            links.new(uv_linear(nodes, links, *FACTOR), by_id(n.inputs, "Factor_Float"))
        links.new(uv_vector(nodes, links, COLOR_A), by_id(n.inputs, "A_Vector"))
        links.new(uv_vector(nodes, links, COLOR_B), by_id(n.inputs, "B_Vector"))
        return by_id(n.outputs, "Result_Vector")
    return build


def check_mix(failures):
    for blend in BLEND_TYPES:
        for clamp_factor, clamp_result in ((True, False), (False, False), (True, True), (False, True)):
            name = f"Mix {blend}{' clamped factor' if clamp_factor else ''}{' clamped result' if clamp_result else ''}"
            check(failures, mix_color_node(blend, clamp_factor, clamp_result), name)
        for use_clamp in (False, True):
            check(failures, mix_rgb_node(blend, use_clamp), f"MixRGB {blend}{' clamped' if use_clamp else ''}")
    # The blends' divisions at their zeros: Divide by 0, Dodge and Burn where 1 - t b or 1 - t + t b is 0.
    for blend, b in (("DIVIDE", [(-0.7, 1.2, 0.1), 0.0, (0.2, 0.9, 0.05)]), ("DODGE", [1.0, 0.5, 2.0]),
                     ("BURN", [0.0, 0.5, -1.0])):
        check(failures, mix_color_node(blend, False, False, factor=(0.0, 0.0, 1.0), b=b), f"Mix {blend} at its zeros")
    for data_type, factor_mode in (('FLOAT', 'UNIFORM'), ('VECTOR', 'UNIFORM'), ('VECTOR', 'NON_UNIFORM')):
        for clamp_factor in (True, False):
            check(failures, mix_data_node(data_type, factor_mode, clamp_factor),
                  f"Mix {data_type} {factor_mode}{' clamped factor' if clamp_factor else ''}")


# Invert, Gamma, Bright/Contrast, Hue/Saturation/Value, RGB to BW.

def color_node(node_type, inputs, output="Color"):
    """A node whose input `name` is a colour (a list of rows) or a float (a row) over the plane, or a constant."""
    def build(nodes, links):
        n = nodes.new(node_type)
        for name, value in inputs.items():
            if isinstance(value, list):
                links.new(uv_vector(nodes, links, value), n.inputs[name])
            elif isinstance(value, tuple):
                links.new(uv_linear(nodes, links, *value), n.inputs[name])
            else:
                n.inputs[name].default_value = value
        return n.outputs[output]
    return build


def check_adjustments(failures):
    check(failures, color_node('ShaderNodeInvert', {"Fac": FACTOR, "Color": COLOR_A}), "Invert")
    check(failures, color_node('ShaderNodeGamma', {"Color": COLOR_A, "Gamma": (0.0, 3.0, -0.5)}), "Gamma")
    check(failures, color_node('ShaderNodeGamma', {"Color": COLOR_A, "Gamma": 0.0}), "Gamma 0")
    check(failures, color_node('ShaderNodeBrightContrast',
                               {"Color": COLOR_A, "Bright": (0.0, 1.0, -0.5), "Contrast": (1.5, 0.0, -0.7)}),
          "Bright/Contrast")
    check(failures, color_node('ShaderNodeHueSaturation',
                               {"Color": COLOR_A, "Hue": (0.0, 3.0, -1.0), "Saturation": (1.0, 1.5, -0.5),
                                "Value": (2.0, 0.0, -0.3), "Fac": (0.5, 1.0, -0.25)}), "Hue/Saturation/Value")
    check(failures, color_node('ShaderNodeHueSaturation',
                               {"Color": [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.3], "Hue": (2.0, 0.0, -0.5),
                                "Saturation": 1.0, "Value": 1.0, "Fac": 1.0}), "Hue/Saturation/Value hue wrap")
    check(failures, color_node('ShaderNodeRGBToBW', {"Color": COLOR_A}, output="Val"), "RGB to BW")


# Color Ramp.

def ramp_node(interpolation, stops, color_mode='RGB', hue_interpolation='NEAR', output="Color"):
    """stops: (position, (r, g, b, a)) each."""
    def build(nodes, links):
        n = nodes.new('ShaderNodeValToRGB')
        ramp = n.color_ramp
        ramp.interpolation = interpolation
        ramp.color_mode = color_mode
        ramp.hue_interpolation = hue_interpolation
        while len(ramp.elements) > 1:
            ramp.elements.remove(ramp.elements[len(ramp.elements) - 1])
        ramp.elements[0].position = stops[0][0]
        ramp.elements[0].color = stops[0][1]
        for position, color in stops[1:]:
            ramp.elements.new(position).color = color
        links.new(uv_linear(nodes, links, *FACTOR), n.inputs["Fac"])
        return n.outputs[output]
    return build


FOUR_STOPS = [(0.1, (0.9, 0.1, 0.2, 1.0)), (0.35, (0.1, 0.8, 0.3, 0.4)), (0.6, (0.2, 0.3, 1.0, 0.0)),
              (0.9, (1.0, 0.9, 0.1, 0.7))]
MANY_STOPS = [(i / 31.0, ((i * 7 % 11) / 10.0, (i * 5 % 7) / 6.0, (i * 3 % 5) / 4.0, (i % 4) / 3.0))
              for i in range(32)]


def check_ramp(failures):
    for interpolation in ("LINEAR", "CONSTANT", "EASE", "CARDINAL", "B_SPLINE"):
        check(failures, ramp_node(interpolation, FOUR_STOPS), f"Color Ramp {interpolation}")
        check(failures, ramp_node(interpolation, FOUR_STOPS, output="Alpha"), f"Color Ramp {interpolation} alpha")
    for color_mode in ("HSV", "HSL"):
        for hue in ("NEAR", "FAR", "CW", "CCW"):
            check(failures, ramp_node("LINEAR", FOUR_STOPS, color_mode, hue), f"Color Ramp {color_mode} {hue}")
    check(failures, ramp_node("LINEAR", [(0.4, (0.3, 0.6, 0.9, 0.5))]), "Color Ramp one stop")
    check(failures, ramp_node("LINEAR", MANY_STOPS), "Color Ramp 32 stops")
    check(failures, ramp_node("CONSTANT", MANY_STOPS), "Color Ramp 32 stops constant")
    check(failures, ramp_node("B_SPLINE", MANY_STOPS, output="Alpha"), "Color Ramp 32 stops B-spline alpha")


# Curves.

def set_points(curve, points):
    """The curve's points at `points` (x, y), keeping at least as many as Blender allows."""
    while len(curve.points) < len(points):
        curve.points.new(0.5, 0.5)
    while len(curve.points) > len(points):
        curve.points.remove(curve.points[len(curve.points) - 1])
    for p, (x, y) in zip(curve.points, points):
        p.location = (x, y)


def curve_node(node_type, curves, value, extend='EXTRAPOLATED', factor=(0.0, 1.5, -0.2)):
    """curves: per curve of the mapping, its points (None: Blender's default)."""
    def build(nodes, links):
        n = nodes.new(node_type)
        mapping = n.mapping
        mapping.extend = extend
        for curve, points in zip(mapping.curves, curves):
            if points is not None:
                set_points(curve, points)
        mapping.update()
        links.new(uv_linear(nodes, links, *factor), n.inputs[0])
        if node_type == 'ShaderNodeFloatCurve':
            links.new(uv_linear(nodes, links, *value), n.inputs[1])
        else:
            links.new(uv_vector(nodes, links, value), n.inputs[1])
        return n.outputs[0]
    return build


CURVE_R = [(0.0, 0.1), (0.3, 0.7), (1.0, 0.9)]
CURVE_G = [(0.1, 0.9), (0.6, 0.2), (0.9, 0.5)]
CURVE_B = [(-0.2, 0.0), (0.5, 0.5), (1.3, 1.2)]
CURVE_C = [(0.0, 0.0), (0.4, 0.6), (1.0, 1.0)]
WIDE_COLOR = [(2.0, 0.0, -0.5), (0.0, 2.0, -0.5), (1.0, 1.0, -0.5)]   # over [-0.5, 1.5]


def check_curves(failures):
    for extend in ('EXTRAPOLATED', 'HORIZONTAL'):
        check(failures, curve_node('ShaderNodeRGBCurve', [CURVE_R, CURVE_G, CURVE_B, CURVE_C], WIDE_COLOR, extend),
              f"RGB Curves {extend}")
        check(failures, curve_node('ShaderNodeRGBCurve', [CURVE_R, CURVE_G, CURVE_B, None], WIDE_COLOR, extend),
              f"RGB Curves no combined {extend}")
        check(failures, curve_node('ShaderNodeVectorCurve', [CURVE_R, CURVE_G, CURVE_B],
                                   [(4.0, 0.0, -2.0), (0.0, 4.0, -2.0), (2.0, 2.0, -2.0)], extend),
              f"Vector Curves {extend}")
        check(failures, curve_node('ShaderNodeFloatCurve', [CURVE_G], (2.0, 0.5, -0.6), extend),
              f"Float Curve {extend}")
        # A combined curve as wide as the colour curves, so the table's ends have a slope.
        wide = [(-0.6, -0.3), (0.5, 0.6), (1.6, 1.2)]
        check(failures, curve_node('ShaderNodeRGBCurve', [wide, CURVE_G, CURVE_B, [(-0.6, -0.6), (1.6, 1.4)]],
                                   [(3.0, 0.0, -1.0), (0.0, 3.0, -1.0), (1.5, 1.5, -1.0)], extend),
              f"RGB Curves wide {extend}")
    check(failures, curve_node('ShaderNodeFloatCurve', [[(0.2, 0.3), (0.7, 0.8)]], (2.0, 0.5, -0.6)),
          "Float Curve short range")
    check(failures, curve_node('ShaderNodeRGBCurve', [CURVE_R, CURVE_G, CURVE_B, CURVE_C], COLOR_A),
          "RGB Curves default factor range")
    # Blender keeps at least two points per curve; the degenerate curve is one whose
    # points share their x: Cycles divides by its zero width, extrapolated or not.
    point = [(0.5, 0.2), (0.5, 0.8)]
    check_nan(failures, curve_node('ShaderNodeFloatCurve', [point], (1.0, 0.0, 0.0), factor=(0.0, 0.0, 1.0)),
              "Float Curve of one x")
    check(failures, curve_node('ShaderNodeFloatCurve', [point], (1.0, 0.0, 0.0), 'HORIZONTAL'),
          "Float Curve of one x HORIZONTAL")
    check_nan(failures, curve_node('ShaderNodeVectorCurve', [point, point, point], COLOR_A), "Vector Curves of one x")


# Separate/Combine.

def separate_node(node_type, mode, color):
    def build(nodes, links):
        n = nodes.new(node_type)
        if mode is not None:
            n.mode = mode
        links.new(uv_vector(nodes, links, color), n.inputs[0])
        combine = nodes.new('ShaderNodeCombineXYZ')
        for i in range(3):
            links.new(n.outputs[i], combine.inputs[i])
        return combine.outputs[0]
    return build


def combine_node(node_type, mode, rows):
    def build(nodes, links):
        n = nodes.new(node_type)
        if mode is not None:
            n.mode = mode
        for i, row in enumerate(rows):
            links.new(uv_linear(nodes, links, *row), n.inputs[i])
        return n.outputs[0]
    return build


# Hue over [-0.5, 1.5] (wrapping), saturation and value or lightness over [-0.2, 1.3].
HSX = [(2.0, 0.0, -0.5), (0.0, 1.5, -0.2), (0.75, 0.75, -0.2)]


def check_separate_combine(failures):
    for mode in ("RGB", "HSV", "HSL"):
        check(failures, separate_node('ShaderNodeSeparateColor', mode, COLOR_A), f"Separate Color {mode}")
        check(failures, separate_node('ShaderNodeSeparateColor', mode, WIDE_COLOR), f"Separate Color {mode} grey line")
        check(failures, combine_node('ShaderNodeCombineColor', mode, HSX), f"Combine Color {mode}")
    check(failures, separate_node('ShaderNodeSeparateRGB', None, COLOR_A), "Separate RGB")
    check(failures, combine_node('ShaderNodeCombineRGB', None, HSX), "Combine RGB")
    check(failures, separate_node('ShaderNodeSeparateHSV', None, COLOR_A), "Separate HSV")
    check(failures, combine_node('ShaderNodeCombineHSV', None, HSX), "Combine HSV")


# Blackbody and Wavelength.

def check_spectra(failures):
    check(failures, color_node('ShaderNodeBlackbody', {"Temperature": (13000.0, 1000.0, 0.0)}), "Blackbody")
    check(failures, color_node('ShaderNodeBlackbody', {"Temperature": (400.0, 100.0, 600.0)}), "Blackbody dim")
    check(failures, color_node('ShaderNodeWavelength', {"Wavelength": (450.0, 50.0, 350.0)}), "Wavelength")


def main():
    failures = so.Failures()
    check_mix(failures)
    check_adjustments(failures)
    check_ramp(failures)
    check_curves(failures)
    check_separate_combine(failures)
    check_spectra(failures)
    failures.finish()


main()
