"""Constant folding of the value nodes Cycles folds itself: RGB, Value, Math and Mix
(Blender 3.4's `ShaderNodeMix` and the legacy `ShaderNodeMixRGB`) whose inputs are
constants (unlinked sockets or other foldable nodes). `fold(source)` returns a float
or an (r, g, b) tuple, or None when the source is not a constant Strata can fold."""
import math

from .nodes import trace

# Blender's default OCIO config (Rec.709 primaries): colour -> float as Cycles converts.
_LUMA = (0.2126, 0.7152, 0.0722)
_DEPTH = 64


def as_float(v):
    if isinstance(v, tuple):
        return sum(c * w for c, w in zip(v, _LUMA))
    return float(v)


def as_color(v):
    if isinstance(v, tuple):
        return v
    return (float(v),) * 3


def _socket_value(socket):
    v = socket.default_value
    if socket.type in {'RGBA', 'VECTOR'}:
        return tuple(float(c) for c in v)[:3]
    return float(v)


def _safe_div(a, b):
    return a / b if b != 0.0 else 0.0


_MATH = {
    'ADD': lambda a, b, c: a + b,
    'SUBTRACT': lambda a, b, c: a - b,
    'MULTIPLY': lambda a, b, c: a * b,
    'DIVIDE': lambda a, b, c: _safe_div(a, b),
    'MULTIPLY_ADD': lambda a, b, c: a * b + c,
    'POWER': lambda a, b, c: (a ** b if a > 0 or float(b).is_integer() else 0.0) if not (a == 0 and b < 0) else 0.0,
    'LOGARITHM': lambda a, b, c: math.log(a) / math.log(b) if a > 0 and b > 0 and b != 1 else 0.0,
    'SQRT': lambda a, b, c: math.sqrt(a) if a > 0 else 0.0,
    'INVERSE_SQRT': lambda a, b, c: 1.0 / math.sqrt(a) if a > 0 else 0.0,
    'ABSOLUTE': lambda a, b, c: abs(a),
    'EXPONENT': lambda a, b, c: math.exp(a),
    'MINIMUM': lambda a, b, c: min(a, b),
    'MAXIMUM': lambda a, b, c: max(a, b),
    'LESS_THAN': lambda a, b, c: float(a < b),
    'GREATER_THAN': lambda a, b, c: float(a > b),
    'SIGN': lambda a, b, c: math.copysign(1.0, a) if a != 0 else 0.0,
    'ROUND': lambda a, b, c: math.floor(a + 0.5),
    'FLOOR': lambda a, b, c: math.floor(a),
    'CEIL': lambda a, b, c: math.ceil(a),
    'FRACT': lambda a, b, c: a - math.floor(a),
    'MODULO': lambda a, b, c: math.fmod(a, b) if b != 0 else 0.0,
    'SINE': lambda a, b, c: math.sin(a),
    'COSINE': lambda a, b, c: math.cos(a),
    'TANGENT': lambda a, b, c: math.tan(a),
    'ARCTAN2': lambda a, b, c: math.atan2(a, b),
    'RADIANS': lambda a, b, c: math.radians(a),
    'DEGREES': lambda a, b, c: math.degrees(a),
}


def _blend(kind, fac, a, b):
    """Blender's colour blend modes (blender/blenkernel material.c ramp_blend)."""
    mix = lambda f: tuple(x * (1 - fac) + y * fac for x, y in zip(a, f))
    if kind == 'MIX':
        return mix(b)
    if kind == 'ADD':
        return tuple(x + fac * y for x, y in zip(a, b))
    if kind == 'MULTIPLY':
        return tuple(x * (1 - fac + fac * y) for x, y in zip(a, b))
    if kind == 'SUBTRACT':
        return tuple(x - fac * y for x, y in zip(a, b))
    if kind == 'SCREEN':
        return tuple(1 - (1 - fac + fac * (1 - y)) * (1 - x) for x, y in zip(a, b))
    if kind == 'DIVIDE':
        return tuple((1 - fac) * x + fac * x / y if y != 0 else x for x, y in zip(a, b))
    if kind == 'DIFFERENCE':
        return mix(tuple(abs(x - y) for x, y in zip(a, b)))
    if kind == 'DARKEN':
        return mix(tuple(min(x, y) for x, y in zip(a, b)))
    if kind == 'LIGHTEN':
        return mix(tuple(max(x, y) for x, y in zip(a, b)))
    return None


def _input(node, key, stack, depth):
    """Folded value of input `key` (name or identifier) of `node`."""
    socket = None
    for s in node.inputs:
        if s.identifier == key or s.name == key:
            if s.enabled:
                socket = s
                break
            socket = socket or s
    if socket is None:
        return None
    return fold(trace(socket, stack), depth + 1)


def fold(src, depth=0):
    """The constant value of a nodes.Source, or None."""
    if depth > _DEPTH:
        return None
    if src.output is None:
        return _socket_value(src.constant_socket)
    node, stack = src.node, src.stack
    kind = node.bl_idname
    if kind in {'ShaderNodeRGB', 'ShaderNodeValue'}:
        return _socket_value(src.output)
    if kind == 'ShaderNodeMath':
        op = _MATH.get(node.operation)
        if op is None:
            return None
        ins = [fold(trace(s, stack), depth + 1) for s in node.inputs]
        if any(v is None for v in ins):
            return None
        a, b, c = (as_float(v) for v in (ins + [0.0, 0.0, 0.0])[:3])
        try:
            r = float(op(a, b, c))
        except (ValueError, OverflowError, ZeroDivisionError):
            r = 0.0
        if not math.isfinite(r):
            r = 0.0
        return min(max(r, 0.0), 1.0) if node.use_clamp else r
    if kind == 'ShaderNodeMixRGB':
        values = _folded_inputs(node, ("Fac", "Color1", "Color2"), stack, depth)
        return None if values is None else _mix_colors(node.blend_type, _factor(values[0], True), values[1],
                                                         values[2], node.use_clamp)
    if kind == 'ShaderNodeMix':
        data = node.data_type
        if data not in {'FLOAT', 'RGBA'}:
            return None
        keys = ("Factor_Float", "A_Float", "B_Float") if data == 'FLOAT' else ("Factor_Float", "A_Color", "B_Color")
        values = _folded_inputs(node, keys, stack, depth)
        if values is None:
            return None
        f = _factor(values[0], node.clamp_factor)
        if data == 'FLOAT':
            return as_float(values[1]) * (1 - f) + as_float(values[2]) * f
        return _mix_colors(node.blend_type, f, values[1], values[2], node.clamp_result)
    return None


def _folded_inputs(node, keys, stack, depth):
    """The folded values of inputs `keys` of `node`, or None if one is not constant."""
    values = [_input(node, k, stack, depth) for k in keys]
    return None if any(v is None for v in values) else values


def _factor(fac, clamp):
    f = as_float(fac)
    return min(max(f, 0.0), 1.0) if clamp else f


def _mix_colors(blend_type, f, a, b, clamp):
    r = _blend(blend_type, f, as_color(a), as_color(b))
    if r is None:
        return None
    return tuple(min(max(x, 0.0), 1.0) for x in r) if clamp else r
