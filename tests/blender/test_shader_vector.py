"""Vector nodes against Cycles at 10 000 points (shader_oracle.py): Mapping (every type),
Vector Rotate (every type, inverted or not), Vector Transform (every type between world,
object and camera), Normal (both outputs), Normal Map (every space, strengths) and Bump
(Cycles' three-tap evaluation of heights from UV, object and generated coordinates, with
Strength, Distance, Invert and the Normal input varied), Displacement and Vector
Displacement, and a material's Displacement in Cycles 3.4's default Bump Only mode, on a plane rotated, scaled
non-uniformly and moved, seen by a camera."""
import math
import os
import sys

import bpy
from mathutils import Euler, Matrix, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shader_oracle as so  # noqa: E402

PLANE = (Matrix.Translation((0.3, -0.2, 0.5)) @ Euler((0.4, 0.25, 0.7)).to_matrix().to_4x4()
         @ Matrix.Diagonal((1.5, 0.8, 1.3, 1.0)))


def add_camera(target):
    """A perspective camera looking at the plane's centre from its front, off axis."""
    for o in list(bpy.data.objects):
        if o.type == 'CAMERA':
            bpy.data.objects.remove(o, do_unlink=True)
    cam = bpy.data.objects.new("OracleCamera", bpy.data.cameras.new("OracleCamera"))
    bpy.context.scene.collection.objects.link(cam)
    normal = (target.to_3x3().inverted().transposed() @ Vector((0, 0, 1))).normalized()
    centre = target.translation
    cam.location = centre + 4.0 * normal + Vector((0.6, -0.4, 0.3))
    cam.rotation_euler = (centre - cam.location).to_track_quat('-Z', 'Y').to_euler()
    bpy.context.scene.camera = cam
    bpy.context.view_layer.update()
    return cam


class Bench:
    """One plane and camera, their points computed once; each node baked once."""

    def __init__(self, matrix=PLANE):
        self.obj = so.make_plane(matrix=matrix)
        add_camera(matrix)
        self.obj.data.materials.append(so.material_from(lambda nodes, links: so.uv(nodes)))
        self.pts = so.points(self.obj, view_from_camera=True)
        self.failures = so.Failures()

    def check(self, what, build, rel=1e-5, abs_tol=1e-5, min_fraction=0.99):
        mat = so.material_from(build)
        cycles = so.bake(self.obj, mat, view_from_camera=True)
        warnings = []
        strata = so.evaluate_strata(mat, self.pts, self.obj, warnings)
        self.failures.close(cycles, strata, what, rel=rel, abs_tol=abs_tol, warnings=warnings,
                            min_fraction=min_fraction)


def position(nodes):
    return nodes.new('ShaderNodeNewGeometry').outputs["Position"]


def uv_colour(nodes, links, z=0.8):
    """(u, v, z) as a colour."""
    sep = nodes.new('ShaderNodeSeparateXYZ')
    links.new(so.uv(nodes), sep.inputs[0])
    comb = nodes.new('ShaderNodeCombineXYZ')
    links.new(sep.outputs[0], comb.inputs[0])
    links.new(sep.outputs[1], comb.inputs[1])
    comb.inputs[2].default_value = z
    return comb.outputs[0]


def mapping(kind):
    def build(nodes, links):
        n = nodes.new('ShaderNodeMapping')
        n.vector_type = kind
        links.new(position(nodes), n.inputs["Vector"])
        if kind in ('POINT', 'TEXTURE'):
            n.inputs["Location"].default_value = (0.3, -1.2, 0.7)
        n.inputs["Rotation"].default_value = (0.5, -1.1, 2.3)
        n.inputs["Scale"].default_value = (1.5, 0.0 if kind == 'TEXTURE' else -0.7, 2.0)
        return n.outputs[0]
    return build


def vector_rotate(kind, invert):
    def build(nodes, links):
        n = nodes.new('ShaderNodeVectorRotate')
        n.rotation_type = kind
        n.invert = invert
        links.new(position(nodes), n.inputs["Vector"])
        n.inputs["Center"].default_value = (0.2, -0.3, 0.1)
        n.inputs["Axis"].default_value = (0.3, 1.0, -0.4)
        n.inputs["Rotation"].default_value = (0.5, -1.1, 2.3)
        links.new(so.uv_component(nodes, links, 0, -3.0, 3.0), n.inputs["Angle"])
        return n.outputs[0]
    return build


def vector_transform(kind, source, target):
    def build(nodes, links):
        n = nodes.new('ShaderNodeVectorTransform')
        n.vector_type = kind
        n.convert_from = source
        n.convert_to = target
        links.new(position(nodes), n.inputs[0])
        return n.outputs[0]
    return build


def normal_node(output):
    def build(nodes, links):
        n = nodes.new('ShaderNodeNormal')
        n.outputs["Normal"].default_value = (0.3, -0.5, 0.8)
        links.new(position(nodes), n.inputs[0])
        return n.outputs[output]
    return build


def normal_map(space, strength):
    def build(nodes, links):
        n = nodes.new('ShaderNodeNormalMap')
        n.space = space
        n.inputs["Strength"].default_value = strength
        links.new(uv_colour(nodes, links), n.inputs["Color"])
        return n.outputs[0]
    return build


def source_socket(nodes, source):
    """The vector (or float) a height is made of: a Texture Coordinate output, Geometry's
    Position or Parametric, the UV Map node's UV, Camera Data's View Z Depth or the
    Tangent node's (radial about Z)."""
    if source in ("Position", "Parametric"):
        return nodes.new('ShaderNodeNewGeometry').outputs[source]
    if source == "UV Map":
        return nodes.new('ShaderNodeUVMap').outputs["UV"]
    if source == "View Z Depth":
        return nodes.new('ShaderNodeCameraData').outputs[source]
    if source == "Tangent":
        t = nodes.new('ShaderNodeTangent')
        t.direction_type = 'RADIAL'
        t.axis = 'Z'
        return t.outputs[0]
    return nodes.new('ShaderNodeTexCoord').outputs[source]


def height(nodes, links, source):
    """A height field: sin(20 u) from UV, or sin(4 y + x) of another vector (sin(4 z) of a
    float): heights whose finite differences over Bump's offsets, a hundredth of the
    plane, stay well above float rounding (Cycles' own values carry that noise)."""
    sine = nodes.new('ShaderNodeMath')
    sine.operation = 'SINE'
    if source == "UV":
        links.new(so.uv_component(nodes, links, 0, 0.0, 20.0), sine.inputs[0])
        return sine.outputs[0]
    socket = source_socket(nodes, source)
    scale = nodes.new('ShaderNodeMath')
    scale.operation = 'MULTIPLY_ADD'
    scale.inputs[1].default_value = 4.0
    if socket.type == 'VALUE':
        links.new(socket, scale.inputs[0])
        scale.inputs[2].default_value = 0.0
    else:
        sep = nodes.new('ShaderNodeSeparateXYZ')
        links.new(socket, sep.inputs[0])
        links.new(sep.outputs[1], scale.inputs[0])
        links.new(sep.outputs[0], scale.inputs[2])
    links.new(scale.outputs[0], sine.inputs[0])
    return sine.outputs[0]


def bump(source, strength, distance, invert=False, normal=False):
    def build(nodes, links):
        n = nodes.new('ShaderNodeBump')
        n.invert = invert
        n.inputs["Strength"].default_value = strength
        n.inputs["Distance"].default_value = distance
        links.new(height(nodes, links, source), n.inputs["Height"])
        if normal:
            nm = nodes.new('ShaderNodeNormalMap')
            nm.space = 'OBJECT'
            links.new(uv_colour(nodes, links, 0.9), nm.inputs["Color"])
            links.new(nm.outputs[0], n.inputs["Normal"])
        return n.outputs[0]
    return build


def bump_of_a_bump(with_normal):
    """A Bump whose height is another Bump's normal (its x) plus sin(4 y + x) of the
    object coordinates: Cycles gives the inner Bump its centre's value at the outer's
    offsets."""
    def build(nodes, links):
        sep = nodes.new('ShaderNodeSeparateXYZ')
        links.new(bump("UV", 1.0, 1.0)(nodes, links), sep.inputs[0])
        add = nodes.new('ShaderNodeMath')
        add.operation = 'ADD'
        links.new(sep.outputs[0], add.inputs[0])
        links.new(height(nodes, links, "Object"), add.inputs[1])
        outer = nodes.new('ShaderNodeBump')
        outer.inputs["Distance"].default_value = 0.5
        links.new(add.outputs[0], outer.inputs["Height"])
        if with_normal:
            nm = nodes.new('ShaderNodeNormalMap')
            nm.space = 'WORLD'
            links.new(uv_colour(nodes, links, 0.9), nm.inputs["Color"])
            links.new(nm.outputs[0], outer.inputs["Normal"])
        return outer.outputs[0]
    return build


def displacement_node(space, nodes, links):
    d = nodes.new('ShaderNodeDisplacement')
    d.space = space
    d.inputs["Scale"].default_value = 0.3
    d.inputs["Midlevel"].default_value = 0.4
    links.new(height(nodes, links, "UV"), d.inputs["Height"])
    return d.outputs[0]


def vector_displacement_node(space, nodes, links):
    d = nodes.new('ShaderNodeVectorDisplacement')
    d.space = space
    d.inputs["Scale"].default_value = 0.2
    d.inputs["Midlevel"].default_value = 0.1
    comb = nodes.new('ShaderNodeCombineXYZ')
    links.new(height(nodes, links, "UV"), comb.inputs[0])
    links.new(height(nodes, links, "Object"), comb.inputs[1])
    links.new(so.uv_component(nodes, links, 1, -0.5, 0.5), comb.inputs[2])
    links.new(comb.outputs[0], d.inputs["Vector"])
    return d.outputs[0]


def displaced(make, space, surface_reads="Normal"):
    """The material's Displacement (Bump Only, Cycles 3.4's default) from `make`; the
    emission is what the surface then sees of the normal."""
    def build(nodes, links):
        out = next(n for n in nodes if n.bl_idname == 'ShaderNodeOutputMaterial')
        links.new(make(space, nodes, links), out.inputs["Displacement"])
        if surface_reads == "Normal":
            return nodes.new('ShaderNodeNewGeometry').outputs["Normal"]
        n = nodes.new('ShaderNodeLayerWeight')
        n.inputs["Blend"].default_value = 0.4
        return n.outputs[surface_reads]
    return build


def main():
    bench = Bench()
    for kind in ('POINT', 'TEXTURE', 'VECTOR', 'NORMAL'):
        bench.check(f"Mapping {kind}", mapping(kind))
    for kind in ('AXIS_ANGLE', 'X_AXIS', 'Y_AXIS', 'Z_AXIS', 'EULER_XYZ'):
        for invert in (False, True):
            bench.check(f"Vector Rotate {kind}{' inverted' if invert else ''}", vector_rotate(kind, invert))
    spaces = ('WORLD', 'OBJECT', 'CAMERA')
    for kind in ('POINT', 'VECTOR', 'NORMAL'):
        for source in spaces:
            for target in spaces:
                if source != target:
                    bench.check(f"Vector Transform {kind} {source} to {target}",
                                vector_transform(kind, source, target))
    for output in ("Normal", "Dot"):
        bench.check(f"Normal {output}", normal_node(output))
    for space in ('TANGENT', 'OBJECT', 'WORLD', 'BLENDER_OBJECT', 'BLENDER_WORLD'):
        bench.check(f"Normal Map {space}", normal_map(space, 1.0))
    bench.check("Normal Map TANGENT strength 0.4", normal_map('TANGENT', 0.4))
    bench.check("Normal Map OBJECT strength 2.5", normal_map('OBJECT', 2.5))
    for source, strength, distance, invert, normal in (
            ("UV", 1.0, 1.0, False, False), ("UV", 0.6, 0.3, False, False), ("UV", 1.0, 2.0, True, False),
            ("Object", 1.0, 0.5, False, False), ("Generated", 0.8, 1.5, False, False),
            ("UV", 0.7, 0.8, False, True), ("Camera", 1.0, 0.5, False, False),
            ("Window", 1.0, 0.05, False, False), ("Position", 1.0, 0.5, False, False),
            ("Parametric", 1.0, 0.5, False, False), ("UV Map", 1.0, 0.5, False, False),
            # Cycles evaluates these at the unmoved point: a flat height.
            ("View Z Depth", 1.0, 0.5, False, False), ("Tangent", 1.0, 0.5, False, False)):
        bench.check(f"Bump {source} strength {strength} distance {distance}"
                    f"{' inverted' if invert else ''}{' with a normal' if normal else ''}",
                    bump(source, strength, distance, invert, normal))
    bench.check("Bump of a Bump", bump_of_a_bump(False))
    bench.check("Bump of a Bump with a normal", bump_of_a_bump(True))
    for space in ('OBJECT', 'WORLD'):
        bench.check(f"Displacement {space}", lambda nodes, links, space=space: displacement_node(space, nodes, links))
        bench.check(f"material Displacement {space}: the normal", displaced(displacement_node, space))
    for space in ('TANGENT', 'OBJECT', 'WORLD'):
        bench.check(f"Vector Displacement {space}",
                    lambda nodes, links, space=space: vector_displacement_node(space, nodes, links))
        bench.check(f"material Vector Displacement {space}: the normal", displaced(vector_displacement_node, space))
    bench.check("material Displacement WORLD: Layer Weight's Facing",
                displaced(displacement_node, 'WORLD', "Facing"))
    bench.failures.finish()


if __name__ == "__main__":
    main()
