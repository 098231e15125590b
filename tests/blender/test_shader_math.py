"""Math nodes against Cycles, per operation at 10 000 points (shader_oracle.py): every
operation of the Math node over inputs spread across its domain (negative, zero,
fractional and large values), with and without Clamp."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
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


def main():
    failures = so.Failures()
    for op in OPERATIONS:
        for clamp in (False, True):
            cycles, strata, warnings = so.compare_node(math_node(op, clamp))
            failures.close(cycles, strata, f"Math {op}{' clamped' if clamp else ''}", rel=1e-5, abs_tol=1e-5,
                           warnings=warnings)
    failures.finish()


main()
