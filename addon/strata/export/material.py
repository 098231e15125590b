"""Material export: each Blender material becomes a list of BSDF closures (one per
BSDF node, weighted by the Mix Shader factors above it) plus emitted radiance,
as `SceneDesc.add_material(closures=...)` takes them.

The surface shader is read from the active Material Output (target ALL or CYCLES)
through reroutes, muted links and nodes, and node groups. Understood: Diffuse,
Glossy, Anisotropic, Glass, Refraction, Translucent and Principled BSDF with their
Blender 3.4 inputs, Emission, Add and Mix Shader (both linear in the closures, so
folding them into weights is exact). An input driven by a node Strata cannot
evaluate yet (textures, maths) uses the input's own value, with a warning; an
unknown shader node gives a warning and grey diffuse. Normal inputs and Principled
Alpha, subsurface radius and clearcoat normal are not used yet (a warning when
they would change the result)."""
from .common import rgb
from .nodes import active_output, node_path, trace

DEFAULT_BASE_COLOR = (0.8, 0.8, 0.8)
DEFAULT_NAME = "Strata Default"
_BLACK = (0.0, 0.0, 0.0)
_WHITE = (1.0, 1.0, 1.0)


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


class _Surface:
    """The closures and emission a shader sub-tree contributes."""

    __slots__ = ("closures", "emission")

    def __init__(self, closures=(), emission=_BLACK):
        self.closures = list(closures)
        self.emission = tuple(emission)

    def __add__(self, other):
        return _Surface(self.closures + other.closures,
                        [a + b for a, b in zip(self.emission, other.emission)])

    def scaled(self, s):
        closures = []
        for c in self.closures:
            c = dict(c)
            c["weight"] = tuple(w * s for w in c["weight"])
            closures.append(c)
        return _Surface(closures, [e * s for e in self.emission])


def _clamp(x, lo, hi):
    return min(max(float(x), lo), hi)


def _closure(kind, **fields):
    fields["type"] = kind
    fields.setdefault("weight", _WHITE)
    return fields


def _bsdf(node, value, where, warn):
    """The closure dict of a BSDF node, or None when the node is not a BSDF Strata
    knows."""
    kind = node.bl_idname
    if node.inputs.get("Normal") is not None and node.inputs["Normal"].is_linked:
        warn(f"{where}: normal and bump inputs are not supported yet; using the surface normal")
    if kind == 'ShaderNodeBsdfDiffuse':
        return _closure("DIFFUSE", color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0))
    if kind == 'ShaderNodeBsdfGlossy':
        return _closure("GLOSSY", color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0),
                        distribution=node.distribution)
    if kind == 'ShaderNodeBsdfAnisotropic':
        return _closure("GLOSSY", color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0),
                        anisotropic=_clamp(value("Anisotropy"), -1.0, 1.0),
                        anisotropic_rotation=float(value("Rotation")),
                        distribution=node.distribution)
    if kind in {'ShaderNodeBsdfGlass', 'ShaderNodeBsdfRefraction'}:
        return _closure("GLASS" if kind == 'ShaderNodeBsdfGlass' else "REFRACTION",
                        color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0),
                        ior=_clamp(value("IOR"), 0.0, 1000.0), distribution=node.distribution)
    if kind == 'ShaderNodeBsdfTranslucent':
        return _closure("TRANSLUCENT", color=rgb(value("Color")))
    if kind == 'ShaderNodeBsdfPrincipled':
        if float(value("Alpha")) < 1.0:
            warn(f"{where}: Principled BSDF alpha is not supported yet; rendering it opaque")
        return _closure(
            "PRINCIPLED", color=rgb(value("Base Color")), distribution=node.distribution,
            subsurface=_clamp(value("Subsurface"), 0.0, 1.0),
            subsurface_color=rgb(value("Subsurface Color")),
            metallic=_clamp(value("Metallic"), 0.0, 1.0),
            specular=max(float(value("Specular")), 0.0),
            specular_tint=_clamp(value("Specular Tint"), 0.0, 1.0),
            roughness=_clamp(value("Roughness"), 0.0, 1.0),
            anisotropic=_clamp(value("Anisotropic"), -1.0, 1.0),
            anisotropic_rotation=float(value("Anisotropic Rotation")),
            sheen=max(float(value("Sheen")), 0.0),
            sheen_tint=_clamp(value("Sheen Tint"), 0.0, 1.0),
            clearcoat=max(float(value("Clearcoat")), 0.0),
            clearcoat_roughness=_clamp(value("Clearcoat Roughness"), 0.0, 1.0),
            ior=_clamp(value("IOR"), 0.0, 1000.0),
            transmission=_clamp(value("Transmission"), 0.0, 1.0),
            transmission_roughness=_clamp(value("Transmission Roughness"), 0.0, 1.0))
    return None


def _surface(socket, stack, material, warn, depth=0):
    src = trace(socket, stack)
    if src.output is None:
        return _Surface()  # nothing plugged in: black, as in Cycles
    node = src.node
    kind = node.bl_idname
    where = f"material '{material.name}', node '{node_path(src)}'"

    def value(name):
        return input_value(node, name, src.stack, where, warn)

    if depth > 64:
        warn(f"{where}: shader nesting too deep; using grey diffuse")
        return _Surface([_closure("DIFFUSE", color=DEFAULT_BASE_COLOR, roughness=0.0)])
    if kind == 'ShaderNodeEmission':
        strength = float(value("Strength"))
        return _Surface((), [c * strength for c in rgb(value("Color"))])
    if kind == 'ShaderNodeAddShader':
        return (_surface(node.inputs[0], src.stack, material, warn, depth + 1) +
                _surface(node.inputs[1], src.stack, material, warn, depth + 1))
    if kind == 'ShaderNodeMixShader':
        fac = _clamp(value("Fac"), 0.0, 1.0)
        a = _surface(node.inputs[1], src.stack, material, warn, depth + 1)
        b = _surface(node.inputs[2], src.stack, material, warn, depth + 1)
        return a.scaled(1.0 - fac) + b.scaled(fac)
    closure = _bsdf(node, value, where, warn)
    if closure is not None:
        emission = _BLACK
        if kind == 'ShaderNodeBsdfPrincipled':
            strength = float(value("Emission Strength"))
            emission = [c * strength for c in rgb(value("Emission"))]
        return _Surface([closure], emission)
    warn(f"{where}: shader node '{node.bl_label}' is not supported yet; using grey diffuse")
    return _Surface([_closure("DIFFUSE", color=DEFAULT_BASE_COLOR, roughness=0.0)])


def _approximate_base_color(closures):
    """A diffuse colour standing for the closures where a single colour is needed
    (the core's base_color, used when it gets no closures)."""
    total = [0.0, 0.0, 0.0]
    for c in closures:
        for i in range(3):
            total[i] += c["weight"][i] * c.get("color", DEFAULT_BASE_COLOR)[i]
    return tuple(max(t, 0.0) for t in total)


def translate(material, warn):
    """(closures, emission, base_color) of a Blender material; None: default grey."""
    if material is None:
        return None, _BLACK, DEFAULT_BASE_COLOR
    if not material.use_nodes or material.node_tree is None:
        return None, _BLACK, rgb(material.diffuse_color)
    output = active_output(material.node_tree, 'ShaderNodeOutputMaterial')
    if output is None:
        warn(f"material '{material.name}': no active Material Output node; using grey diffuse")
        return None, _BLACK, DEFAULT_BASE_COLOR
    surface = _surface(output.inputs["Surface"], (), material, warn)
    closures = surface.closures
    emission = surface.emission
    negative = min(emission) < 0.0 or any(
        min(c["weight"]) < 0.0 or min(c.get("color", _WHITE)) < 0.0 for c in closures)
    if negative:
        warn(f"material '{material.name}': negative colour or strength clamped to 0")
        emission = tuple(max(e, 0.0) for e in emission)
        for c in closures:
            c["weight"] = tuple(max(w, 0.0) for w in c["weight"])
            for key in ("color", "subsurface_color"):
                if key in c:
                    c[key] = tuple(max(v, 0.0) for v in c[key])
    # Closures with zero weight (a Mix factor of 0 or 1) cost time for nothing.
    closures = [c for c in closures if max(c["weight"]) > 0.0]
    base = _approximate_base_color(closures) if closures else _BLACK
    # An empty closure list means "Lambertian of base_color" to the core, so a
    # surface without BSDFs (pure emission, or nothing plugged in) is black diffuse.
    return closures or None, emission, base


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
            closures, emission, base = translate(material, self._warn)
            try:
                index = self._scene.add_material(material.name, base_color=base, emission=emission,
                                                 closures=closures,
                                                 pass_index=int(material.pass_index))
            except (TypeError, ValueError) as exc:
                self._warn(f"{exc}; using the default material")
                index = self.default_id()
            self._ids[key] = index
        return index
