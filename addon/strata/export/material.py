"""Material export: each Blender material becomes a list of BSDF closures (one per
BSDF node, weighted by the Mix Shader factors above it) plus emitted radiance,
as `SceneDesc.add_material(closures=...)` takes them.

The surface shader is read from the active Material Output (target ALL or CYCLES)
through reroutes, muted links and nodes, and node groups. Understood: Diffuse,
Glossy, Anisotropic, Glass, Refraction, Translucent and Principled BSDF with their
Blender 3.4 inputs, Emission, Add and Mix Shader (both linear in the closures, so
folding them into weights is exact). Inputs may be constants folded at export
(RGB, Value, Math, Mix: export/constants.py) or, for the colour and scalar inputs of
a BSDF, an Image Texture node (a texture binding evaluated per shading point, read
at the UV map its Vector input names). A Normal Map node (tangent, object or world
space, strength) fed by an Image Texture on a BSDF's Normal input becomes the
material's normal map. An anisotropic BSDF's Tangent input, unlinked or from a
Tangent node (radial X/Y/Z, UV map), becomes the material's tangent. Anything else Strata cannot evaluate uses the input's own
value, with a warning; an unknown shader node gives a warning and grey diffuse.
A Transparent BSDF, and Principled Alpha below 1 (mixed with one, as Cycles expands
it), let light pass straight through. A Mix Shader's Fac and Principled Alpha may come
straight from an Image Texture (its Alpha or Color): the closures' weights are then read
per shading point (a leaf or decal cut-out). Subsurface radius, bump and clearcoat normal are not
used yet (a warning when they would change the result)."""
import bpy

from . import node_graph
from .common import rgb
from .constants import fold
from .nodes import active_output, node_path, trace

DEFAULT_BASE_COLOR = (0.8, 0.8, 0.8)
DEFAULT_NAME = "Strata Default"
_BLACK = (0.0, 0.0, 0.0)
_WHITE = (1.0, 1.0, 1.0)


# BSDF input sockets that may be bound to an image texture -> closure field.
TEXTURE_INPUTS = {
    "Color": "color", "Base Color": "color", "Subsurface Color": "subsurface_color",
    "Roughness": "roughness", "Metallic": "metallic", "Specular": "specular",
    "Specular Tint": "specular_tint", "Sheen": "sheen", "Clearcoat": "clearcoat",
    "Clearcoat Roughness": "clearcoat_roughness", "Transmission": "transmission",
    "Transmission Roughness": "transmission_roughness", "Subsurface": "subsurface",
}


def _as_socket_value(value, socket):
    """A folded constant in the form the socket's default_value has."""
    if socket.type == 'RGBA':
        if isinstance(value, tuple):
            return (*value[:3], 1.0)
        return (float(value),) * 3 + (1.0,)
    if isinstance(value, tuple):
        return 0.2126 * value[0] + 0.7152 * value[1] + 0.0722 * value[2]
    return value


def input_value(node, name, stack, where, warn):
    """The value of input `name` of `node`: its own value, or a constant folded
    upstream (RGB, Value, Math, Mix). Anything else it cannot evaluate falls back to
    the socket's own value with a warning naming the node."""
    socket = node.inputs[name]
    src = trace(socket, stack)
    if src.output is None:
        return src.constant_socket.default_value
    folded = fold(src)
    if folded is not None:
        return _as_socket_value(folded, socket)
    upstream = src.node
    warn(f"{where}: input '{name}' is driven by node '{node_path(src)}' ({upstream.bl_label}), "
         f"which Strata cannot evaluate yet; using the input's own value")
    return socket.default_value


class TextureTable:
    """Core textures, one per (image, extension, interpolation), made on first use;
    and the UV maps the materials read them at."""

    def __init__(self, scene_desc, warn):
        self._scene = scene_desc
        self._warn = warn
        self._ids = {}

    def id_of(self, node, where):
        image = node.image
        key = (image.as_pointer() if image is not None else 0, node.extension, node.interpolation)
        index = self._ids.get(key)
        if index is not None:
            return index
        extension = node.extension if node.extension in {'REPEAT', 'EXTEND', 'CLIP'} else 'REPEAT'
        if extension != node.extension:
            self._warn(f"{where}: extension '{node.extension}' is not supported; using REPEAT")
        kwargs = dict(extension=extension, interpolation=node.interpolation)
        if image is None:
            # Cycles renders an Image Texture without an image in pink, as a missing file.
            self._warn(f"{where}: no image; rendering it pink")
            index = self._scene.add_texture(node.name or "Image Texture", path="<no image>", **kwargs)
        elif image.source == 'TILED':
            index = self._udim(image, kwargs)
        else:
            if image.source not in {'FILE', 'GENERATED'} or image.source == 'GENERATED' and not image.packed_file:
                self._warn(f"image '{image.name}': source '{image.source}' is not supported "
                           f"(files, tiles and packed images are); rendering it pink")
            packed = image.packed_file
            data = bytes(packed.data) if packed is not None else None
            path = bpy.path.abspath(image.filepath, library=image.library) if image.filepath else ""
            colorspace = image.colorspace_settings.name or "sRGB"
            index = self._scene.add_texture(image.name, path=path or image.name, data=data,
                                            colorspace=colorspace, **kwargs)
        self._ids[key] = index
        return index

    def _udim(self, image, kwargs):
        """A UDIM image: one texture per tile (its file from the <UDIM> or <UVTILE>
        token of the path, or its packed bytes), then the tiled texture over them."""
        colorspace = image.colorspace_settings.name or "sRGB"
        packed = {p.tile_number: p for p in image.packed_files}
        pattern = bpy.path.abspath(image.filepath, library=image.library) if image.filepath else ""
        tiles = []
        for tile in image.tiles:
            n = tile.number
            uvtile = f"u{(n - 1001) % 10 + 1}_v{(n - 1001) // 10 + 1}"
            path = pattern.replace("<UDIM>", str(n)).replace("<UVTILE>", uvtile)
            p = packed.get(n)
            data = bytes(p.packed_file.data) if p is not None and p.packed_file is not None else None
            tiles.append((n, self._scene.add_texture(f"{image.name}.{n}", path=path or f"{image.name}.{n}",
                                                     data=data, colorspace=colorspace, **kwargs)))
        if not tiles:
            self._warn(f"image '{image.name}': a tiled image without tiles; rendering it pink")
            return self._scene.add_texture(image.name, path="<no tiles>", **kwargs)
        return self._scene.add_texture(image.name, udim_tiles=tiles, **kwargs)

    @property
    def count(self):
        return len(self._ids)


def texture_output(tex_node, output):
    """The core's name for an Image Texture output: Cycles gives the colour
    premultiplied by alpha unless the node's Alpha output is used too, or the image's
    alpha is not associated with its colour (channel packed, none, or data)."""
    if output.name == "Alpha":
        return "ALPHA"
    image = tex_node.image
    straight = (tex_node.outputs["Alpha"].is_linked or image is None or
                image.alpha_mode in {'CHANNEL_PACKED', 'NONE'} or image.colorspace_settings.is_data)
    return "COLOR" if straight else "COLOR_ASSOCIATED"


def _uv_map_of(tex_node, stack, where, warn):
    """The UV map an Image Texture node reads ("" = the active render map)."""
    vector = tex_node.inputs.get("Vector")
    if vector is None:
        return ""
    src = trace(vector, stack)
    if src.output is None:
        return ""
    up = src.node
    if up.bl_idname == 'ShaderNodeUVMap':
        return up.uv_map
    if up.bl_idname == 'ShaderNodeTexCoord' and src.output.name == "UV":
        return ""
    warn(f"{where}: texture coordinates from node '{node_path(src)}' ({up.bl_label}) are not "
         f"supported yet; using the UV map")
    return ""


class _Needs:
    """What a material asks of the meshes it is on: the UV map its textures read,
    whether it needs MikkTSpace tangents (a tangent-space normal map or a UV-map
    tangent) and the texture space (radial tangents)."""

    __slots__ = ("uv_map", "tangents", "texture_space")

    def __init__(self):
        self.uv_map = None  # None: no UVs needed; "": the active render UV map
        self.tangents = False
        self.texture_space = False

    def use_uv(self, name, where, warn):
        if self.uv_map is not None and self.uv_map != name:
            warn(f"{where}: several UV maps in one material are not supported yet; "
                 f"using '{self.uv_map or 'the active render map'}'")
            return
        self.uv_map = name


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

    def textured(self, factor, emission_scale):
        """Every closure's weight times a texture factor ({'texture', 'output',
        'invert'}, read per shading point); the emission, constant in Strata, times
        `emission_scale`."""
        closures = []
        for c in self.closures:
            c = dict(c)
            c["weight_textures"] = list(c.get("weight_textures", ())) + [factor]
            closures.append(c)
        return _Surface(closures, [e * emission_scale for e in self.emission])


def _clamp(x, lo, hi):
    """x in [lo, hi]; NaN becomes lo, as Cycles' saturate (fmaxf, fminf) makes it."""
    x = float(x)
    return lo if x != x else min(max(x, lo), hi)


def _closure(kind, **fields):
    fields["type"] = kind
    fields.setdefault("weight", _WHITE)
    return fields


def _normal_map(node, stack, ctx, where):
    """The normal-map dict of a BSDF node's Normal input, or None."""
    socket = node.inputs.get("Normal")
    if socket is None:
        return None
    src = trace(socket, stack)
    if src.output is None:
        return None
    up = src.node
    if up.bl_idname != 'ShaderNodeNormalMap':
        ctx.warn(f"{where}: normal input driven by '{node_path(src)}' ({up.bl_label}) is not "
                 f"supported yet (Normal Map nodes are); using the surface normal")
        return None
    nm_where = f"material '{ctx.material.name}', node '{node_path(src)}'"
    color = trace(up.inputs["Color"], src.stack)
    if color.output is None or color.node.bl_idname != 'ShaderNodeTexImage':
        ctx.warn(f"{nm_where}: a Normal Map needs an Image Texture on its Color input; "
                 f"using the surface normal")
        return None
    space = {'TANGENT': 'TANGENT', 'OBJECT': 'OBJECT', 'WORLD': 'WORLD',
             'BLENDER_OBJECT': 'OBJECT', 'BLENDER_WORLD': 'WORLD'}[up.space]
    if up.space.startswith('BLENDER_'):
        ctx.warn(f"{nm_where}: space '{up.space}' is rendered as '{space}'")
    strength = input_value(up, "Strength", src.stack, nm_where, ctx.warn)
    tex_where = f"material '{ctx.material.name}', node '{node_path(color)}'"
    texture = ctx.textures.id_of(color.node, tex_where)
    if color.node.image is not None and color.node.image.colorspace_settings.name != 'Non-Color':
        ctx.warn(f"image '{color.node.image.name}': a normal map should be Non-Color "
                 f"(it is '{color.node.image.colorspace_settings.name}'), as Cycles expects")
    if space == 'TANGENT':
        uv = up.uv_map
        ctx.needs.use_uv(uv, nm_where, ctx.warn)
        ctx.needs.tangents = True
    else:
        ctx.needs.use_uv(_uv_map_of(color.node, color.stack, tex_where, ctx.warn), tex_where, ctx.warn)
    return dict(texture=texture, space=space, strength=max(float(strength), 0.0))


def _tangent(node, stack, ctx, where):
    """The tangent an anisotropic BSDF node follows, as Cycles 3.4 makes it: an
    unlinked Tangent input is radial around the object's Z axis from the generated
    coordinates; a Tangent node is radial around its axis or its UV map's tangent."""
    socket = node.inputs.get("Tangent")
    src = trace(socket, stack) if socket is not None else None
    if src is None or src.output is None:
        ctx.needs.texture_space = True
        return "RADIAL_Z"
    up = src.node
    if up.bl_idname == 'ShaderNodeTangent':
        if up.direction_type == 'UV_MAP':
            ctx.needs.use_uv(up.uv_map, f"material '{ctx.material.name}', node '{node_path(src)}'", ctx.warn)
            ctx.needs.tangents = True
            return "UV_MAP"
        ctx.needs.texture_space = True
        return "RADIAL_" + up.axis
    ctx.warn(f"{where}: tangent input driven by '{node_path(src)}' ({up.bl_label}) is not "
             f"supported yet (Tangent nodes are); using the radial tangent around Z")
    ctx.needs.texture_space = True
    return "RADIAL_Z"


def _bsdf(node, value, where, warn):
    """The closure dict of a BSDF node, or None when the node is not a BSDF Strata
    knows."""
    kind = node.bl_idname
    if kind == 'ShaderNodeBsdfDiffuse':
        return _closure("DIFFUSE", color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0))
    if kind == 'ShaderNodeBsdfGlossy':
        return _closure("GLOSSY", color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0),
                        distribution=node.distribution)
    if kind == 'ShaderNodeBsdfAnisotropic':
        distribution = node.distribution
        if distribution == 'ASHIKHMIN_SHIRLEY':
            warn(f"{where}: distribution Ashikhmin-Shirley is rendered as GGX")
            distribution = 'GGX'
        return _closure("ANISOTROPIC", color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0),
                        anisotropic=_clamp(value("Anisotropy"), -1.0, 1.0),
                        anisotropic_rotation=float(value("Rotation")),
                        distribution=distribution)
    if kind in {'ShaderNodeBsdfGlass', 'ShaderNodeBsdfRefraction'}:
        return _closure("GLASS" if kind == 'ShaderNodeBsdfGlass' else "REFRACTION",
                        color=rgb(value("Color")),
                        roughness=_clamp(value("Roughness"), 0.0, 1.0),
                        ior=_clamp(value("IOR"), 0.0, 1000.0), distribution=node.distribution)
    if kind == 'ShaderNodeBsdfTranslucent':
        return _closure("TRANSLUCENT", color=rgb(value("Color")))
    if kind == 'ShaderNodeBsdfTransparent':
        return _closure("TRANSPARENT", color=rgb(value("Color")))
    if kind == 'ShaderNodeHoldout':
        return _closure("HOLDOUT", color=(1.0, 1.0, 1.0))
    if kind == 'ShaderNodeBsdfPrincipled':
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


class _Context:
    """Per-material export state: the textures, what the meshes must provide, the
    normal map found so far."""

    def __init__(self, material, warn, textures):
        self.material = material
        self.warn = warn
        self.textures = textures
        self.needs = _Needs()
        self.normal_map = None
        self.tangent = None  # of its anisotropic closures
        self.normal_map_nodes = 0
        self.bsdf_nodes = 0


def _surface(socket, stack, material, warn, depth=0, ctx=None):
    src = trace(socket, stack)
    if src.output is None:
        return _Surface()  # nothing plugged in: black, as in Cycles
    node = src.node
    kind = node.bl_idname
    where = f"material '{material.name}', node '{node_path(src)}'"
    bindings = {}
    is_bsdf = kind.startswith('ShaderNodeBsdf')

    def value(name):
        if is_bsdf and ctx is not None and name in TEXTURE_INPUTS:
            tsrc = trace(node.inputs[name], src.stack)
            if tsrc.output is not None and tsrc.node.bl_idname == 'ShaderNodeTexImage':
                tex_where = f"material '{material.name}', node '{node_path(tsrc)}'"
                texture = ctx.textures.id_of(tsrc.node, tex_where)
                bindings[TEXTURE_INPUTS[name]] = dict(texture=texture, output=texture_output(tsrc.node, tsrc.output))
                ctx.needs.use_uv(_uv_map_of(tsrc.node, tsrc.stack, tex_where, warn), tex_where, warn)
                return node.inputs[name].default_value
        return input_value(node, name, src.stack, where, warn)

    def texture_factor(name):
        """A weight factor read from the Image Texture driving input `name` directly,
        or None."""
        if ctx is None:
            return None
        tsrc = trace(node.inputs[name], src.stack)
        if tsrc.output is None or tsrc.node.bl_idname != 'ShaderNodeTexImage':
            return None
        tex_where = f"material '{material.name}', node '{node_path(tsrc)}'"
        ctx.needs.use_uv(_uv_map_of(tsrc.node, tsrc.stack, tex_where, warn), tex_where, warn)
        return dict(texture=ctx.textures.id_of(tsrc.node, tex_where), output=texture_output(tsrc.node, tsrc.output))

    def mixed(a, b, factor, fallback):
        """a and b mixed by a textured factor; emission (constant) by the fallback."""
        if not all(e == 0.0 for e in a.emission + b.emission):
            warn(f"{where}: emission under a textured mix factor uses the factor's own value "
                 f"({fallback:g}); textured emission is not supported yet")
        return (a.textured(dict(factor, invert=True), 1.0 - fallback) +
                b.textured(dict(factor, invert=False), fallback))

    if depth > 64:
        warn(f"{where}: shader nesting too deep; using grey diffuse")
        return _Surface([_closure("DIFFUSE", color=DEFAULT_BASE_COLOR, roughness=0.0)])
    if kind == 'ShaderNodeEmission':
        strength = float(value("Strength"))
        return _Surface((), [c * strength for c in rgb(value("Color"))])
    if kind == 'ShaderNodeAddShader':
        return (_surface(node.inputs[0], src.stack, material, warn, depth + 1, ctx) +
                _surface(node.inputs[1], src.stack, material, warn, depth + 1, ctx))
    if kind == 'ShaderNodeMixShader':
        a = _surface(node.inputs[1], src.stack, material, warn, depth + 1, ctx)
        b = _surface(node.inputs[2], src.stack, material, warn, depth + 1, ctx)
        factor = texture_factor("Fac")
        if factor is not None:
            return mixed(a, b, factor, _clamp(node.inputs["Fac"].default_value, 0.0, 1.0))
        fac = _clamp(value("Fac"), 0.0, 1.0)
        return a.scaled(1.0 - fac) + b.scaled(fac)
    closure = _bsdf(node, value, where, warn)
    if closure is not None:
        if bindings:
            closure["textures"] = bindings
        if ctx is not None and closure.get("anisotropic", 0.0) != 0.0:
            tangent = _tangent(node, src.stack, ctx, where)
            if ctx.tangent is None:
                ctx.tangent = tangent
            elif tangent != ctx.tangent:
                warn(f"{where}: one tangent per material is supported; using the first ({ctx.tangent})")
        if ctx is not None:
            ctx.bsdf_nodes += 1
            nm = _normal_map(node, src.stack, ctx, where)
            if nm is not None:
                ctx.normal_map_nodes += 1
                if ctx.normal_map is None:
                    ctx.normal_map = nm
                elif nm != ctx.normal_map:
                    warn(f"{where}: one normal map per material is supported; using the first")
        emission = _BLACK
        if kind == 'ShaderNodeBsdfPrincipled':
            strength = float(value("Emission Strength"))
            emission = [c * strength for c in rgb(value("Emission"))]
            transparent = _Surface([_closure("TRANSPARENT", color=(1.0, 1.0, 1.0))])
            factor = texture_factor("Alpha")
            if factor is not None:  # as Cycles expands it: a mix with a Transparent BSDF by alpha
                return mixed(transparent, _Surface([closure], emission), factor,
                             _clamp(node.inputs["Alpha"].default_value, 0.0, 1.0))
            alpha = _clamp(value("Alpha"), 0.0, 1.0)
            if alpha < 1.0:  # as Cycles expands it: a mix with a Transparent BSDF by alpha
                return (_Surface([closure], emission).scaled(alpha) +
                        _Surface([_closure("TRANSPARENT", color=(1.0, 1.0, 1.0))]).scaled(1.0 - alpha))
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


class Translated:
    """A Blender material as the core takes it, plus what meshes must provide."""

    __slots__ = ("closures", "emission", "base_color", "normal_map", "needs", "tangent")

    def __init__(self, closures, emission, base_color, normal_map=None, needs=None, tangent=None):
        self.closures = closures
        self.emission = emission
        self.base_color = base_color
        self.normal_map = normal_map
        self.needs = needs or _Needs()
        self.tangent = tangent

    def __iter__(self):  # (closures, emission, base_color), as before textures
        return iter((self.closures, self.emission, self.base_color))


def translate(material, warn, textures=None):
    """A Translated of a Blender material (None: default grey). `textures` is the
    TextureTable image textures go to; without one, textures are not translated."""
    if material is None:
        return Translated(None, _BLACK, DEFAULT_BASE_COLOR)
    if not material.use_nodes or material.node_tree is None:
        return Translated(None, _BLACK, rgb(material.diffuse_color))
    output = active_output(material.node_tree, 'ShaderNodeOutputMaterial')
    if output is None:
        warn(f"material '{material.name}': no active Material Output node; using grey diffuse")
        return Translated(None, _BLACK, DEFAULT_BASE_COLOR)
    ctx = _Context(material, warn, textures) if textures is not None else None
    surface = _surface(output.inputs["Surface"], (), material, warn, 0, ctx)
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
    if ctx is None:
        return Translated(closures or None, emission, base)
    if ctx.normal_map is not None and ctx.normal_map_nodes < ctx.bsdf_nodes:
        warn(f"material '{material.name}': its normal map applies to all its BSDFs in Strata")
    return Translated(closures or None, emission, base, ctx.normal_map, ctx.needs, ctx.tangent)


class MaterialTable:
    """Global material ids: one core material per Blender material (keyed by the
    material's address), plus the default grey made on first use."""

    def __init__(self, scene_desc, warn):
        self._scene = scene_desc
        self._warn = warn
        self._ids = {}
        self._default = None
        self.textures = TextureTable(scene_desc, warn)
        self.needs = {}  # core material index -> _Needs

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
            # A graph the closure translation cannot express (its warnings say what) is
            # compiled by the core into a shading program instead.
            warnings = []
            t = translate(material, warnings.append, self.textures)
            index = self._graph_material(material) if warnings else None
            if index is not None:
                self._ids[key] = index
                return index
            for w in warnings:
                self._warn(w)
            try:
                index = self._scene.add_material(material.name, base_color=t.base_color,
                                                 emission=t.emission, closures=t.closures,
                                                 pass_index=int(material.pass_index),
                                                 normal_map=t.normal_map, tangent=t.tangent)
                self.needs[index] = t.needs
            except (TypeError, ValueError) as exc:
                self._warn(f"{exc}; using the default material")
                index = self.default_id()
            self._ids[key] = index
        return index

    def _graph_material(self, material):
        """The material compiled from its node graph by the core; None when it has no
        node tree or output to compile."""
        if not material.use_nodes or material.node_tree is None:
            return None
        output = active_output(material.node_tree, 'ShaderNodeOutputMaterial')
        if output is None:
            return None

        def image_index(node):
            if node.bl_idname != 'ShaderNodeTexImage':
                return -1
            return self.textures.id_of(node, f"material '{material.name}', node '{node.name}'")

        try:
            graph = node_graph.serialize(output, image_index)
            index, warnings, needs = self._scene.add_material_graph(material.name, graph,
                                                                    pass_index=int(material.pass_index))
        except (TypeError, ValueError, RuntimeError) as exc:
            self._warn(f"{exc}; using the default material")
            return self.default_id()
        for w in warnings:
            self._warn(w)
        mesh = _Needs()
        if needs["uv"]:
            mesh.uv_map = ""
        mesh.tangents = bool(needs["tangents"])
        mesh.texture_space = bool(needs["generated"])
        self.needs[index] = mesh
        return index

    def mesh_needs(self, material_ids, where):
        """(uv_map, tangents, texture_space) the materials `material_ids` of an object
        need of its mesh: uv_map None (no UVs needed) or a name ("" = active render map)."""
        uv_map, tangents, texture_space = None, False, False
        for index in material_ids:
            needs = self.needs.get(index)
            if needs is None:
                continue
            texture_space |= needs.texture_space
            if needs.uv_map is None:
                continue
            if uv_map is not None and needs.uv_map != uv_map:
                self._warn(f"{where}: its materials read different UV maps; using "
                           f"'{uv_map or 'the active render map'}'")
                continue
            uv_map = needs.uv_map
            tangents |= needs.tangents
        return uv_map, tangents, texture_space
