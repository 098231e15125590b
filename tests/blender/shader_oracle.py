"""Cycles as the oracle of per-node values: a node's output wired into an Emission
shader on a plane, baked by Cycles' Emit bake at the texel centres of an image, and the
same material serialised by the add-on (export/node_graph.py) and run by Strata's core
at the same points (strata._core.evaluate_shader).

The plane is Blender's default one (2 x 2, UVs over [0, 1]^2) under any transform; a
texel (i, j) of an n x n bake is near the point of UV ((i + 0.5) / n, (j + 0.5) / n),
but Blender's bake rasteriser finds it to within ~1e-5, so the UV and position Cycles
shades at are baked too and handed to Strata unchanged. A test
builds the node graph with `build(nodes, links)`, returning the output socket whose
value becomes the emission; the test feeds the node under test from UV, Position or
other inputs through its own nodes, so the points cover the node's domain.

    import shader_oracle as so
    def build(nodes, links):
        n = nodes.new('ShaderNodeMath'); n.operation = 'SINE'
        links.new(so.uv_x(nodes), n.inputs[0])
        return n.outputs[0]
    cycles, strata = so.compare_node(build)   # (n*n, 3) each
    so.check_close(cycles, strata, rel=1e-5, what="Math SINE")
"""
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Matrix

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from strata.export import node_graph  # noqa: E402  (the add-on of this build)
from strata import _core  # noqa: E402

RESOLUTION = 100  # 10 000 points


def _scene():
    scene = bpy.context.scene
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    scene.cycles.samples = 1
    scene.cycles.use_denoising = False
    scene.render.bake.margin = 0
    scene.render.bake.use_clear = True
    return scene


def make_plane(name="OraclePlane", matrix=None):
    """Blender's default plane (2 x 2, UVs over [0, 1]^2), placed by `matrix`."""
    for o in list(bpy.data.objects):
        if o.name.startswith(name):
            bpy.data.objects.remove(o, do_unlink=True)
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(0, 0, 0))
    obj = bpy.context.active_object
    obj.name = name
    if matrix is not None:
        obj.matrix_world = matrix
    bpy.context.view_layer.update()
    return obj


def material_from(build, name="OracleMaterial"):
    """A material whose emission (strength 1) is the socket `build(nodes, links)` returns."""
    old = bpy.data.materials.get(name)
    if old is not None:
        bpy.data.materials.remove(old)
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    for n in list(nodes):
        nodes.remove(n)
    out = nodes.new('ShaderNodeOutputMaterial')
    emission = nodes.new('ShaderNodeEmission')
    emission.inputs["Strength"].default_value = 1.0
    links.new(emission.outputs[0], out.inputs["Surface"])
    socket = build(nodes, links)
    links.new(socket, emission.inputs["Color"])
    return mat


def bake(obj, mat, resolution=RESOLUTION, view_from_camera=False):
    """Cycles' Emit bake of `mat` on `obj`: (resolution^2, 3) float values, row j of the
    image (v = (j + 0.5) / resolution) after row j - 1."""
    scene = _scene()
    obj.data.materials.clear()
    obj.data.materials.append(mat)
    image = bpy.data.images.new("OracleBake", resolution, resolution, float_buffer=True, alpha=False)
    image.colorspace_settings.name = 'Non-Color'
    tex = mat.node_tree.nodes.new('ShaderNodeTexImage')
    tex.image = image
    mat.node_tree.nodes.active = tex
    scene.render.bake.view_from = 'ACTIVE_CAMERA' if view_from_camera else 'ABOVE_SURFACE'
    for o in bpy.context.view_layer.objects:
        o.select_set(o == obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.bake(type='EMIT')
    pixels = np.array(image.pixels[:], dtype=np.float32).reshape(resolution * resolution, 4)[:, :3]
    mat.node_tree.nodes.remove(tex)
    bpy.data.images.remove(image)
    return pixels


def _make_orthonormals(n):
    """Cycles' make_orthonormals (util/math_float3.h)."""
    if n[0] != n[1] or n[0] != n[2]:
        a = np.array([n[2] - n[1], n[0] - n[2], n[1] - n[0]])
    else:
        a = np.array([n[2] - n[1], n[0] + n[2], -n[1] - n[0]])
    a = a / np.linalg.norm(a)
    return a, np.cross(n, a)


def _coordinate_material(output):
    def build(nodes, links):
        if output in ("UV", "Generated"):
            return nodes.new('ShaderNodeTexCoord').outputs[output]
        return nodes.new('ShaderNodeNewGeometry').outputs["Position"]
    return material_from(build, name="OracleCoordinates")


def points(obj, resolution=RESOLUTION, view_from_camera=False):
    """The shading points of the bake's texels as evaluate_shader takes them: the baked
    UV, position and generated coordinates, the plane's normals, the direction to the
    viewer (the camera's, nudged as Cycles' bake nudges it, with view_from_camera), the
    differentials of Bump's offsets, the UV map's tangent, the barycentrics and the
    triangle (and its Random Per Island), the
    object's colour, indices and random number, and the scene camera's projection."""
    m = np.array(obj.matrix_world, dtype=np.float64)
    n = resolution
    uv_baked = bake(obj, _coordinate_material("UV"), resolution).astype(np.float64)
    world = bake(obj, _coordinate_material("Position"), resolution).astype(np.float64)
    u, v = uv_baked[:, 0], uv_baked[:, 1]
    local = (world - m[:3, 3]) @ np.linalg.inv(m[:3, :3]).T
    normal_matrix = np.linalg.inv(m[:3, :3]).T
    nrm = normal_matrix @ np.array([0.0, 0.0, 1.0])
    nrm /= np.linalg.norm(nrm)
    count = len(u)
    N = np.tile(nrm, (count, 1))
    if view_from_camera:
        cam = np.array(bpy.context.scene.camera.matrix_world.translation)
        D = cam - world
        D /= np.linalg.norm(D, axis=1)[:, None]
        dn = D @ nrm
        low = dn <= 0.2
        D[low] -= np.outer(dn[low] - 0.2, nrm)
        D /= np.linalg.norm(D, axis=1)[:, None]
        I = D
    else:
        I = N.copy()
    # Cycles' bake differentials: half a texel step in u and v on the surface (Blender's
    # bake rasteriser gives du/dx as 0.5 / the UV triangle's doubled area), compacted.
    dpdu = m[:3, :3] @ np.array([2.0 / n, 0, 0])
    dpdv = m[:3, :3] @ np.array([0, 2.0 / n, 0])
    dP = 0.25 * (np.linalg.norm(dpdu) + np.linalg.norm(dpdv))
    a, b = _make_orthonormals(nrm)
    inv = np.linalg.inv(m[:3, :3])
    duv_dx = (inv @ (a * dP))[:2] / 2.0
    duv_dy = (inv @ (b * dP))[:2] / 2.0
    mesh = obj.data
    loc = np.array(mesh.texspace_location)
    size = np.array(mesh.texspace_size)
    size = np.where(size == 0.0, 1.0, size)
    # Generated as Cycles interpolates it (Bump's finite differences of a height over
    # it would magnify the rounding of one computed from the baked position).
    generated = bake(obj, _coordinate_material("Generated"), resolution).astype(np.float64)
    # Generated coordinates and the barycentrics move with P by Bump's offsets.
    generated_dx = (inv @ (a * dP)) / (2.0 * size)
    generated_dy = (inv @ (b * dP)) / (2.0 * size)
    # The UV map's MikkTSpace tangent in object space (one for the whole plane).
    tangent, sign = np.zeros(3), 1.0
    if mesh.uv_layers:
        mesh.calc_tangents()
        tangent = np.array(mesh.loops[0].tangent, dtype=np.float64)
        sign = float(mesh.loops[0].bitangent_sign)
    object_normal = m[:3, :3].T @ nrm
    object_normal /= np.linalg.norm(object_normal)
    bary_u, bary_v, dbary_dx, dbary_dy, corners, tri_index = _barycentrics(obj, local, inv @ (a * dP),
                                                                           inv @ (b * dP))
    triangle = corners @ m[:3, :3].T + m[:3, 3]
    f = np.float32
    extra = {
        "generated_dx": np.tile(generated_dx, (count, 1)).astype(f),
        "generated_dy": np.tile(generated_dy, (count, 1)).astype(f),
        "uv_tangent": np.tile(tangent, (count, 1)).astype(f), "tangent_sign": np.full(count, sign, dtype=f),
        "object_normal": np.tile(object_normal, (count, 1)).astype(f),
        "bary_u": bary_u.astype(f), "bary_v": bary_v.astype(f),
        "dbary_dx": dbary_dx.astype(f), "dbary_dy": dbary_dy.astype(f),
        "triangle": triangle.reshape(count, 9).astype(f),
        "random_per_island": np.array(random_per_island(mesh), dtype=f)[tri_index],
        "object_color": np.tile(np.array(obj.color[:3]), (count, 1)).astype(f),
        "object_alpha": np.full(count, obj.color[3], dtype=f),
        "object_index": np.full(count, obj.pass_index, dtype=f),
        "material_index": np.full(count, obj.active_material.pass_index if obj.active_material else 0, dtype=f),
        "object_random": np.full(count, object_random(obj), dtype=f),
    }
    camera = bpy.context.scene.camera
    if camera is not None:
        extra["world_to_ndc"] = np.tile(world_to_ndc(camera).reshape(16), (count, 1)).astype(f)
    return {**extra,
        "P": world.astype(f), "N": N.astype(f), "Ng": N.astype(f), "I": I.astype(f),
        "uv": uv_baked.astype(f),
        "duv_dx": np.tile([duv_dx[0], duv_dx[1], 0.0], (count, 1)).astype(f),
        "duv_dy": np.tile([duv_dy[0], duv_dy[1], 0.0], (count, 1)).astype(f),
        "generated": generated.astype(f), "object_position": local.astype(f),
        "interpolated_normal": N.astype(f),
        "object_location": np.tile(m[:3, 3], (count, 1)).astype(f),
        "dP": np.full(count, dP, dtype=f), "ray_length": np.full(count, 1.0, dtype=f),
    }


def _hash_uint2(kx, ky):
    """Cycles' hash_uint2 (Jenkins' lookup3 final mix), in 32-bit arithmetic."""
    mask = 0xFFFFFFFF

    def rot(x, k):
        return ((x << k) | (x >> (32 - k))) & mask
    a = b = c = (0xdeadbeef + (2 << 2) + 13) & mask
    a = (a + kx) & mask
    b = (b + ky) & mask
    for x, y, k in (("c", "b", 14), ("a", "c", 11), ("b", "a", 25), ("c", "b", 16), ("a", "c", 4),
                    ("b", "a", 14), ("c", "b", 24)):
        v = {"a": a, "b": b, "c": c}
        v[x] = ((v[x] ^ v[y]) - rot(v[y], k)) & mask
        a, b, c = v["a"], v["b"], v["c"]
    return c


def _hash_uint(kx):
    """Cycles' hash_uint (lookup3 with one word)."""
    mask = 0xFFFFFFFF

    def rot(x, k):
        return ((x << k) | (x >> (32 - k))) & mask
    a = b = c = (0xdeadbeef + (1 << 2) + 13) & mask
    a = (a + kx) & mask
    for x, y, k in (("c", "b", 14), ("a", "c", 11), ("b", "a", 25), ("c", "b", 16), ("a", "c", 4),
                    ("b", "a", 14), ("c", "b", 24)):
        v = {"a": a, "b": b, "c": c}
        v[x] = ((v[x] ^ v[y]) - rot(v[y], k)) & mask
        a, b, c = v["a"], v["b"], v["c"]
    return c


def random_per_island(mesh):
    """Geometry's Random Per Island per loop triangle, as Cycles' sync computes it: the
    vertices joined along the edges (a disjoint set, union by rank), the hash of each
    triangle's first vertex's root."""
    parents = list(range(len(mesh.vertices)))
    ranks = [0] * len(parents)

    def find(x):
        while parents[x] != x:
            x = parents[x]
        return x
    for e in mesh.edges:
        x, y = find(e.vertices[0]), find(e.vertices[1])
        if x == y:
            continue
        if ranks[x] < ranks[y]:
            x, y = y, x
        parents[y] = x
        if ranks[x] == ranks[y]:
            ranks[x] += 1
    return [np.float32(np.float32(_hash_uint(find(t.vertices[0]))) * np.float32(1.0 / 0xFFFFFFFF))
            for t in mesh.loop_triangles]


def object_random(obj):
    """Object Info's Random of an object that is no instance, as Cycles' sync makes it:
    hash_uint2(hash_string(name), 0) over 2^32 - 1."""
    h = 0
    for ch in obj.name.encode():
        h = (h * 37 + ch) & 0xFFFFFFFF
    return np.float32(np.float32(_hash_uint2(h, 0)) * np.float32(1.0 / 0xFFFFFFFF))


def world_to_ndc(camera):
    """Cycles' worldtondc of a perspective camera with the sensor fit AUTO and no shift:
    camera space looks along +z (Blender's camera with z negated); x_ndc = 0.5 + x / z
    lens / sensor for a wide frame (the sensor spans the width), y_ndc alike."""
    scene = bpy.context.scene
    cam = camera.data
    width = scene.render.resolution_x * scene.render.pixel_aspect_x
    height = scene.render.resolution_y * scene.render.pixel_aspect_y
    to_world = np.array(camera.matrix_world, dtype=np.float64) @ np.diag([1.0, 1.0, -1.0, 1.0])
    to_camera = np.linalg.inv(to_world)
    sensor = cam.sensor_width
    if width >= height:
        kx, ky = cam.lens / sensor, cam.lens / sensor * width / height
    else:
        kx, ky = cam.lens / sensor * height / width, cam.lens / sensor
    projection = np.array([[kx, 0, 0.5, 0], [0, ky, 0.5, 0], [0, 0, 0, 0], [0, 0, 1, 0]])
    return projection @ to_camera


def _barycentrics(obj, local, d_local_x, d_local_y):
    """Cycles' (u, v) of each point in its triangle of the plane (P = u p1 + v p2 +
    (1 - u - v) p0 of Blender's loop triangle (p0, p1, p2)), their changes for the two
    offsets, the triangle's vertices (object space) and its index."""
    mesh = obj.data
    mesh.calc_loop_triangles()
    count = len(local)
    bu = np.zeros(count)
    bv = np.zeros(count)
    corners = np.zeros((count, 3, 3))
    index = np.zeros(count, dtype=np.int64)
    dx = np.zeros((count, 3))
    dy = np.zeros((count, 3))
    best = np.full(count, -np.inf)
    for tri in mesh.loop_triangles:
        p = [np.array(mesh.vertices[i].co, dtype=np.float64) for i in tri.vertices]
        e1, e2 = p[1] - p[0], p[2] - p[0]
        basis = np.linalg.pinv(np.stack([e1, e2], axis=1))  # (2, 3): local offset -> (u, v)
        uv = (local - p[0]) @ basis.T
        inside = np.minimum(np.minimum(uv[:, 0], uv[:, 1]), 1.0 - uv[:, 0] - uv[:, 1])
        take = inside > best
        best[take] = inside[take]
        bu[take], bv[take] = uv[take, 0], uv[take, 1]
        dx[take, :2] = basis @ d_local_x
        dy[take, :2] = basis @ d_local_y
        corners[take] = np.stack(p)
        index[take] = tri.index
    return bu, bv, dx, dy, corners, index


def _rows(matrix):
    return [list(row) for row in matrix]


def evaluate_strata(mat, pts, obj, warnings=None):
    """Strata's emission of `mat` at the points: the add-on's serialisation, run by the core."""
    output = mat.node_tree.get_output_node('CYCLES')
    graph = node_graph.serialize(output)
    if warnings is not None:
        warnings.extend(_core.shader_warnings(graph, mat.name))
    camera = bpy.context.scene.camera
    return np.asarray(_core.evaluate_shader(graph, pts, mat.name, object_matrix=_rows(obj.matrix_world),
                                            camera_matrix=_rows(camera.matrix_world) if camera else None))


def compare_node(build, matrix=None, resolution=RESOLUTION, view_from_camera=False):
    """(cycles, strata, warnings): the value of `build`'s socket at resolution^2 points."""
    obj = make_plane(matrix=matrix)
    mat = material_from(build)
    cycles = bake(obj, mat, resolution, view_from_camera)
    warnings = []
    strata = evaluate_strata(mat, points(obj, resolution, view_from_camera), obj, warnings)
    return cycles, strata, warnings


class Failures:
    """Collects mismatches; raises listing them all at the end."""

    def __init__(self):
        self.messages = []
        self.checked = 0

    def close(self, cycles, strata, what, rel=1e-5, abs_tol=1e-6, warnings=(), min_fraction=0.99):
        """At least `min_fraction` of the points within abs_tol + rel |Cycles| (the rest
        are where the node is discontinuous or ill-conditioned: floor, modulo, a divide
        near 0, where Cycles' fused multiply-adds and a last-bit difference in an input
        move a value across a step), and NaN exactly where Cycles has NaN."""
        self.checked += 1
        if warnings:
            self.messages.append(f"{what}: warnings {list(warnings)}")
        err = np.abs(cycles - strata)
        tol = abs_tol + rel * np.abs(cycles)
        both_nan = np.isnan(cycles) & np.isnan(strata)
        bad = ~((err <= tol) | both_nan)
        nan_mismatch = np.isnan(cycles) != np.isnan(strata)
        bad_points = bad.any(axis=1)
        fraction = 1.0 - float(bad_points.mean())
        if fraction < min_fraction or nan_mismatch.any():
            k = int(np.argmax(np.where(bad, err - tol, -np.inf).max(axis=1)))
            self.messages.append(f"{what}: {int(bad_points.sum())} of {len(cycles)} points differ "
                                 f"({int(nan_mismatch.any(axis=1).sum())} in NaN); worst at {k}: "
                                 f"Cycles {cycles[k].tolist()} Strata {strata[k].tolist()}")
        print(f"{what}: {100 * fraction:.2f} % of points agree, max |diff| {float(np.nanmax(err)):.3g}, "
              f"Cycles range [{float(np.nanmin(cycles)):.3g}, {float(np.nanmax(cycles)):.3g}]", flush=True)

    def finish(self):
        if self.messages:
            raise AssertionError(f"{len(self.messages)} of {self.checked} node checks failed:\n" +
                                 "\n".join(self.messages))
        print(f"all {self.checked} node checks agree with Cycles", flush=True)


# Inputs that spread the points over a domain, built from the plane's UV.

def uv(nodes):
    return nodes.new('ShaderNodeTexCoord').outputs["UV"]


def uv_component(nodes, links, index, lo, hi):
    """lo + (hi - lo) x (the UV's component `index`): a float over [lo, hi]."""
    sep = nodes.new('ShaderNodeSeparateXYZ')
    nodes_links_uv = uv(nodes)
    links.new(nodes_links_uv, sep.inputs[0])
    scale = nodes.new('ShaderNodeMath')
    scale.operation = 'MULTIPLY_ADD'
    links.new(sep.outputs[index], scale.inputs[0])
    scale.inputs[1].default_value = hi - lo
    scale.inputs[2].default_value = lo
    return scale.outputs[0]
