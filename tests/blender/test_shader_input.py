"""Input nodes against Cycles at 10 000 points (shader_oracle.py), on a plane rotated,
scaled non-uniformly and moved, with an object colour and indices, seen by a camera:
Texture Coordinate (every output, the From object), Geometry, Object Info, Layer Weight,
Fresnel, Light Path (what a camera ray shows), Camera Data, UV Map, Tangent (radial
about Z, UV map), Wireframe (in world units and pixels, and in Bump's offsets), and Cycles' output of a missing attribute for the Attribute
and Color Attribute nodes and Geometry's Pointiness on a flat surface, which warn."""
import os
import sys

import bpy
from mathutils import Euler, Matrix

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shader_oracle as so  # noqa: E402
import test_shader_vector as tv  # noqa: E402


class InputBench(tv.Bench):
    def __init__(self):
        super().__init__(tv.PLANE)
        self.obj.color = (0.2, 0.55, 0.8, 0.35)
        self.obj.pass_index = 7
        self.pts = so.points(self.obj, view_from_camera=True)

    def check(self, what, build, material_index=3, **kw):
        self.pts["material_index"][:] = material_index
        old = so.material_from

        def with_index(b, name="OracleMaterial"):
            mat = old(b, name)
            mat.pass_index = material_index
            return mat
        so.material_from = with_index
        try:
            super().check(what, build, **kw)
        finally:
            so.material_from = old


def output_of(node_type, output, setup=None):
    def build(nodes, links):
        n = nodes.new(node_type)
        if setup:
            setup(n, nodes, links)
        return n.outputs[output]
    return build


def linked_normal(n, nodes, links):
    nm = nodes.new('ShaderNodeNormalMap')
    nm.space = 'OBJECT'
    links.new(tv.uv_colour(nodes, links, 0.9), nm.inputs["Color"])
    links.new(nm.outputs[0], n.inputs["Normal"])


def main():
    bench = InputBench()
    empty = bpy.data.objects.new("OracleFrom", None)
    bpy.context.scene.collection.objects.link(empty)
    empty.matrix_world = (Matrix.Translation((-0.4, 0.9, 0.2)) @ Euler((1.1, -0.3, 0.5)).to_matrix().to_4x4()
                          @ Matrix.Diagonal((0.7, 1.9, 1.2, 1.0)))
    bpy.context.view_layer.update()
    for output in ("Generated", "Normal", "UV", "Object", "Camera", "Window", "Reflection"):
        bench.check(f"Texture Coordinate {output}", output_of('ShaderNodeTexCoord', output))

    def from_empty(n, nodes, links):
        n.object = empty
    bench.check("Texture Coordinate Object from an object", output_of('ShaderNodeTexCoord', "Object", from_empty))
    for output in ("Position", "Normal", "Tangent", "True Normal", "Incoming", "Parametric", "Backfacing",
                   "Random Per Island"):
        bench.check(f"Geometry {output}", output_of('ShaderNodeNewGeometry', output))
    for output in ("Location", "Color", "Alpha", "Object Index", "Material Index", "Random"):
        bench.check(f"Object Info {output}", output_of('ShaderNodeObjectInfo', output))
    for blend in (0.2, 0.5, 0.85):
        for output in ("Fresnel", "Facing"):
            def set_blend(n, nodes, links, blend=blend):
                links.new(so.uv_component(nodes, links, 0, blend - 0.3, blend + 0.3), n.inputs["Blend"])
            bench.check(f"Layer Weight {output} blend {blend}", output_of('ShaderNodeLayerWeight', output, set_blend))

    def blend_and_normal(n, nodes, links):
        n.inputs["Blend"].default_value = 0.3
        linked_normal(n, nodes, links)
    for output in ("Fresnel", "Facing"):
        bench.check(f"Layer Weight {output} with a normal", output_of('ShaderNodeLayerWeight', output, blend_and_normal))

    def ior_spread(n, nodes, links):
        links.new(so.uv_component(nodes, links, 0, 0.5, 3.0), n.inputs["IOR"])
    bench.check("Fresnel IOR 0.5 to 3", output_of('ShaderNodeFresnel', "Fac", ior_spread))

    def ior_and_normal(n, nodes, links):
        n.inputs["IOR"].default_value = 1.6
        linked_normal(n, nodes, links)
    bench.check("Fresnel with a normal", output_of('ShaderNodeFresnel', "Fac", ior_and_normal))
    for output in ("Is Camera Ray", "Is Shadow Ray", "Is Diffuse Ray", "Is Glossy Ray", "Is Singular Ray",
                   "Is Reflection Ray", "Is Transmission Ray", "Ray Length", "Ray Depth", "Diffuse Depth",
                   "Glossy Depth", "Transparent Depth", "Transmission Depth"):
        bench.check(f"Light Path {output}", output_of('ShaderNodeLightPath', output))
    for output in ("View Vector", "View Z Depth", "View Distance"):
        bench.check(f"Camera Data {output}", output_of('ShaderNodeCameraData', output))
    bench.check("UV Map", output_of('ShaderNodeUVMap', "UV"))
    # About X or Y the radial tangent of a plane is along its normal: Cycles' value there
    # is rounding noise (tests/cpp/shader/vector_input_test.cpp checks them).
    for axis in ("Z",):
        def radial(n, nodes, links, axis=axis):
            n.direction_type = 'RADIAL'
            n.axis = axis
        bench.check(f"Tangent radial {axis}", output_of('ShaderNodeTangent', "Tangent", radial))

    def uv_map(n, nodes, links):
        n.direction_type = 'UV_MAP'
    bench.check("Tangent UV map", output_of('ShaderNodeTangent', "Tangent", uv_map))
    for size, pixel in ((0.15, False), (0.04, False), (3.0, True)):
        def wire(n, nodes, links, size=size, pixel=pixel):
            n.use_pixel_size = pixel
            n.inputs["Size"].default_value = size
        bench.check(f"Wireframe size {size}{' pixels' if pixel else ''}", output_of('ShaderNodeWireframe', "Fac", wire))

    def wire_bump(nodes, links):
        w = nodes.new('ShaderNodeWireframe')
        w.inputs["Size"].default_value = 0.15
        b = nodes.new('ShaderNodeBump')
        b.inputs["Distance"].default_value = 0.001
        links.new(w.outputs[0], b.inputs["Height"])
        return b.outputs[0]
    bench.check("Bump of a Wireframe", wire_bump)
    # Not supported yet: they warn, and give what Cycles gives for a missing attribute
    # (Pointiness: what it gives on a flat surface).
    for node_type, outputs in (('ShaderNodeAttribute', ("Color", "Vector", "Fac", "Alpha")),
                               ('ShaderNodeVertexColor', ("Color", "Alpha")),
                               ('ShaderNodeNewGeometry', ("Pointiness",))):
        for output in outputs:
            def missing(n, nodes, links):
                if n.bl_idname == 'ShaderNodeAttribute':
                    n.attribute_name = "no_such_attribute"
            mat = so.material_from(output_of(node_type, output, missing))
            warnings = []
            strata = so.evaluate_strata(mat, bench.pts, bench.obj, warnings)
            cycles = so.bake(bench.obj, mat, view_from_camera=True)
            bench.failures.close(cycles, strata, f"{node_type} {output} (missing)")
            if not any("not supported yet" in w for w in warnings):
                bench.failures.messages.append(f"{node_type}: no warning")
    bench.failures.finish()


if __name__ == "__main__":
    main()
