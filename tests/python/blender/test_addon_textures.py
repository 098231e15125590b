"""Image textures, normal maps and folded constants end to end inside `blender -b`.

A plane seen by an orthographic camera fills the frame under a white world, so a
Lambertian surface renders its albedo: the texels of a generated 2x2 image appear at
known pixels (sRGB linearised, Non-Color not), relative (//) and packed images work,
a missing file renders pink with a warning naming it; Mix/Math/RGB/Value nodes fold
into constants; a normal-mapped plane at strength 0 renders as the smooth one and at
strength 1 differs. `-- --timing` measures mesh export with and without tangents on a
1M-triangle grid."""
import math
import os
import tempfile
import time

import bpy
import numpy as np

import strata.engine as strata_engine
from strata import export

from harness import AddonTestCase, check, core, reset, saved_render_result, section, timing

TMP = tempfile.mkdtemp(prefix="strata-textures-")

# 2x2 texels, row 0 at the top as an image viewer shows them: red, green / blue, grey.
TEXELS_TOP_DOWN = np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [128, 128, 128]]], np.float64) / 255


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def textures_scene(size=16):
    """An empty file (harness.reset) at size x size px, 16 samples, a white world and
    an orthographic camera 2 m wide looking down at the origin."""
    scene = reset()
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.filter_size = 0.01 if hasattr(scene.render, "filter_size") else 0
    scene.strata.samples = 16
    scene.world.color = (1, 1, 1)
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type = 'ORTHO'
    cam.data.ortho_scale = 2.0
    cam.location = (0, 0, 5)
    scene.collection.objects.link(cam)
    scene.camera = cam
    return scene


def make_image(name, texels_top_down, path=None):
    """A 2x2 (or any) 8-bit image with the given texels, saved as PNG at `path`."""
    h, w, _ = texels_top_down.shape
    image = bpy.data.images.new(name, w, h, alpha=False)
    rgba = np.ones((h, w, 4), np.float32)
    rgba[..., :3] = texels_top_down[::-1]  # Blender's pixels start at the bottom row
    image.pixels.foreach_set(rgba.ravel())
    if path is not None:
        image.filepath_raw = path
        image.file_format = 'PNG'
        image.save()
    return image


def plane_with_material(name="Plane", size=2.0):
    bpy.ops.mesh.primitive_plane_add(size=size, location=(0, 0, 0))
    plane = bpy.context.object
    plane.name = name
    mat = bpy.data.materials.new(name + "Mat")
    mat.use_nodes = True
    plane.data.materials.append(mat)
    return plane, mat


def textured_material(mat, image, colorspace="sRGB", interpolation='Closest', into="Color"):
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.remove(nodes["Principled BSDF"])
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = interpolation
    if image is not None:
        image.colorspace_settings.name = colorspace
    links.new(tex.outputs["Color"], diffuse.inputs[into])
    links.new(diffuse.outputs[0], nodes["Material Output"].inputs["Surface"])
    return tex, diffuse


def render_result(scene):
    """Renders and returns the Render Result's pixels (row 0 at the bottom)."""
    result = bpy.ops.render.render()
    check(result == {'FINISHED'}, f"render returned {result}")
    return saved_render_result(scene)


def quadrants(pixels):
    """{(col, row_from_top): mean rgb} of the four quadrants (their inner parts)."""
    h, w = pixels.shape[:2]
    out = {}
    for col in (0, 1):
        for row_top in (0, 1):
            y0 = (1 - row_top) * h // 2
            block = pixels[y0 + 2:y0 + h // 2 - 2, col * w // 2 + 2:(col + 1) * w // 2 - 2, :3]
            out[(col, row_top)] = block.reshape(-1, 3).mean(axis=0)
    return out


def session_of(scene):
    """(Session after a render, export warnings) of the scene as exported now."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    region = strata_engine.Region(scene.render)
    desc = core.SceneDesc()
    warn = export.Warnings()
    export.export_scene(desc, depsgraph, scene.camera.evaluated_get(depsgraph), region.full_width,
                        region.full_height, warn)
    session = core.Session(desc, core.RenderSettings(samples=4, threads=2), core.FilmDesc(8, 8))
    session.start()
    session.wait(60.0)
    return session, warn.messages, desc


def _normal_mapped_plane(strength, use_map=True, scale_x=1.0):
    scene = textures_scene()
    scene.world.color = (0, 0, 0)
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", 'SUN'))
    sun.data.energy = 3.0
    sun.rotation_euler = (0.0, math.radians(70.0), 0.0)  # grazing, from +X
    scene.collection.objects.link(sun)
    plane, mat = plane_with_material()
    plane.scale.x = scale_x
    bpy.ops.object.shade_smooth()
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    if use_map:
        tilt = np.zeros((4, 4, 3))
        tilt[...] = (0.5 + 0.5 * math.sin(0.6), 0.5, 0.5 + 0.5 * math.cos(0.6))  # towards +X (tangent)
        image = make_image("Tilt", tilt, os.path.join(TMP, "tilt.png"))
        image.colorspace_settings.name = 'Non-Color'
        tex = nodes.new("ShaderNodeTexImage")
        tex.image = image
        nm = nodes.new("ShaderNodeNormalMap")
        nm.inputs["Strength"].default_value = strength
        links.new(tex.outputs["Color"], nm.inputs["Color"])
        links.new(nm.outputs["Normal"], nodes["Principled BSDF"].inputs["Normal"])
    return scene


class TextureTest(AddonTestCase):
    """Textured, folded and normal-mapped materials rendered through Blender."""

    def test_texels(self):
        """A textured plane renders its texels (within 0.03): sRGB linearised, Non-Color
        not, the image found through a // path.
        """
        section("a textured plane renders its texels; sRGB linearised, Non-Color not; // paths")
        for colorspace in ("sRGB", "Non-Color"):
            scene = textures_scene()
            blend = os.path.join(TMP, "textured.blend")
            png = os.path.join(TMP, "checker.png")
            image = make_image("Checker", TEXELS_TOP_DOWN, png)
            _, mat = plane_with_material()
            textured_material(mat, image, colorspace)
            bpy.ops.wm.save_as_mainfile(filepath=blend, relative_remap=True)
            image.filepath = "//checker.png"  # relative to the .blend
            image.reload()
            q = quadrants(render_result(scene))
            expected = srgb_to_linear(TEXELS_TOP_DOWN) if colorspace == "sRGB" else TEXELS_TOP_DOWN
            worst = max(float(np.abs(q[(c, r)] - expected[r, c]).max()) for c in (0, 1) for r in (0, 1))
            check(worst < 0.03, f"{colorspace}: texels off by {worst:.3f}: "
                  f"{ {k: tuple(np.round(v, 3)) for k, v in q.items()} }")
            grey = q[(1, 1)]
            print(f"  {colorspace}: grey texel 128 renders {grey.round(4)}; worst error {worst:.4f}")

    def test_packed_and_missing(self):
        """A packed image renders from its bytes; a missing file renders pink with a
        warning naming the image.
        """
        section("packed image renders from its bytes; a missing file is pink and named")
        scene = textures_scene()
        png = os.path.join(TMP, "packed.png")
        image = make_image("PackedChecker", TEXELS_TOP_DOWN, png)
        image.pack()
        os.remove(png)
        _, mat = plane_with_material()
        textured_material(mat, image, "Non-Color")
        q = quadrants(render_result(scene))
        check(np.abs(q[(0, 0)] - [1, 0, 0]).max() < 0.03, f"packed image: top-left texel {q[(0, 0)]}")

        scene = textures_scene()
        image = make_image("GoneImage", TEXELS_TOP_DOWN, os.path.join(TMP, "gone.png"))
        image.filepath = os.path.join(TMP, "does-not-exist.png")
        _, mat = plane_with_material()
        textured_material(mat, image)
        q = quadrants(render_result(scene))
        check(all(np.abs(v - [1, 0, 1]).max() < 0.03 for v in q.values()),
              f"missing image: not pink {q}")
        session, _, _ = session_of(scene)
        warnings = session.warnings()
        check(any("GoneImage" in w and "pink" in w for w in warnings),
              f"no warning naming the missing image: {warnings}")
        print(f"  warning: {[w for w in warnings if 'GoneImage' in w]}")

    def test_folded_constants(self):
        """Mix (RGB) and Math of RGB and Value nodes fold into the closure's constants."""
        section("Mix / Math / RGB / Value nodes fold into constants")
        scene = textures_scene()
        _, mat = plane_with_material()
        nodes, links = mat.node_tree.nodes, mat.node_tree.links
        bsdf = nodes["Principled BSDF"]
        rgb_a, rgb_b = nodes.new("ShaderNodeRGB"), nodes.new("ShaderNodeRGB")
        rgb_a.outputs[0].default_value = (1.0, 0.0, 0.0, 1.0)
        rgb_b.outputs[0].default_value = (0.0, 0.0, 1.0, 1.0)
        mix = nodes.new("ShaderNodeMix")
        mix.data_type = 'RGBA'
        mix.inputs["Factor"].default_value = 0.25
        links.new(rgb_a.outputs[0], mix.inputs[6])
        links.new(rgb_b.outputs[0], mix.inputs[7])
        links.new(mix.outputs[2], bsdf.inputs["Base Color"])
        value = nodes.new("ShaderNodeValue")
        value.outputs[0].default_value = 0.3
        math_node = nodes.new("ShaderNodeMath")
        math_node.operation = 'MULTIPLY'
        math_node.inputs[1].default_value = 2.0
        links.new(value.outputs[0], math_node.inputs[0])
        links.new(math_node.outputs[0], bsdf.inputs["Roughness"])
        _, warnings, desc = session_of(scene)
        closure = desc.material_info(0)["closures"][0]
        check(np.allclose(closure["color"], (0.75, 0.0, 0.25), atol=1e-5),
              f"Mix(RGB) folded to {closure['color']}, expected (0.75, 0, 0.25)")
        check(abs(closure["roughness"] - 0.6) < 1e-5, f"Math folded roughness {closure['roughness']}")
        check(not any("cannot evaluate" in w for w in warnings), f"fold warnings: {warnings}")

    def test_normal_map(self):
        """A normal map at strength 0 renders as the smooth plane, at strength 1 brighter
        (tilted to the sun), mirrored darker; only a normal map exports tangents.
        """
        section("normal map: strength 0 renders the smooth result, strength 1 differs")
        smooth = float(render_result(_normal_mapped_plane(0.0, use_map=False))[..., :3].mean())
        zero = float(render_result(_normal_mapped_plane(0.0))[..., :3].mean())
        one = float(render_result(_normal_mapped_plane(1.0))[..., :3].mean())
        mirrored = float(render_result(_normal_mapped_plane(1.0, scale_x=-1.0))[..., :3].mean())
        print(f"  mean radiance: smooth {smooth:.4f}, strength 0 {zero:.4f}, strength 1 {one:.4f}, "
              f"mirrored object (scale x -1) {mirrored:.4f}")
        check(abs(zero - smooth) < 0.02 * smooth, f"strength 0 {zero} differs from smooth {smooth}")
        check(one > 1.3 * smooth, f"strength 1 {one} not brighter than smooth {smooth} "
              f"(normals tilted towards the sun)")
        # Mirroring the object mirrors the geometry and its tangents: the tilt now points
        # away from the sun (Blender bakes and Cycles renders it so).
        check(mirrored < 0.9 * smooth, f"mirrored object {mirrored} not darker than smooth {smooth}")
        desc = session_of(_normal_mapped_plane(1.0))[2]
        info = desc.mesh_info(0)
        check(info["corner_tangents"] is not None, "a tangent-space normal map must export tangents")
        desc = session_of(_normal_mapped_plane(1.0, use_map=False))[2]
        check(desc.mesh_info(0)["corner_tangents"] is None, "tangents exported without a normal map")

    def test_tangent_timing(self):
        """With `-- --timing`: the export time of a 1M-triangle grid with and without
        tangents (printed; nothing checked).
        """
        if not timing():
            self.skipTest("only with -- --timing")
        section("export time of a 1M-triangle grid with and without tangents")
        scene = textures_scene()
        bpy.ops.mesh.primitive_grid_add(x_subdivisions=708, y_subdivisions=708, size=2.0)
        grid = bpy.context.object
        mat = bpy.data.materials.new("G")
        mat.use_nodes = True
        grid.data.materials.append(mat)
        mesh = grid.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
        mesh.calc_loop_triangles()
        print(f"  {len(mesh.loop_triangles)} triangles")
        for tangents in (False, True):
            t0 = time.perf_counter()
            export.mesh.mesh_arrays(mesh, 1, "", tangents)
            print(f"  tangents={tangents}: {time.perf_counter() - t0:.2f} s")
