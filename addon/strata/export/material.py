"""Material export, foundation version: each Blender material becomes a diffuse base
colour plus emitted radiance.

The surface shader is read from the active Material Output (target ALL or CYCLES)
through reroutes, muted links and nodes, and node groups. Understood: Diffuse BSDF
(Color), Emission (Color x Strength), Principled BSDF approximated by its Base
Color as diffuse plus Emission x Emission Strength, and Add/Mix Shader combining
those (exact, since both parts are linear in the closures). An input driven by a
node Strata cannot evaluate yet uses the input's own value, with a warning; an
unknown shader node gives a warning and grey diffuse."""
from .common import rgb
from .nodes import active_output, node_path, trace

DEFAULT_BASE_COLOR = (0.8, 0.8, 0.8)
DEFAULT_NAME = "Strata Default"
_BLACK = (0.0, 0.0, 0.0)


class _Closure:
    """The part of a shader Strata models now: diffuse albedo and emitted radiance."""

    __slots__ = ("base", "emission")

    def __init__(self, base=_BLACK, emission=_BLACK):
        self.base = tuple(base)
        self.emission = tuple(emission)

    def __add__(self, other):
        return _Closure([a + b for a, b in zip(self.base, other.base)],
                        [a + b for a, b in zip(self.emission, other.emission)])

    def scaled(self, s):
        return _Closure([a * s for a in self.base], [a * s for a in self.emission])


def input_value(node, name, stack, where, warn):
    """The value of input `name` of `node`: its own value, or a constant upstream (RGB
    or Value node). Anything else it cannot evaluate falls back to the socket's own
    value with a warning naming the node."""
    socket = node.inputs[name]
    src = trace(socket, stack)
    if src.output is None:
        return src.constant_socket.default_value
    upstream = src.node
    if upstream.bl_idname in {'ShaderNodeRGB', 'ShaderNodeValue'}:
        return src.output.default_value
    warn(f"{where}: input '{name}' is driven by node '{node_path(src)}' ({upstream.bl_label}), "
         f"which Strata cannot evaluate yet; using the input's own value")
    return socket.default_value


def _surface(socket, stack, material, warn, depth=0):
    src = trace(socket, stack)
    if src.output is None:
        return _Closure()  # nothing plugged in: black, as in Cycles
    node = src.node
    kind = node.bl_idname
    where = f"material '{material.name}', node '{node_path(src)}'"

    def value(name):
        return input_value(node, name, src.stack, where, warn)

    if depth > 64:
        warn(f"{where}: shader nesting too deep; using grey diffuse")
        return _Closure(DEFAULT_BASE_COLOR)
    if kind == 'ShaderNodeBsdfDiffuse':
        if float(value("Roughness")) > 0.0:
            warn(f"{where}: Diffuse BSDF roughness is not supported yet; rendering it as Lambertian")
        return _Closure(rgb(value("Color")))
    if kind == 'ShaderNodeEmission':
        strength = float(value("Strength"))
        return _Closure(_BLACK, [c * strength for c in rgb(value("Color"))])
    if kind == 'ShaderNodeBsdfPrincipled':
        strength = float(value("Emission Strength"))
        return _Closure(rgb(value("Base Color")),
                        [c * strength for c in rgb(value("Emission"))])
    if kind == 'ShaderNodeAddShader':
        return (_surface(node.inputs[0], src.stack, material, warn, depth + 1) +
                _surface(node.inputs[1], src.stack, material, warn, depth + 1))
    if kind == 'ShaderNodeMixShader':
        fac = min(max(float(value("Fac")), 0.0), 1.0)
        a = _surface(node.inputs[1], src.stack, material, warn, depth + 1)
        b = _surface(node.inputs[2], src.stack, material, warn, depth + 1)
        return a.scaled(1.0 - fac) + b.scaled(fac)
    warn(f"{where}: shader node '{node.bl_label}' is not supported yet; using grey diffuse")
    return _Closure(DEFAULT_BASE_COLOR)


def translate(material, warn):
    """(base_color, emission) of a Blender material; None gives the default grey."""
    if material is None:
        return DEFAULT_BASE_COLOR, _BLACK
    if not material.use_nodes or material.node_tree is None:
        return rgb(material.diffuse_color), _BLACK
    output = active_output(material.node_tree, 'ShaderNodeOutputMaterial')
    if output is None:
        warn(f"material '{material.name}': no active Material Output node; using grey diffuse")
        return DEFAULT_BASE_COLOR, _BLACK
    closure = _surface(output.inputs["Surface"], (), material, warn)
    base, emission = closure.base, closure.emission
    if min(base) < 0.0 or min(emission) < 0.0:
        warn(f"material '{material.name}': negative colour or strength clamped to 0")
        base = tuple(max(c, 0.0) for c in base)
        emission = tuple(max(c, 0.0) for c in emission)
    return base, emission


class MaterialTable:
    """Global material ids: one core material per Blender material (keyed by the
    material's address), plus the default grey made on first use."""

    def __init__(self, scene_desc, warn):
        self._scene = scene_desc
        self._warn = warn
        self._ids = {}
        self._default = None

    def default_id(self):
        if self._default is None:
            self._default = self._scene.add_material(DEFAULT_NAME, base_color=DEFAULT_BASE_COLOR)
        return self._default

    def id_of(self, material):
        if material is None:
            return self.default_id()
        key = material.as_pointer()
        index = self._ids.get(key)
        if index is None:
            base, emission = translate(material, self._warn)
            try:
                index = self._scene.add_material(material.name, base_color=base, emission=emission)
            except (TypeError, ValueError) as exc:
                self._warn(f"{exc}; using the default material")
                index = self.default_id()
            self._ids[key] = index
        return index
