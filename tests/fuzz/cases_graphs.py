"""Shader node graphs (add_material_graph): random graphs from the fixed seed, of every
node family with random settings, values over the whole float range (NaN and Inf
among them), links to missing nodes and outputs, cycles and self-links, ramps and
curves of any length, shader sockets fed values and values fed shaders. A graph the
bindings refuse raises; any other must render finite."""
import math

import numpy as np

from fuzz_support import IDENTITY, QUAD_POSITIONS, QUAD_TRIANGLES, case, render_both_kernels, rng_for, translation

RANDOM_GRAPHS = 60

# Node types with the enum settings (and values) the random graphs draw from.
NODES = {
    "ShaderNodeMath": {"operation": ["ADD", "DIVIDE", "POWER", "LOGARITHM", "SQRT", "MODULO", "WRAP", "PINGPONG",
                                     "ARCSINE", "TANGENT", "SMOOTH_MIN", "COMPARE", "MADE_UP"]},
    "ShaderNodeVectorMath": {"operation": ["NORMALIZE", "REFRACT", "FACEFORWARD", "DIVIDE", "PROJECT", "WRAP"]},
    "ShaderNodeMix": {"data_type": ["FLOAT", "VECTOR", "RGBA"], "blend_type": ["MIX", "DIVIDE", "DODGE", "BURN", "HUE"]},
    "ShaderNodeMixRGB": {"blend_type": ["MIX", "DIVIDE", "SOFT_LIGHT", "LINEAR_LIGHT"]},
    "ShaderNodeMapRange": {"interpolation_type": ["LINEAR", "STEPPED", "SMOOTHSTEP"], "data_type": ["FLOAT", "FLOAT_VECTOR"]},
    "ShaderNodeClamp": {"clamp_type": ["MINMAX", "RANGE"]},
    "ShaderNodeValToRGB": {"color_ramp.interpolation": ["LINEAR", "CONSTANT", "B_SPLINE"]},
    "ShaderNodeRGBCurve": {},
    "ShaderNodeFloatCurve": {},
    "ShaderNodeHueSaturation": {},
    "ShaderNodeGamma": {},
    "ShaderNodeBlackbody": {},
    "ShaderNodeWavelength": {},
    "ShaderNodeSeparateColor": {"mode": ["RGB", "HSV", "HSL"]},
    "ShaderNodeSeparateXYZ": {},
    "ShaderNodeCombineXYZ": {},
    "ShaderNodeTexNoise": {"noise_dimensions": ["1D", "2D", "3D", "4D", "5D"]},
    "ShaderNodeTexVoronoi": {"voronoi_dimensions": ["1D", "3D", "4D"], "feature": ["F1", "SMOOTH_F1", "N_SPHERE_RADIUS"],
                             "distance": ["EUCLIDEAN", "MINKOWSKI"]},
    "ShaderNodeTexMusgrave": {"musgrave_type": ["FBM", "HYBRID_MULTIFRACTAL", "RIDGED_MULTIFRACTAL"]},
    "ShaderNodeTexWave": {"wave_type": ["BANDS", "RINGS"], "wave_profile": ["SIN", "SAW", "TRI"]},
    "ShaderNodeTexBrick": {}, "ShaderNodeTexChecker": {}, "ShaderNodeTexMagic": {},
    "ShaderNodeTexGradient": {"gradient_type": ["LINEAR", "SPHERICAL", "RADIAL"]},
    "ShaderNodeTexWhiteNoise": {"noise_dimensions": ["1D", "4D"]},
    "ShaderNodeTexImage": {"projection": ["FLAT", "SPHERE", "BOX"]},
    "ShaderNodeMapping": {"vector_type": ["POINT", "NORMAL"]},
    "ShaderNodeVectorRotate": {"rotation_type": ["AXIS_ANGLE", "EULER_XYZ"]},
    "ShaderNodeBump": {}, "ShaderNodeNormalMap": {"space": ["TANGENT", "OBJECT"]},
    "ShaderNodeTexCoord": {}, "ShaderNodeNewGeometry": {}, "ShaderNodeLightPath": {}, "ShaderNodeLayerWeight": {},
    "ShaderNodeFresnel": {}, "ShaderNodeObjectInfo": {}, "ShaderNodeWireframe": {"use_pixel_size": [0, 1]},
    "ShaderNodeBsdfPrincipled": {"distribution": ["GGX", "MULTI_GGX"]}, "ShaderNodeBsdfGlossy": {},
    "ShaderNodeBsdfGlass": {}, "ShaderNodeMixShader": {}, "ShaderNodeAddShader": {}, "ShaderNodeEmission": {},
    "ShaderNodeBsdfTransparent": {}, "ShaderNodeHoldout": {}, "ShaderNodeMadeUp": {},
}
# Socket identifiers the nodes read (a random subset is given; the rest fall back).
INPUTS = ["Value", "Value_001", "Value_002", "Vector", "Vector_001", "Fac", "Factor_Float", "A_Float", "B_Float",
          "A_Color", "B_Color", "Color", "Color1", "Color2", "Scale", "Detail", "Roughness", "Distortion", "W",
          "Height", "Strength", "Distance", "Normal", "Base Color", "Alpha", "Emission", "Emission Strength",
          "Metallic", "IOR", "Transmission", "Shader", "Shader_001", "Temperature", "Wavelength", "Min", "Max",
          "From Min", "From Max", "To Min", "To Max", "Steps", "Angle", "Rotation", "Randomness", "Exponent",
          "Location", "Blend", "Gamma", "Hue", "Saturation"]
OUTPUTS = ["Value", "Vector", "Color", "Fac", "Result", "Result_Float", "Result_Color", "Distance", "Normal",
           "BSDF", "Shader", "Emission", "UV", "Generated", "Object", "Position", "Is Camera Ray", "Random", "X"]
SOCKET_TYPES = ["VALUE", "VECTOR", "RGBA", "SHADER", "INT", "BOOLEAN", "STRING"]
BAD_VALUES = [math.nan, math.inf, -math.inf, 1e38, -1e38, 5e-324, -0.0, 0.0, 1.0, -1.0, 1e-30]


def random_value(rng):
    if rng.random() < 0.3:
        return [float(rng.choice(BAD_VALUES)) for _ in range(int(rng.integers(1, 5)))]
    return [float(x) for x in rng.normal(size=int(rng.integers(1, 5))) * 10.0 ** rng.uniform(-3, 3)]


def random_node(rng, count):
    kind = str(rng.choice(list(NODES)))
    node = {"type": kind, "name": f"{kind}.{int(rng.integers(100))}", "strings": {}, "numbers": {}, "arrays": {},
            "inputs": [], "outputs": []}
    for key, values in NODES[kind].items():
        value = values[int(rng.integers(len(values)))]
        (node["numbers"] if isinstance(value, int) else node["strings"])[key] = value
    if kind in ("ShaderNodeValToRGB", "ShaderNodeRGBCurve", "ShaderNodeFloatCurve"):
        key = "color_ramp.table" if kind == "ShaderNodeValToRGB" else "mapping.table"
        node["arrays"][key] = [float(x) for x in rng.normal(size=int(rng.choice([0, 1, 3, 4, 255, 1024, 768])))]
        node["numbers"]["mapping.min_x"] = float(rng.choice(BAD_VALUES))
        node["numbers"]["mapping.max_x"] = float(rng.choice(BAD_VALUES))
    if kind == "ShaderNodeTexImage":
        node["numbers"]["image"] = float(rng.choice([-1, 0, 5, 1e10, math.nan]))
    if rng.random() < 0.2:
        node["arrays"]["texture_mapping.scale"] = [float(rng.choice(BAD_VALUES))] * int(rng.integers(0, 4))
    for sid in rng.choice(INPUTS, size=int(rng.integers(0, 8)), replace=False):
        socket = {"id": str(sid), "type": str(rng.choice(SOCKET_TYPES))}
        if rng.random() < 0.5 and count > 0:
            socket["from_node"] = int(rng.integers(0, count))
            socket["from_output"] = str(rng.choice(OUTPUTS))
        else:
            socket["value"] = random_value(rng)
        node["inputs"].append(socket)
    for oid in rng.choice(OUTPUTS, size=int(rng.integers(0, 5)), replace=False):
        node["outputs"].append({"id": str(oid), "type": str(rng.choice(SOCKET_TYPES)), "value": random_value(rng)})
    return node


def random_graph(rng):
    count = int(rng.integers(2, 24))
    nodes = [random_node(rng, count) for _ in range(count)]
    nodes[0] = {"type": "ShaderNodeOutputMaterial", "name": "Output",
                "inputs": [{"id": "Surface", "type": "SHADER", "from_node": int(rng.integers(1, count)),
                            "from_output": str(rng.choice(OUTPUTS))},
                           {"id": "Displacement", "type": "VECTOR", "from_node": int(rng.integers(0, count)),
                            "from_output": str(rng.choice(OUTPUTS))}],
                "outputs": []}
    return {"nodes": nodes, "output": 0}


def render_graph(core, seed_name):
    graph = random_graph(rng_for(seed_name))
    scene = core.SceneDesc()
    material, _warnings, _needs = scene.add_material_graph("Fuzzed", graph)
    uvs = QUAD_POSITIONS[QUAD_TRIANGLES.reshape(-1), :2].reshape(-1, 3, 2) * 0.5 + 0.5
    mesh = scene.add_mesh("quad", QUAD_POSITIONS, QUAD_TRIANGLES, corner_uvs=uvs)
    scene.add_instance("Quad", mesh, IDENTITY, [material])
    scene.add_instance("Back", mesh, translation(0.0, 0.0, -1.0), [material])
    scene.add_light("Lamp", "POINT", translation(0.3, 0.0, 2.0), (200.0,) * 3, radius=0.1)
    scene.set_camera(projection="PERSP", matrix=translation(0.0, 0.0, 5.0), half_width=0.15,
                     half_height=0.15, clip_start=0.1, clip_end=100.0)
    scene.set_world(background=(0.1, 0.1, 0.1))
    render_both_kernels(core, scene)


def render_structure(core, graph):
    core.SceneDesc().add_material_graph("Fuzzed", graph)


def cases():
    for k in range(RANDOM_GRAPHS):
        yield case(f"graph/random/{k}", render_graph, seed_name=f"graph/random/{k}")
    structures = {"not_dict": [], "no_nodes": {"output": 0}, "output_out_of_range": {"nodes": [], "output": 3},
                  "node_not_dict": {"nodes": [5], "output": 0}, "inputs_not_list": {"nodes": [{"inputs": 3}], "output": 0},
                  "link_negative": {"nodes": [{"type": "ShaderNodeOutputMaterial", "inputs": [
                      {"id": "Surface", "from_node": -1, "from_output": "BSDF"}]}], "output": 0},
                  "self_link": {"nodes": [{"type": "ShaderNodeOutputMaterial", "inputs": [
                      {"id": "Surface", "from_node": 0, "from_output": "Surface"}]}], "output": 0},
                  "value_five": {"nodes": [{"type": "ShaderNodeValue", "outputs": [
                      {"id": "Value", "value": [1, 2, 3, 4, 5]}]}], "output": 0},
                  "value_str": {"nodes": [{"type": "ShaderNodeValue", "outputs": [{"id": "Value", "value": "x"}]}],
                                "output": 0}}
    for label, graph in structures.items():
        yield case(f"graph/structure/{label}", render_structure, graph=graph)
