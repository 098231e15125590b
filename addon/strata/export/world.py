"""World export: the background radiance. With nodes, the Background (or Emission)
shader plugged into the active World Output (target ALL or CYCLES), Color x
Strength, through reroutes, muted nodes and groups, Add/Mix Shader combined
linearly. Without nodes, `world.color`. Anything else (sky and environment textures
for now) gives a warning and falls back to `world.color`; no world renders black."""
from .common import rgb
from .material import input_value
from .nodes import active_output, node_path, trace

_BLACK = (0.0, 0.0, 0.0)


def _background(socket, stack, world, warn, depth=0):
    src = trace(socket, stack)
    if src.output is None:
        return _BLACK
    node = src.node
    where = f"world '{world.name}', node '{node_path(src)}'"

    def value(name):
        return input_value(node, name, src.stack, where, warn)

    if depth > 64:
        warn(f"{where}: shader nesting too deep; using the world colour")
        return rgb(world.color)
    if node.bl_idname in {'ShaderNodeBackground', 'ShaderNodeEmission'}:
        strength = float(value("Strength"))
        return tuple(c * strength for c in rgb(value("Color")))
    if node.bl_idname == 'ShaderNodeAddShader':
        a = _background(node.inputs[0], src.stack, world, warn, depth + 1)
        b = _background(node.inputs[1], src.stack, world, warn, depth + 1)
        return tuple(x + y for x, y in zip(a, b))
    if node.bl_idname == 'ShaderNodeMixShader':
        fac = min(max(float(value("Fac")), 0.0), 1.0)
        a = _background(node.inputs[1], src.stack, world, warn, depth + 1)
        b = _background(node.inputs[2], src.stack, world, warn, depth + 1)
        return tuple((1.0 - fac) * x + fac * y for x, y in zip(a, b))
    warn(f"{where}: world shader '{node.bl_label}' is not supported yet; "
         f"using the world's viewport colour")
    return rgb(world.color)


def background(world, warn):
    """The background radiance (r, g, b) of `world` (None: black)."""
    if world is None:
        return _BLACK
    if not world.use_nodes or world.node_tree is None:
        return rgb(world.color)
    output = active_output(world.node_tree, 'ShaderNodeOutputWorld')
    if output is None:
        warn(f"world '{world.name}': no active World Output node; the background is black")
        return _BLACK
    color = _background(output.inputs["Surface"], (), world, warn)
    if min(color) < 0.0:
        warn(f"world '{world.name}': negative background clamped to 0")
        color = tuple(max(c, 0.0) for c in color)
    return color


def export_world(scene_desc, world, warn):
    scene_desc.set_world(background=background(world, warn))
