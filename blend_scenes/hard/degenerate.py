"""Hard case: degenerate input that must render with warnings, never a crash or NaN.

    build(broken=True)   # the scene with its defects
    build(broken=False)  # the control: what a correct renderer must show for it

A diffuse floor under a sun and a zero-radius point and spot light (point lights as
in Cycles), seen from above, with three meshes of explicit triangles over it:
  NaNVertexGrid    flat 6 x 6 grid, one vertex NaN and one +Inf;
  SmoothNaNGrid    the same, smooth-shaded: Blender's normals next to the bad vertex
                   are NaN or zero, so those corners must fall back to the face normal;
  ZeroAreaFaces    a quad, a sliver (0.5 x 1e-4, kept), a collinear triangle and a
                   triangle of three coincident vertices;
and three lamps: ZeroAreaLamp (area of size 0), ZeroStrengthLamp (point, energy 0)
and, in both versions, the zero-radius ZeroRadiusLamp and ZeroRadiusSpot.
The control drops what the renderer must drop: the triangles that use a bad vertex,
the zero-area triangles, the two useless lamps; everything else is identical (the
grids are planar, so face and vertex normals agree).

Used by tests/blender/test_hard_degenerate.py."""
import math

import bpy

from scene_parts import clear_file, diffuse_material, world

GRID = 6
BAD_VERTICES = {(2, 2): float("nan"), (4, 3): float("inf")}


def _mesh_object(scene, name, vertices, triangles, material, location, smooth=False):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], triangles)
    for poly in mesh.polygons:
        poly.use_smooth = smooth
    mesh.update()
    mesh.materials.append(material)
    ob = bpy.data.objects.new(name, mesh)
    ob.location = location
    scene.collection.objects.link(ob)
    return ob


def _grid(broken):
    """(vertices, triangles) of a GRID x GRID grid of 1.2 x 1.2 in the XY plane."""
    verts, index = [], {}
    for j in range(GRID + 1):
        for i in range(GRID + 1):
            bad = BAD_VERTICES.get((i, j))
            x, y = -0.6 + 1.2 * i / GRID, -0.6 + 1.2 * j / GRID
            index[i, j] = len(verts)
            verts.append((x, bad, 0.0) if bad is not None and broken else (x, y, 0.0))
    bad_ids = {index[k] for k in BAD_VERTICES}
    tris = []
    for j in range(GRID):
        for i in range(GRID):
            a, b, c, d = index[i, j], index[i + 1, j], index[i + 1, j + 1], index[i, j + 1]
            for t in ((a, b, c), (a, c, d)):
                if broken or not bad_ids.intersection(t):
                    tris.append(t)
    return verts, tris


def _zero_area_faces(broken):
    verts = [(0, 0, 0), (0.6, 0, 0), (0.6, 0.6, 0), (0, 0.6, 0),    # quad
             (0, 0.8, 0), (0.5, 0.8, 0), (0.25, 0.8001, 0),         # sliver
             (0, 1.0, 0), (0.2, 1.1, 0), (0.4, 1.2, 0),             # collinear
             (0.3, 0.3, 0), (0.3, 0.3, 0), (0.3, 0.3, 0)]           # coincident
    tris = [(0, 1, 2), (0, 2, 3), (4, 5, 6)]
    if broken:
        tris += [(7, 8, 9), (10, 11, 12)]
    return verts, tris


def _lamp(scene, name, kind, location, energy, **props):
    light = bpy.data.lights.new(name, kind)
    light.energy = energy
    for key, value in props.items():
        setattr(light, key, value)
    ob = bpy.data.objects.new(name, light)
    ob.location = location
    scene.collection.objects.link(ob)
    return ob


def build(broken):
    clear_file()
    scene = bpy.context.scene
    scene.render.engine = 'STRATA'
    world(scene, (0.05, 0.05, 0.05))
    grey, orange = diffuse_material("Grey", (0.7, 0.7, 0.7)), diffuse_material("Orange", (0.8, 0.4, 0.1))
    floor_verts = [(-3, -3, 0), (3, -3, 0), (3, 3, 0), (-3, 3, 0)]
    _mesh_object(scene, "Floor", floor_verts, [(0, 1, 2), (0, 2, 3)], grey, (0, 0, 0))
    verts, tris = _grid(broken)
    _mesh_object(scene, "NaNVertexGrid", verts, tris, orange, (-0.7, 0.4, 0.3))
    _mesh_object(scene, "SmoothNaNGrid", verts, tris, orange, (0.7, 0.4, 0.3), smooth=True)
    verts, tris = _zero_area_faces(broken)
    _mesh_object(scene, "ZeroAreaFaces", verts, tris, orange, (-0.3, -1.4, 0.2))
    sun = _lamp(scene, "Sun", 'SUN', (0, 0, 5), 2.0, angle=0.0)
    sun.rotation_euler = (math.radians(20), math.radians(10), 0)
    _lamp(scene, "ZeroRadiusLamp", 'POINT', (0.5, -0.5, 1.5), 30.0, shadow_soft_size=0.0)
    spot = _lamp(scene, "ZeroRadiusSpot", 'SPOT', (-0.5, -0.5, 1.5), 30.0, shadow_soft_size=0.0)
    spot.data.spot_size = math.radians(60)
    if broken:
        _lamp(scene, "ZeroAreaLamp", 'AREA', (0, 0, 1.5), 100.0, size=0.0)
        _lamp(scene, "ZeroStrengthLamp", 'POINT', (0, 0.5, 1.5), 0.0)
    cam = bpy.data.cameras.new("Camera")
    cam.lens = 30
    cam_ob = bpy.data.objects.new("Camera", cam)
    cam_ob.location = (0, -0.3, 4.0)
    scene.collection.objects.link(cam_ob)
    scene.camera = cam_ob
    return scene
