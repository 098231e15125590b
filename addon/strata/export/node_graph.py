"""A shader node tree serialised as the core's compiler takes it (ShaderGraphDesc): the
nodes reached from an output node, each with its type, its properties, its unlinked
input values and its links, after node groups were flattened and reroutes and muted
nodes resolved (export/nodes.py). It says only what Blender has; what the nodes
compute is the core's business.

Properties are read generically from each node's RNA: enums, strings, numbers and
booleans as they are; a Color Ramp and a curve mapping as the tables Blender's own
evaluation gives (256 entries, as Cycles samples them); an image as the index the
`image_index` callback returns, with the image properties the core needs; an object
as its world matrix."""
import struct

import bpy

from .nodes import node_path, trace

# Cycles samples ramps and curves into tables of this many entries.
TABLE_SIZE = 256

_BASE_PROPERTIES = None


def _base_properties():
    """Properties every shader node has (name, location, ...): not settings."""
    global _BASE_PROPERTIES
    if _BASE_PROPERTIES is None:
        _BASE_PROPERTIES = {p.identifier for p in bpy.types.ShaderNode.bl_rna.properties}
        _BASE_PROPERTIES |= {"rna_type", "inputs", "outputs", "internal_links", "node_tree", "interface"}
    return _BASE_PROPERTIES


def _socket_value(socket):
    value = getattr(socket, "default_value", None)
    if value is None:
        return 0.0
    try:
        return [float(x) for x in value]
    except TypeError:
        return float(value)


def _ramp(ramp, out):
    out["strings"]["color_ramp.interpolation"] = ramp.interpolation
    out["strings"]["color_ramp.color_mode"] = ramp.color_mode
    out["strings"]["color_ramp.hue_interpolation"] = ramp.hue_interpolation
    table = []
    for i in range(TABLE_SIZE):
        table.extend(ramp.evaluate(i / (TABLE_SIZE - 1)))
    out["arrays"]["color_ramp.table"] = table
    stops = []
    for e in ramp.elements:
        stops.extend([e.position, *e.color])
    out["arrays"]["color_ramp.elements"] = stops


def _f32(x):
    """x rounded to a 32-bit float, as Cycles' sync computes the curves' sample points."""
    return struct.unpack("f", struct.pack("f", x))[0]


def _curve_mapping(key, mapping, out):
    """The curves sampled as Cycles' sync samples them: over the x range of all the
    curves' points, each colour curve through the combined curve (the 4th) when there
    is one. Cycles looks a colour up at (x - min_x) / (max_x - min_x) in the table, and
    extrapolates beyond it along the table's end slopes."""
    mapping.initialize()
    mapping.update()
    curves = list(mapping.curves)
    ends = [(c.points[0].location[0], c.points[len(c.points) - 1].location[0]) for c in curves if len(c.points)]
    min_x = min((e[0] for e in ends), default=0.0)
    max_x = max((e[1] for e in ends), default=1.0)
    table = []
    range_x = _f32(max_x - min_x)
    for i in range(TABLE_SIZE):
        # In 32-bit floats: the extrapolation beyond the table magnifies its last bits.
        t = _f32(min_x + _f32(_f32(i / (TABLE_SIZE - 1)) * range_x))
        if len(curves) == 4:
            ti = mapping.evaluate(curves[3], t)
            table.extend(mapping.evaluate(c, ti) for c in curves[:3])
        else:
            table.extend(mapping.evaluate(c, t) for c in curves)
    out["arrays"][key + ".table"] = table
    out["numbers"][key + ".min_x"] = min_x
    out["numbers"][key + ".max_x"] = max_x
    out["numbers"][key + ".curves"] = len(curves)
    out["numbers"][key + ".use_clip"] = bool(mapping.use_clip)
    out["strings"][key + ".extend"] = mapping.extend
    out["arrays"][key + ".black_level"] = list(mapping.black_level)
    out["arrays"][key + ".white_level"] = list(mapping.white_level)


def _image(key, image, node, image_index, out):
    out["numbers"][key] = image_index(node)
    if image is None:
        return
    out["strings"][key + ".alpha_mode"] = image.alpha_mode
    out["numbers"][key + ".is_data"] = bool(image.colorspace_settings.is_data)
    out["strings"][key + ".colorspace"] = image.colorspace_settings.name


def _tex_mapping(key, m, record):
    """A texture node's own (hidden) mapping, which Cycles applies before the texture."""
    record["arrays"][key + ".translation"] = list(m.translation)
    record["arrays"][key + ".rotation"] = list(m.rotation)
    record["arrays"][key + ".scale"] = list(m.scale)
    record["arrays"][key + ".min"] = list(m.min)
    record["arrays"][key + ".max"] = list(m.max)
    record["numbers"][key + ".use_min"] = bool(m.use_min)
    record["numbers"][key + ".use_max"] = bool(m.use_max)
    record["strings"][key + ".vector_type"] = m.vector_type
    for axis in ("mapping_x", "mapping_y", "mapping_z"):
        record["strings"][key + "." + axis] = getattr(m, axis)


def _properties(node, image_index, out):
    base = _base_properties()
    for p in node.bl_rna.properties:
        key = p.identifier
        if key in base:
            continue
        value = getattr(node, key, None)
        if p.type == 'ENUM':
            if p.is_enum_flag:
                out["strings"][key] = ",".join(sorted(value))
            else:
                out["strings"][key] = value
        elif p.type == 'STRING':
            out["strings"][key] = value
        elif p.type in {'BOOLEAN', 'INT', 'FLOAT'}:
            if getattr(p, "array_length", 0):
                out["arrays"][key] = [float(x) for x in value]
            else:
                out["numbers"][key] = float(value)
        elif p.type == 'POINTER' and value is not None:
            if isinstance(value, bpy.types.ColorRamp):
                _ramp(value, out)
            elif isinstance(value, bpy.types.CurveMapping):
                _curve_mapping(key, value, out)
            elif isinstance(value, bpy.types.Image):
                _image(key, value, node, image_index, out)
            elif isinstance(value, bpy.types.Object):
                out["arrays"][key + ".matrix_world"] = [x for row in value.matrix_world for x in row]
            elif isinstance(value, bpy.types.TexMapping):
                _tex_mapping(key, value, record=out)
            elif isinstance(value, bpy.types.ImageUser):
                out["numbers"][key + ".frame_current"] = float(value.frame_current)
        elif p.type == 'POINTER' and key == "image":
            _image(key, None, node, image_index, out)


def serialize(output_node, image_index=None):
    """The graph reached from `output_node` as a dict (bindings/shader_graph_bindings.h).
    `image_index(node)` gives the core's texture index of an Image or Environment
    Texture node's image (None: -1)."""
    image_index = image_index or (lambda node: -1)
    nodes = []
    index = {}
    work = []

    def index_of(node, stack):
        key = (tuple(g.as_pointer() for g in stack), node.as_pointer())
        i = index.get(key)
        if i is None:
            i = index[key] = len(nodes)
            nodes.append(None)
            work.append((i, node, stack))
        return i

    index_of(output_node, ())
    while work:
        i, node, stack = work.pop()
        record = {"type": node.bl_idname, "name": node_path(node, stack),
                  "strings": {}, "numbers": {}, "arrays": {}, "inputs": [], "outputs": []}
        _properties(node, image_index, record)
        for socket in node.inputs:
            if not socket.enabled:
                continue
            src = trace(socket, stack)
            entry = {"id": socket.identifier, "type": socket.type}
            if src.output is None:
                constant = src.constant_socket
                entry["type"] = constant.type if constant.type != 'CUSTOM' else socket.type
                entry["value"] = _socket_value(constant)
            else:
                entry["from_node"] = index_of(src.node, src.stack)
                entry["from_output"] = src.output.identifier
            record["inputs"].append(entry)
        for socket in node.outputs:
            record["outputs"].append({"id": socket.identifier, "type": socket.type,
                                      "value": _socket_value(socket)})
        nodes[i] = record
    return {"nodes": nodes, "output": 0}
