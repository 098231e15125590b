"""Math nodes against Cycles, per operation at 10 000 points (shader_oracle.py): every
operation of the Math node over inputs spread across its domain (negative, zero,
fractional and large values), with and without Clamp; every Vector Math operation
(vector and value outputs), Map Range (each interpolation type, float and vector,
reversed and empty ranges, clamped or not) and Clamp (both types, min above max),
and the inputs that make NaN or divide by zero."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
import shader_oracle as so  # noqa: E402

OPERATIONS = [
    "ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "POWER", "LOGARITHM", "SQRT", "INVERSE_SQRT",
    "ABSOLUTE", "EXPONENT", "MINIMUM", "MAXIMUM", "LESS_THAN", "GREATER_THAN", "SIGN", "COMPARE",
    "SMOOTH_MIN", "SMOOTH_MAX", "ROUND", "FLOOR", "CEIL", "TRUNC", "FRACT", "MODULO", "WRAP", "SNAP",
    "PINGPONG", "SINE", "COSINE", "TANGENT", "ARCSINE", "ARCCOSINE", "ARCTANGENT", "ARCTAN2", "SINH",
    "COSH", "TANH", "RADIANS", "DEGREES"]


def math_node(operation, clamp):
    def build(nodes, links):
        n = nodes.new('ShaderNodeMath')
        n.operation = operation
        n.use_clamp = clamp
        links.new(so.uv_component(nodes, links, 0, -3.0, 3.0), n.inputs[0])
        links.new(so.uv_component(nodes, links, 1, -2.0, 2.5), n.inputs[1])
        n.inputs[2].default_value = 0.7
        return n.outputs[0]
    return build


VECTOR_OPERATIONS = [
    "ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "CROSS_PRODUCT", "PROJECT", "REFLECT", "REFRACT",
    "FACEFORWARD", "DOT_PRODUCT", "DISTANCE", "LENGTH", "SCALE", "NORMALIZE", "ABSOLUTE", "MINIMUM", "MAXIMUM",
    "FLOOR", "CEIL", "FRACTION", "MODULO", "WRAP", "SNAP", "SINE", "COSINE", "TANGENT"]
VALUE_OPERATIONS = {"DOT_PRODUCT", "DISTANCE", "LENGTH"}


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
    """A vector whose component i is uv_linear(*rows[i]) (a number: that constant)."""
    combine = nodes.new('ShaderNodeCombineXYZ')
    for i, row in enumerate(rows):
        if isinstance(row, (int, float)):
            combine.inputs[i].default_value = row
        else:
            links.new(uv_linear(nodes, links, *row), combine.inputs[i])
    return combine.outputs[0]


# Three vectors and a scale over the plane, each component crossing zero somewhere.
VECTOR_A = [(6.0, 0.0, -3.0), (0.0, 4.5, -2.0), (3.0, -3.0, 0.4)]
VECTOR_B = [(-2.0, 3.0, 0.5), (4.0, 0.0, -1.7), (1.0, 2.0, -1.3)]
VECTOR_C = [(0.0, -2.5, 1.5), (2.0, 2.0, -2.2), (-3.0, 0.0, 2.1)]


def vector_math_node(operation, a=VECTOR_A, b=VECTOR_B, c=VECTOR_C, scale=(1.5, 0.5, 0.25)):
    def build(nodes, links):
        n = nodes.new('ShaderNodeVectorMath')
        n.operation = operation
        links.new(uv_vector(nodes, links, a), n.inputs[0])
        links.new(uv_vector(nodes, links, b), n.inputs[1])
        links.new(uv_vector(nodes, links, c), n.inputs[2])
        links.new(uv_linear(nodes, links, *scale), n.inputs[3])
        return n.outputs["Value" if operation in VALUE_OPERATIONS else "Vector"]
    return build


def map_range_node(interpolation, clamp, from_range, to_range, steps=4.0, linked_from_min=False):
    def build(nodes, links):
        n = nodes.new('ShaderNodeMapRange')
        n.data_type = 'FLOAT'
        n.interpolation_type = interpolation
        n.clamp = clamp
        links.new(so.uv_component(nodes, links, 0, -1.0, 2.0), n.inputs["Value"])
        n.inputs["From Min"].default_value, n.inputs["From Max"].default_value = from_range
        if linked_from_min:
            links.new(so.uv_component(nodes, links, 1, -0.5, 1.5), n.inputs["From Min"])
        n.inputs["To Min"].default_value, n.inputs["To Max"].default_value = to_range
        n.inputs["Steps"].default_value = steps
        return n.outputs["Result"]
    return build


def by_id(sockets, identifier):
    """The socket of that identifier (names repeat: the vector Map Range's "From Min")."""
    return next(s for s in sockets if s.identifier == identifier)


def vector_map_range_node(interpolation, clamp, steps=(4.0, 2.5, 0.0)):
    def build(nodes, links):
        n = nodes.new('ShaderNodeMapRange')
        n.data_type = 'FLOAT_VECTOR'
        n.interpolation_type = interpolation
        n.clamp = clamp
        links.new(uv_vector(nodes, links, [(3.0, 0.0, -1.0), (0.0, 3.0, -1.0), (1.5, 1.5, -1.0)]),
                  by_id(n.inputs, "Vector"))
        by_id(n.inputs, "From_Min_FLOAT3").default_value = (0.2, 0.8, 0.5)   # y reversed, z empty
        by_id(n.inputs, "From_Max_FLOAT3").default_value = (0.8, 0.2, 0.5)
        by_id(n.inputs, "To_Min_FLOAT3").default_value = (-1.0, 3.0, 0.0)
        by_id(n.inputs, "To_Max_FLOAT3").default_value = (3.0, -1.0, 1.0)
        by_id(n.inputs, "Steps_FLOAT3").default_value = steps
        return by_id(n.outputs, "Vector")
    return build


def clamp_node(clamp_type):
    def build(nodes, links):
        n = nodes.new('ShaderNodeClamp')
        n.clamp_type = clamp_type
        links.new(so.uv_component(nodes, links, 0, -3.0, 3.0), n.inputs["Value"])
        links.new(so.uv_component(nodes, links, 1, -2.0, 2.5), n.inputs["Min"])
        n.inputs["Max"].default_value = 0.7
        return n.outputs["Result"]
    return build


def check(failures, build, what):
    cycles, strata, warnings = so.compare_node(build)
    failures.close(cycles, strata, what, rel=1e-5, abs_tol=1e-5, warnings=warnings)


def check_nan(failures, build, what):
    """A node whose value Cycles' kernel makes NaN: Cycles' film writes a non-finite
    component as 0 (so the bake shows 0), which is compared first; then the value goes
    through Math Maximum with -1, which gives -1 for a NaN and 0 for a 0, in Cycles as
    in Strata, so that the NaN itself is compared."""
    cycles, strata, warnings = so.compare_node(build)
    film = np.where(np.isfinite(strata), strata, 0.0)
    failures.close(cycles, film, what + " (as Cycles' film writes it)", rel=1e-5, abs_tol=1e-5, warnings=warnings)

    def through_maximum(nodes, links):
        sep = nodes.new('ShaderNodeSeparateXYZ')
        links.new(build(nodes, links), sep.inputs[0])
        maximum = nodes.new('ShaderNodeMath')
        maximum.operation = 'MAXIMUM'
        links.new(sep.outputs[0], maximum.inputs[0])
        maximum.inputs[1].default_value = -1.0
        return maximum.outputs[0]
    cycles, strata, warnings = so.compare_node(through_maximum)
    failures.close(cycles, strata, what + " through Maximum(x, -1)", rel=1e-5, abs_tol=1e-5, warnings=warnings)


def check_math(failures):
    for op in OPERATIONS:
        for clamp in (False, True):
            check(failures, math_node(op, clamp), f"Math {op}{' clamped' if clamp else ''}")


# Tangent's poles amplify the last-bit differences that an added constant leaves in
# its input (Cycles' fused multiply-adds) beyond the tolerance; inputs without one
# are computed exactly alike and still cross poles.
EXACT_A = [(4.0, 0.0, 0.0), (0.0, -4.0, 0.0), (2.0, 2.0, 0.0)]


def check_vector_math(failures):
    for op in VECTOR_OPERATIONS:
        check(failures, vector_math_node(op, a=EXACT_A if op == "TANGENT" else VECTOR_A), f"Vector Math {op}")
    # Zero divisors and zero vectors: Cycles' safe operations give 0 (or NaN, as Cycles).
    zero_b = [(-2.0, 3.0, 0.5), 0.0, (1.0, 2.0, -1.3)]
    for op in ("DIVIDE", "MODULO", "SNAP", "PROJECT", "WRAP"):
        check(failures, vector_math_node(op, b=zero_b, c=[0.0, 0.0, (1.0, 1.0, 0.0)]), f"Vector Math {op} by 0")
    zero = [0.0, 0.0, 0.0]
    for op in ("NORMALIZE", "LENGTH", "PROJECT"):
        check(failures, vector_math_node(op, a=zero if op in ("NORMALIZE", "LENGTH") else VECTOR_A, b=zero),
              f"Vector Math {op} of 0")
    # Cycles normalises the normal of Reflect and Refract unguarded: a zero one gives NaN.
    for op in ("REFLECT", "REFRACT"):
        check_nan(failures, vector_math_node(op, b=zero), f"Vector Math {op} of 0")
    check(failures, vector_math_node("REFRACT", scale=(0.0, 3.0, 0.2)), "Vector Math REFRACT ior 0.2..3.2")


def check_map_range(failures):
    for interpolation in ("LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP"):
        for clamp in (False, True):
            name = f"Map Range {interpolation}{' clamped' if clamp else ''}"
            check(failures, map_range_node(interpolation, clamp, (0.2, 0.8), (-1.0, 3.0)), name)
            check(failures, map_range_node(interpolation, clamp, (0.8, 0.2), (3.0, -1.0)), name + " reversed")
            check(failures, map_range_node(interpolation, clamp, (0.5, 0.5), (-1.0, 3.0)), name + " empty")
            check(failures, map_range_node(interpolation, clamp, (0.0, 0.8), (-1.0, 3.0), linked_from_min=True),
                  name + " linked From Min")
            check(failures, vector_map_range_node(interpolation, clamp), name + " vector")
    for steps in (0.0, 2.5, -1.0):
        check(failures, map_range_node("STEPPED", False, (0.2, 0.8), (-1.0, 3.0), steps=steps),
              f"Map Range STEPPED {steps} steps")


def check_clamp(failures):
    for clamp_type in ("MINMAX", "RANGE"):
        check(failures, clamp_node(clamp_type), f"Clamp {clamp_type}")


def main():
    failures = so.Failures()
    check_math(failures)
    check_vector_math(failures)
    check_map_range(failures)
    check_clamp(failures)
    failures.finish()


main()
