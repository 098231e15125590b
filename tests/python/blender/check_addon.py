"""Checks of the add-on's export inside `blender -b` (ctest: addon_export).

Run: BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \
         --addons strata --python-exit-code 1 --python check_addon.py [-- --timing]

Builds scenes in memory and checks what the exporters put into a SceneDesc
(read back through SceneDesc.*_info): the camera frame against
bpy_extras.object_utils.world_to_camera_view, plus a render that puts a small lamp
where world_to_camera_view says; mesh normals/UVs/material slots, instancing, curves,
lights, world and material node translation; the render region; the fast pixel write
into a real RenderPass; a broken mesh failing `blender -b` with a message naming the
object. `--timing` also prints the 1920x1080 pixel write time of both paths."""
import math
import os
import subprocess
import sys
import tempfile
import time

import bpy
import numpy as np
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Euler, Matrix, Vector

import strata.engine as strata_engine
from strata import export

core = strata_engine._core
assert core is not None, strata_engine.import_error()

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print(f"FAIL: {message}", flush=True)


def section(title):
    print(f"--- {title}", flush=True)


def reset():
    bpy.ops.wm.read_homefile(use_empty=True, use_factory_startup=True)
    scene = bpy.context.scene
    scene.render.engine = 'STRATA'
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    scene.render.resolution_percentage = 100
    world = bpy.data.worlds.new("World")
    scene.world = world
    return scene


def add_camera(scene, location=(0, -6, 1), rotation=(math.radians(80), 0, 0)):
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(cam)
    cam.location = location
    cam.rotation_euler = rotation
    scene.camera = cam
    return cam


def rendered(scene):
    """(SceneDesc, warnings) as a real render (the render depsgraph) exports them:
    renders through bpy.ops.render.render and keeps what the engine exported."""
    captured = {}
    original = export.export_scene

    def capture(desc, depsgraph, camera, width, height, warn):
        stats = original(desc, depsgraph, camera, width, height, warn)
        captured["desc"], captured["warnings"] = desc, warn.messages
        return stats

    export.export_scene = capture
    try:
        result = bpy.ops.render.render()
    finally:
        export.export_scene = original
    check(result == {'FINISHED'}, f"render returned {result}")
    return captured["desc"], captured["warnings"]


def exported(scene):
    """(SceneDesc, warnings) of the scene's current state."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    region = strata_engine.Region(scene.render)
    desc = core.SceneDesc()
    warn = export.Warnings()
    camera = scene.camera.evaluated_get(depsgraph) if scene.camera else None
    export.export_scene(desc, depsgraph, camera, region.full_width, region.full_height, warn)
    return desc, warn.messages


# ---- camera ---------------------------------------------------------------------

def project(cam_info, point):
    """Normalized frame coordinates of a world point under the core's convention:
    camera space x / (-z) (perspective) or x (orthographic), minus shift, over the
    half extent."""
    m = Matrix([list(r) for r in cam_info["matrix"]])
    p = m.inverted() @ Vector(point)
    if cam_info["projection"] == 'PERSP':
        x, y = p.x / -p.z, p.y / -p.z
    else:
        x, y = p.x, p.y
    u = 0.5 + 0.5 * (x - cam_info["shift_x"]) / cam_info["half_width"]
    v = 0.5 + 0.5 * (y - cam_info["shift_y"]) / cam_info["half_height"]
    return u, v, -p.z


def check_camera_math():
    section("camera frame against world_to_camera_view")
    rng = np.random.default_rng(7)
    configs = [
        dict(name="persp landscape auto", res=(1920, 1080)),
        dict(name="persp portrait auto", res=(1080, 1920)),
        dict(name="persp vertical fit", res=(1920, 1080), sensor_fit='VERTICAL', sensor_height=20.0),
        dict(name="persp horizontal fit portrait", res=(600, 900), sensor_fit='HORIZONTAL'),
        dict(name="persp shift + lens", res=(800, 600), lens=85.0, shift=(0.2, -0.1)),
        dict(name="persp shift portrait", res=(600, 800), shift=(-0.15, 0.3)),
        dict(name="persp pixel aspect", res=(640, 480), aspect=(2.0, 1.0)),
        dict(name="persp pixel aspect y", res=(640, 480), aspect=(1.0, 3.0), shift=(0.1, 0.1)),
        dict(name="persp percentage", res=(1001, 667), percentage=37),
        dict(name="persp scaled camera object", res=(800, 600), scale=(2.0, 0.5, 3.0)),
        dict(name="ortho landscape", res=(1920, 1080), ortho=5.0),
        dict(name="ortho portrait shift", res=(700, 1000), ortho=3.0, shift=(0.25, 0.1)),
        dict(name="ortho vertical fit aspect", res=(800, 600), ortho=4.0, sensor_fit='VERTICAL',
             aspect=(1.0, 2.0)),
    ]
    for cfg in configs:
        scene = reset()
        r = scene.render
        r.resolution_x, r.resolution_y = cfg["res"]
        r.resolution_percentage = cfg.get("percentage", 100)
        r.pixel_aspect_x, r.pixel_aspect_y = cfg.get("aspect", (1.0, 1.0))
        cam_ob = add_camera(scene, location=(0.3, -5.0, 1.2),
                            rotation=(math.radians(75), math.radians(5), math.radians(10)))
        cam_ob.scale = cfg.get("scale", (1.0, 1.0, 1.0))
        cam = cam_ob.data
        cam.lens = cfg.get("lens", 50.0)
        cam.sensor_fit = cfg.get("sensor_fit", 'AUTO')
        cam.sensor_height = cfg.get("sensor_height", 24.0)
        cam.shift_x, cam.shift_y = cfg.get("shift", (0.0, 0.0))
        if "ortho" in cfg:
            cam.type = 'ORTHO'
            cam.ortho_scale = cfg["ortho"]
        bpy.context.view_layer.update()
        desc, _ = exported(scene)
        info = desc.camera_info()
        # The frame belongs to the rendered pixel grid: resolution x percentage,
        # truncated (as Blender and Cycles size the image), so the reference is
        # world_to_camera_view at that resolution.
        region = strata_engine.Region(r)
        r.resolution_x, r.resolution_y = region.full_width, region.full_height
        r.resolution_percentage = 100
        worst = 0.0
        for _ in range(25):
            point = Vector(cam_ob.matrix_world.translation) + Vector(rng.uniform(-3, 3, 3)) + \
                (cam_ob.matrix_world.to_3x3().normalized() @ Vector((0, 0, -6)))
            ref = world_to_camera_view(scene, cam_ob, point)
            u, v, depth = project(info, point)
            if depth <= 0:
                continue
            worst = max(worst, abs(u - ref.x), abs(v - ref.y))
        check(worst < 1e-5, f"camera '{cfg['name']}': max frame coordinate error {worst:.2e}")
        print(f"  {cfg['name']}: max error {worst:.1e}")


def check_camera_render():
    section("a lamp lands on the pixel world_to_camera_view names")
    for ortho in (False, True):
        scene = reset()
        r = scene.render
        r.resolution_x, r.resolution_y = 96, 64
        cam_ob = add_camera(scene, location=(0, -6, 0), rotation=(math.radians(90), 0, 0))
        cam_ob.data.shift_x = 0.1
        if ortho:
            cam_ob.data.type = 'ORTHO'
            cam_ob.data.ortho_scale = 4.0
        scene.world.color = (0, 0, 0)
        # A small emissive square facing the camera, off-centre.
        bpy.ops.mesh.primitive_plane_add(size=0.08, location=(0.7, 0, 0.45),
                                         rotation=(math.radians(90), 0, 0))
        plane = bpy.context.object
        mat = bpy.data.materials.new("Glow")
        mat.use_nodes = True
        nodes = mat.node_tree.nodes
        nodes.remove(nodes["Principled BSDF"])
        emission = nodes.new("ShaderNodeEmission")
        emission.inputs["Strength"].default_value = 50.0
        mat.node_tree.links.new(emission.outputs[0], nodes["Material Output"].inputs["Surface"])
        plane.data.materials.append(mat)
        bpy.context.view_layer.update()
        desc, _ = exported(scene)
        session = core.Session(desc, core.RenderSettings(samples=4, filter="BOX", filter_width=1.0),
                               core.FilmDesc(96, 64))
        session.start()
        session.wait(60.0)
        lum = session.read_pass("Combined")[..., :3].sum(axis=2)
        ys, xs = np.nonzero(lum > 0.5 * lum.max())
        weights = lum[ys, xs]
        cx, cy = (xs * weights).sum() / weights.sum() + 0.5, (ys * weights).sum() / weights.sum() + 0.5
        ref = world_to_camera_view(scene, cam_ob, plane.matrix_world.translation)
        dx, dy = cx - ref.x * 96, cy - ref.y * 64
        check(math.hypot(dx, dy) < 0.75,
              f"{'ortho' if ortho else 'persp'} render: lamp at pixel ({cx:.2f}, {cy:.2f}), "
              f"world_to_camera_view says ({ref.x * 96:.2f}, {ref.y * 64:.2f})")
        print(f"  {'ortho' if ortho else 'persp'}: offset ({dx:+.2f}, {dy:+.2f}) px")


def check_dof():
    section("depth of field")
    scene = reset()
    cam_ob = add_camera(scene, location=(0, -5, 0), rotation=(math.radians(90), 0, 0))
    target = bpy.data.objects.new("Target", None)
    scene.collection.objects.link(target)
    target.location = (1.0, 2.0, 0.5)  # 7 m along the view axis, off axis
    dof = cam_ob.data.dof
    dof.use_dof = True
    dof.aperture_fstop = 2.0
    dof.aperture_blades = 5
    dof.aperture_rotation = 0.3
    dof.aperture_ratio = 1.5
    dof.focus_object = target
    cam_ob.data.lens = 80.0
    bpy.context.view_layer.update()
    info = exported(scene)[0].camera_info()
    check(abs(info["aperture_radius"] - 0.080 / 4.0) < 1e-9, f"aperture radius {info['aperture_radius']}")
    check(abs(info["focus_distance"] - 7.0) < 1e-5, f"focus distance {info['focus_distance']}")
    check(info["aperture_blades"] == 5 and abs(info["aperture_ratio"] - 1.5) < 1e-6
          and abs(info["aperture_rotation"] - 0.3) < 1e-6, f"aperture shape {info}")
    dof.focus_object = None
    dof.focus_distance = 3.5
    dof.use_dof = True
    bpy.context.view_layer.update()
    info = exported(scene)[0].camera_info()
    check(abs(info["focus_distance"] - 3.5) < 1e-6, f"focus distance {info['focus_distance']}")
    dof.use_dof = False
    bpy.context.view_layer.update()
    check(exported(scene)[0].camera_info()["aperture_radius"] == 0.0, "use_dof off must give a pinhole")


# ---- geometry -------------------------------------------------------------------

def mesh_by_name(desc, name):
    for i in range(desc.mesh_count):
        if desc.mesh_info(i)["name"] == name:
            return desc.mesh_info(i)
    return None


def check_meshes():
    section("mesh normals, UVs, material slots")
    scene = reset()
    add_camera(scene)
    bpy.ops.mesh.primitive_cube_add(location=(-3, 0, 0))
    flat = bpy.context.object
    flat.data.name = "FlatCube"
    bpy.ops.mesh.primitive_uv_sphere_add(location=(0, 0, 0), segments=16, ring_count=8)
    smooth = bpy.context.object
    smooth.data.name = "SmoothSphere"
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_cube_add(location=(3, 0, 0))
    auto = bpy.context.object
    auto.data.name = "AutoCube"
    bpy.ops.object.shade_smooth()
    auto.data.use_auto_smooth = True
    auto.data.auto_smooth_angle = math.radians(30)
    bpy.ops.mesh.primitive_cylinder_add(location=(0, 3, 0), vertices=8)
    mixed = bpy.context.object
    mixed.data.name = "MixedCylinder"
    flags = np.zeros(len(mixed.data.polygons), bool)
    flags[: len(flags) // 2] = True
    mixed.data.polygons.foreach_set("use_smooth", flags)
    # Second UV map made the render map, with distinct values.
    uv2 = flat.data.uv_layers.new(name="Second")
    coords = np.full(len(flat.data.loops) * 2, 0.25, np.float32)
    uv2.data.foreach_set("uv", coords)
    uv2.active_render = True
    # Three material slots; faces use slots 0..2 and one index past the last slot.
    for k in range(3):
        flat.data.materials.append(bpy.data.materials.new(f"Slot{k}"))
    indices = np.array([0, 1, 2, 2, 1, 7], np.int32)
    flat.data.polygons.foreach_set("material_index", indices)
    flat.data.update()
    bpy.context.view_layer.update()
    desc, warnings = exported(scene)
    check(desc.mesh_count == 4 and desc.instance_count == 4, f"4 meshes and instances, got {desc!r}")

    info = mesh_by_name(desc, "FlatCube")
    check(info is not None and info["corner_normals"] is None, "a flat mesh must export without normals")
    check(info["triangle_count"] == 12, f"cube triangles {info['triangle_count']}")
    check(info["corner_uvs"] is not None and np.allclose(info["corner_uvs"], 0.25),
          "the active render UV map must be exported")
    slots = info["material_slots"]
    check(slots is not None and sorted(set(slots.tolist())) == [0, 1, 2],
          f"material slots clamped to the slot count, got {None if slots is None else set(slots.tolist())}")
    inst = desc.instance_info(0)
    check(len(inst["materials"]) == 3, f"3 materials on the cube instance, got {inst['materials']}")

    info = mesh_by_name(desc, "SmoothSphere")
    n = info["corner_normals"]
    p = info["positions"][info["triangles"]]
    radial = p / np.linalg.norm(p, axis=2, keepdims=True)
    check(n is not None and np.abs(np.sum(n * radial, axis=2) - 1).max() < 0.02,
          "smooth sphere normals must be the (near radial) vertex normals")

    # Blender's own vertex normals, which the core's must equal up to rounding.
    evaluated = smooth.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    blender_normals = np.empty(3 * len(evaluated.vertices), np.float32)
    evaluated.vertices.foreach_get("normal", blender_normals)
    blender_corners = blender_normals.reshape(-1, 3)[info["triangles"]]
    worst = float(np.abs(n - blender_corners).max()) if n is not None else math.inf
    check(worst < 1e-5, f"smooth sphere normals must be Blender's vertex normals (largest difference {worst:.2e})")

    info = mesh_by_name(desc, "AutoCube")
    n = info["corner_normals"]
    check(n is not None, "auto smooth must give split normals")
    if n is not None:
        # Every corner normal of a cube with 30 degree auto smooth is a face normal.
        axis_aligned = np.isclose(np.abs(n).max(axis=2), 1.0, atol=1e-5)
        check(axis_aligned.all(), "auto-smoothed cube corners must carry face normals")

    info = mesh_by_name(desc, "MixedCylinder")
    n = info["corner_normals"]
    check(n is not None, "a mesh with smooth faces must carry normals")
    if n is not None:
        p = info["positions"][info["triangles"]]
        face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        face /= np.linalg.norm(face, axis=1, keepdims=True)
        flat_corners = np.all(np.isclose(n, face[:, None, :], atol=1e-4), axis=(1, 2))
        check(flat_corners.any() and not flat_corners.all(),
              "mixed flat/smooth mesh: flat triangles carry face normals, smooth ones do not")


def check_normals_same_on_every_load():
    section("smooth normals are the same bits on every load of a file")
    # Blender sums vertex normals from many threads: its own differ in their last bits
    # from one load of a file to the next (3 of 4 loads of the caustic scene's spheres).
    scene = reset()
    add_camera(scene)
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=5)
    bpy.ops.object.shade_smooth()
    bpy.context.object.data.name = "Ico"
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "ico.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path)
        loads = []
        for _ in range(6):
            bpy.ops.wm.open_mainfile(filepath=path)
            desc, _ = exported(bpy.context.scene)
            loads.append(mesh_by_name(desc, "Ico")["corner_normals"])
        # Only triangles: the exporter hands the triangles over as the polygons.
        ico = bpy.data.objects["Icosphere"]
        evaluated = ico.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
        theirs = np.empty(3 * len(evaluated.vertices), np.float32)
        evaluated.vertices.foreach_get("normal", theirs)
        info = mesh_by_name(desc, "Ico")
        worst = float(np.abs(info["corner_normals"] - theirs.reshape(-1, 3)[info["triangles"]]).max())
        check(worst < 1e-5, f"a triangle mesh's normals must be Blender's (largest difference {worst:.2e})")
    same = sum(np.array_equal(a.view(np.uint32), loads[0].view(np.uint32)) for a in loads)
    check(same == len(loads), f"exported normals identical in {same} of {len(loads)} loads")


def check_instancing():
    section("instancing shares meshes; curves, text, metaballs; hidden objects")
    scene = reset()
    add_camera(scene)
    bpy.ops.mesh.primitive_monkey_add(location=(0, 0, 0))
    monkey = bpy.context.object
    monkey.data.name = "Suzanne"
    for k in range(3):  # linked duplicates
        dup = monkey.copy()
        dup.location = (k + 1, 0, 0)
        scene.collection.objects.link(dup)
    coll = bpy.data.collections.new("Props")
    bpy.ops.mesh.primitive_cone_add(location=(0, 5, 0))
    cone = bpy.context.object
    cone.data.name = "Cone"
    for c in cone.users_collection:
        c.objects.unlink(cone)
    coll.objects.link(cone)  # not in the scene itself: only instanced
    for k in range(4):
        empty = bpy.data.objects.new(f"Instancer{k}", None)
        empty.instance_type = 'COLLECTION'
        empty.instance_collection = coll
        empty.location = (0, 0, 2 + k)
        scene.collection.objects.link(empty)
    # Geometry nodes: a generated cube instanced on the 4 points of a plane.
    bpy.ops.mesh.primitive_plane_add(location=(0, -3, 0))
    plane = bpy.context.object
    tree = bpy.data.node_groups.new("Scatter", 'GeometryNodeTree')
    tree.inputs.new('NodeSocketGeometry', "Geometry")
    tree.outputs.new('NodeSocketGeometry', "Geometry")
    gin = tree.nodes.new('NodeGroupInput')
    gout = tree.nodes.new('NodeGroupOutput')
    cube = tree.nodes.new('GeometryNodeMeshCube')
    cube.inputs["Size"].default_value = (0.2, 0.2, 0.2)
    iop = tree.nodes.new('GeometryNodeInstanceOnPoints')
    tree.links.new(gin.outputs[0], iop.inputs["Points"])
    tree.links.new(cube.outputs[0], iop.inputs["Instance"])
    tree.links.new(iop.outputs[0], gout.inputs[0])
    plane.modifiers.new("Scatter", 'NODES').node_group = tree
    # Curve, text, metaball through to_mesh().
    bpy.ops.curve.primitive_bezier_circle_add(location=(5, 0, 0))
    bpy.context.object.data.extrude = 0.2
    bpy.ops.object.text_add(location=(-5, 0, 0))
    bpy.ops.object.metaball_add(location=(0, 0, -4))
    # Hidden for render: not exported.
    bpy.ops.mesh.primitive_torus_add(location=(0, 0, 8))
    bpy.context.object.hide_render = True
    # An empty mesh: skipped.
    scene.collection.objects.link(bpy.data.objects.new("Empty Mesh", bpy.data.meshes.new("Nothing")))
    scene.strata.samples = 1
    r = scene.render
    r.resolution_x, r.resolution_y = 32, 24
    desc, warnings = rendered(scene)
    names = [desc.mesh_info(i)["name"] for i in range(desc.mesh_count)]
    users = {}
    for i in range(desc.instance_count):
        mesh_name = names[desc.instance_info(i)["mesh"]]
        users[mesh_name] = users.get(mesh_name, 0) + 1
    print(f"  meshes: {names}")
    print(f"  instances per mesh: {users}")
    check(names.count("Suzanne") == 1 and users.get("Suzanne") == 4,
          "4 linked duplicates must share one mesh")
    check(names.count("Cone") == 1 and users.get("Cone") == 4,
          "4 collection instances must share one mesh")
    gn_meshes = [n for n in names if n not in {"Suzanne", "Cone", "Nothing"}]
    gn_users = [users[n] for n in gn_meshes if users[n] == 4]
    check(len(gn_users) >= 1, f"4 geometry-node instances must share one mesh: {users}")
    check(desc.instance_count == 4 + 4 + 4 + 3, f"instances: {desc.instance_count} (want 15)")
    check("Torus" not in names, "a hidden-for-render object must not be exported")
    check("Nothing" not in names, "an empty mesh must be skipped")
    check(desc.triangle_count > 0 and not warnings, f"unexpected warnings {warnings}")


def check_nan_vertex_renders_with_a_warning():
    section("a mesh with a NaN vertex renders under `blender -b`, its bad triangles dropped "
            "with a warning naming the object")
    scene = reset()
    add_camera(scene)
    bpy.ops.mesh.primitive_cube_add()
    broken = bpy.context.object
    broken.name = "BrokenThing"
    co = np.zeros(len(broken.data.vertices) * 3, np.float32)
    broken.data.vertices.foreach_get("co", co)
    co[4] = np.nan
    broken.data.vertices.foreach_set("co", co)
    broken.data.update()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "broken.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path)
        proc = subprocess.run(
            [bpy.app.binary_path, "-b", "--factory-startup", "--addons", "strata", path,
             "-E", "STRATA", "-o", os.path.join(tmp, "out_"), "-F", "OPEN_EXR", "-f", "1"],
            capture_output=True, text=True, timeout=300)
        output = proc.stdout + proc.stderr
        check(proc.returncode == 0, f"blender -b must exit 0, got {proc.returncode}:\n" + output[-2000:])
        check("object 'BrokenThing': dropped" in output and "NaN" in output,
              "the warning must name the object and the problem:\n" + output[-2000:])
        check(os.path.exists(os.path.join(tmp, "out_0001.exr")), "the frame must be written")
        check("Segmentation" not in output, "Blender crashed:\n" + output[-2000:])


# ---- lights, world, materials ---------------------------------------------------

def check_lights():
    section("lights")
    scene = reset()
    add_camera(scene)
    specs = [
        ("P", 'POINT', dict(shadow_soft_size=0.3)),
        ("S", 'SPOT', dict(shadow_soft_size=0.1, spot_size=math.radians(60), spot_blend=0.4)),
        ("Sun", 'SUN', dict(angle=math.radians(2))),
        ("A1", 'AREA', dict(shape='SQUARE', size=2.0)),
        ("A2", 'AREA', dict(shape='RECTANGLE', size=2.0, size_y=0.5)),
        ("A3", 'AREA', dict(shape='DISK', size=1.5)),
        ("A4", 'AREA', dict(shape='ELLIPSE', size=1.0, size_y=3.0)),
    ]
    for name, kind, props in specs:
        data = bpy.data.lights.new(name, kind)
        data.energy = 40.0
        data.color = (1.0, 0.5, 0.25)
        for k, v in props.items():
            setattr(data, k, v)
        ob = bpy.data.objects.new(name, data)
        ob.location = (1, 2, 3)
        ob.rotation_euler = Euler((0.1, 0.2, 0.3))
        ob.scale = (1, 2, 1)
        scene.collection.objects.link(ob)
    bpy.context.view_layer.update()
    desc, _ = exported(scene)
    check(desc.light_count == len(specs), f"{desc.light_count} lights exported")
    infos = {desc.light_info(i)["name"]: desc.light_info(i) for i in range(desc.light_count)}
    for name, kind, props in specs:
        info = infos[name]
        ob = bpy.data.objects[name]
        check(info["type"] == kind, f"{name}: type {info['type']}")
        check(np.allclose(info["power"], (40.0, 20.0, 10.0)), f"{name}: power {info['power']}")
        check(np.allclose(np.array(info["matrix"]), np.array(ob.matrix_world), atol=1e-6),
              f"{name}: matrix_world (with scale) must pass unchanged")
        if kind in {'POINT', 'SPOT'}:
            check(math.isclose(info["radius"], props["shadow_soft_size"], rel_tol=1e-6), f"{name}: radius")
        if kind == 'SPOT':
            check(math.isclose(info["spot_size"], props["spot_size"], rel_tol=1e-6)
                  and math.isclose(info["spot_blend"], 0.4, rel_tol=1e-6), f"{name}: spot cone")
        if kind == 'SUN':
            check(math.isclose(info["angle"], props["angle"], rel_tol=1e-6), f"{name}: angle")
        if kind == 'AREA':
            want_y = props.get("size_y", props["size"])
            check(info["shape"] == props["shape"] and math.isclose(info["size_x"], props["size"])
                  and math.isclose(info["size_y"], want_y), f"{name}: area {info}")


def _surface_tree(owner, output_name="Material Output"):
    tree = owner.node_tree
    for node in list(tree.nodes):
        if node.name != output_name:
            tree.nodes.remove(node)
    return tree, tree.nodes[output_name]


def check_world():
    section("world")
    scene = reset()
    add_camera(scene)
    world = scene.world
    world.use_nodes = False
    world.color = (0.1, 0.2, 0.3)
    bpy.context.view_layer.update()
    desc, _ = exported(scene)
    check(np.allclose(desc.world_info()["background"], (0.1, 0.2, 0.3)), "world.color without nodes")

    world.use_nodes = True
    tree, out = _surface_tree(world, "World Output")
    bg = tree.nodes.new("ShaderNodeBackground")
    bg.inputs["Color"].default_value = (0.5, 0.25, 1.0, 1.0)
    bg.inputs["Strength"].default_value = 2.0
    reroute = tree.nodes.new("NodeReroute")
    tree.links.new(bg.outputs[0], reroute.inputs[0])
    tree.links.new(reroute.outputs[0], out.inputs["Surface"])
    bpy.context.view_layer.update()
    desc, warnings = exported(scene)
    check(np.allclose(desc.world_info()["background"], (1.0, 0.5, 2.0)),
          f"Background colour x strength through a reroute: {desc.world_info()}")
    check(not warnings, f"unexpected warnings {warnings}")

    sky = tree.nodes.new("ShaderNodeTexSky")
    tree.links.new(sky.outputs[0], bg.inputs["Color"])
    bpy.context.view_layer.update()
    desc, warnings = exported(scene)
    check(any("Sky Texture" in w and "World" in w for w in warnings),
          f"a linked colour must warn naming the node: {warnings}")
    check(np.allclose(desc.world_info()["background"], (1.0, 0.5, 2.0)),
          "a linked colour falls back to the socket's own value")


def make_material(name):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    tree, out = _surface_tree(mat)
    return mat, tree, out


def check_anisotropic_tangents():
    """Anisotropic closures carry Cycles' tangent: an unlinked Tangent input is the
    radial Z tangent (the mesh then carries its texture space), a Tangent node in UV
    Map mode asks for MikkTSpace tangents; isotropic materials ask for neither."""
    section("anisotropic tangents")
    scene = reset()
    add_camera(scene)
    bsdfs = {}
    for name, x in (("Radial", -2.0), ("UVTangent", 0.0), ("Isotropic", 2.0)):
        bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, location=(x, 0, 0))
        ob = bpy.context.object
        ob.name = ob.data.name = name
        mat, tree, out = make_material(name)
        if name == "UVTangent":
            node = tree.nodes.new("ShaderNodeBsdfAnisotropic")
            node.inputs["Anisotropy"].default_value = -0.4
            node.inputs["Rotation"].default_value = 0.2
            tangent = tree.nodes.new("ShaderNodeTangent")
            tangent.direction_type = 'UV_MAP'
            tangent.uv_map = ob.data.uv_layers[0].name
            tree.links.new(tangent.outputs[0], node.inputs["Tangent"])
        else:
            node = tree.nodes.new("ShaderNodeBsdfPrincipled")
            node.inputs["Anisotropic"].default_value = 0.7 if name == "Radial" else 0.0
            node.inputs["Anisotropic Rotation"].default_value = 0.25
        tree.links.new(node.outputs[0], out.inputs["Surface"])
        ob.data.materials.append(mat)
        bsdfs[name] = ob
    ob = bsdfs["Radial"]
    ob.data.use_auto_texspace = False
    ob.data.texspace_location = (0.1, 0.0, 0.0)  # a texture space of the user's
    desc, warnings = exported(scene)
    check(not warnings, f"unexpected warnings {warnings}")
    materials = {desc.material_info(i)["name"]: desc.material_info(i) for i in range(desc.material_count)}
    radial, uv, iso = materials["Radial"], materials["UVTangent"], materials["Isotropic"]
    check(radial["tangent"] == "RADIAL_Z", f"an unlinked Tangent is RADIAL_Z, got {radial['tangent']}")
    check(abs(radial["closures"][0]["anisotropic_rotation"] - 0.25) < 1e-6, "rotation exported")
    check(uv["tangent"] == "UV_MAP" and uv["closures"][0]["type"] == "ANISOTROPIC",
          f"Anisotropic BSDF with a UV tangent: {uv['tangent']}, {uv['closures'][0]['type']}")
    check(abs(uv["closures"][0]["anisotropic"] + 0.4) < 1e-6, "anisotropy exported")
    check(iso["tangent"] is None, f"an isotropic material has no tangent, got {iso['tangent']}")
    m_radial, m_uv, m_iso = (mesh_by_name(desc, n) for n in ("Radial", "UVTangent", "Isotropic"))
    check(m_radial["texture_space"] is not None and abs(m_radial["texture_space"][0][0] - 0.1) < 1e-6
          and m_radial["corner_tangents"] is None, "radial: texture space, no MikkTSpace tangents")
    check(m_uv["texture_space"] is None and m_uv["corner_tangents"] is not None,
          "UV tangent: MikkTSpace tangents, no texture space")
    check(m_iso["texture_space"] is None and m_iso["corner_tangents"] is None, "isotropic: neither")


def check_materials():
    section("materials")
    scene = reset()
    add_camera(scene)
    cases = []  # (material, expected closures (partial dicts), emission, base colour, warning)

    mat, tree, out = make_material("Diffuse")
    node = tree.nodes.new("ShaderNodeBsdfDiffuse")
    node.inputs["Color"].default_value = (0.2, 0.4, 0.6, 1)
    node.inputs["Roughness"].default_value = 0.3
    tree.links.new(node.outputs[0], out.inputs["Surface"])
    mat.pass_index = 7
    cases.append((mat, [dict(type="DIFFUSE", color=(0.2, 0.4, 0.6), roughness=0.3, weight=(1, 1, 1))],
                  (0, 0, 0), (0.2, 0.4, 0.6), None))

    mat, tree, out = make_material("Lamp")
    node = tree.nodes.new("ShaderNodeEmission")
    node.inputs["Color"].default_value = (1.0, 0.5, 0.25, 1)
    node.inputs["Strength"].default_value = 4.0
    tree.links.new(node.outputs[0], out.inputs["Surface"])
    cases.append((mat, [], (4.0, 2.0, 1.0), (0, 0, 0), None))

    mat, tree, out = make_material("Principled")
    node = tree.nodes.new("ShaderNodeBsdfPrincipled")
    node.inputs["Base Color"].default_value = (0.7, 0.1, 0.1, 1)
    node.inputs["Metallic"].default_value = 0.3
    node.inputs["Roughness"].default_value = 0.2
    node.inputs["Transmission"].default_value = 0.1
    node.inputs["IOR"].default_value = 1.33
    node.inputs["Emission"].default_value = (0.0, 1.0, 0.0, 1)
    node.inputs["Emission Strength"].default_value = 3.0
    node.distribution = 'MULTI_GGX'
    tree.links.new(node.outputs[0], out.inputs["Surface"])
    cases.append((mat, [dict(type="PRINCIPLED", color=(0.7, 0.1, 0.1), metallic=0.3, roughness=0.2,
                             transmission=0.1, ior=1.33, distribution="MULTI_GGX")],
                  (0.0, 3.0, 0.0), None, None))

    mat, tree, out = make_material("Metal")
    node = tree.nodes.new("ShaderNodeBsdfGlossy")
    node.distribution = 'BECKMANN'
    node.inputs["Roughness"].default_value = 0.15
    glass = tree.nodes.new("ShaderNodeBsdfGlass")
    glass.inputs["IOR"].default_value = 1.5
    add = tree.nodes.new("ShaderNodeAddShader")
    tree.links.new(node.outputs[0], add.inputs[0])
    tree.links.new(glass.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], out.inputs["Surface"])
    cases.append((mat, [dict(type="GLOSSY", distribution="BECKMANN", roughness=0.15),
                        dict(type="GLASS", ior=1.5)], (0, 0, 0), None, None))

    # A group holding a Diffuse BSDF whose colour comes from the group's input, fed
    # through a muted Mix Shader (pass-through) and a reroute; an RGB node outside.
    group = bpy.data.node_groups.new("Wrapped", 'ShaderNodeTree')
    group.inputs.new('NodeSocketColor', "Tint")
    group.outputs.new('NodeSocketShader', "Shader")
    gin, gout = group.nodes.new('NodeGroupInput'), group.nodes.new('NodeGroupOutput')
    diffuse = group.nodes.new("ShaderNodeBsdfDiffuse")
    group.links.new(gin.outputs["Tint"], diffuse.inputs["Color"])
    group.links.new(diffuse.outputs[0], gout.inputs["Shader"])
    mat, tree, out = make_material("Grouped")
    gnode = tree.nodes.new("ShaderNodeGroup")
    gnode.node_tree = group
    rgb = tree.nodes.new("ShaderNodeRGB")
    rgb.outputs[0].default_value = (0.3, 0.6, 0.9, 1)
    tree.links.new(rgb.outputs[0], gnode.inputs["Tint"])
    mix = tree.nodes.new("ShaderNodeMixShader")
    mix.mute = True
    tree.links.new(gnode.outputs[0], mix.inputs[1])
    reroute = tree.nodes.new("NodeReroute")
    tree.links.new(mix.outputs[0], reroute.inputs[0])
    tree.links.new(reroute.outputs[0], out.inputs["Surface"])
    cases.append((mat, [dict(type="DIFFUSE", color=(0.3, 0.6, 0.9))], (0, 0, 0), (0.3, 0.6, 0.9), None))

    mat, tree, out = make_material("Mixed")
    a = tree.nodes.new("ShaderNodeBsdfDiffuse")
    a.inputs["Color"].default_value = (1.0, 0.0, 0.0, 1)
    b = tree.nodes.new("ShaderNodeEmission")
    b.inputs["Strength"].default_value = 2.0
    mix = tree.nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = 0.25
    tree.links.new(a.outputs[0], mix.inputs[1])
    tree.links.new(b.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], out.inputs["Surface"])
    cases.append((mat, [dict(type="DIFFUSE", color=(1.0, 0.0, 0.0), weight=(0.75, 0.75, 0.75))],
                  (0.5, 0.5, 0.5), (0.75, 0.0, 0.0), None))

    mat, tree, out = make_material("Textured")
    node = tree.nodes.new("ShaderNodeBsdfDiffuse")
    node.inputs["Color"].default_value = (0.1, 0.2, 0.3, 1)
    tex = tree.nodes.new("ShaderNodeTexChecker")
    tree.links.new(tex.outputs[0], node.inputs["Color"])
    tree.links.new(node.outputs[0], out.inputs["Surface"])
    cases.append((mat, [dict(type="DIFFUSE", color=(0.1, 0.2, 0.3))], (0, 0, 0), None, "Checker Texture"))

    mat, tree, out = make_material("Cartoon")
    node = tree.nodes.new("ShaderNodeBsdfToon")
    node.name = "MyToon"
    tree.links.new(node.outputs[0], out.inputs["Surface"])
    cases.append((mat, [dict(type="DIFFUSE", color=(0.8, 0.8, 0.8))], (0, 0, 0), None, "MyToon"))

    mat = bpy.data.materials.new("NoNodes")
    mat.use_nodes = False
    mat.diffuse_color = (0.5, 0.6, 0.7, 1)
    cases.append((mat, [], (0, 0, 0), (0.5, 0.6, 0.7), None))

    for k, (mat, _, _, _, _) in enumerate(cases):
        bpy.ops.mesh.primitive_plane_add(location=(k * 3, 0, 0))
        bpy.context.object.data.materials.append(mat)
        bpy.context.object.name = f"Obj{mat.name}"
        bpy.context.object.pass_index = k + 1
    bpy.ops.mesh.primitive_plane_add(location=(0, 5, 0))
    bpy.context.object.name = "NoMaterial"
    bpy.context.view_layer.update()
    desc, warnings = exported(scene)
    mats = {desc.material_info(i)["name"]: desc.material_info(i) for i in range(desc.material_count)}
    for mat, closures, emission, base, warning in cases:
        info = mats.get(mat.name)
        check(info is not None, f"material {mat.name} not exported")
        if info is None:
            continue
        got = info["closures"]
        ok = len(got) == len(closures)
        for want, have in zip(closures, got):
            for key, value in want.items():
                if isinstance(value, str):
                    ok &= have[key] == value
                else:
                    ok &= bool(np.allclose(have[key], value, atol=1e-6))
        check(ok, f"material {mat.name}: closures {got}, want {closures}")
        check(np.allclose(info["emission"], emission, atol=1e-6),
              f"material {mat.name}: emission {info['emission']}, want {emission}")
        if base is not None:
            check(np.allclose(info["base_color"], base, atol=1e-6),
                  f"material {mat.name}: base colour {info['base_color']}, want {base}")
        if warning:
            check(any(warning in w and mat.name in w for w in warnings),
                  f"material {mat.name}: expected a warning naming '{warning}': {warnings}")
    check(mats["Diffuse"]["pass_index"] == 7, "material pass index")
    default = mats.get("Strata Default")
    check(default is not None and np.allclose(default["base_color"], 0.8), "default grey material")
    for i in range(desc.instance_count):
        inst = desc.instance_info(i)
        if inst["name"] == "NoMaterial":
            check(desc.material_info(inst["materials"][0])["name"] == "Strata Default",
                  "an object without material gets the default grey")
        if inst["name"] == "ObjDiffuse":
            check(inst["pass_index"] == 1, f"object pass index {inst['pass_index']}")


# ---- the render job through Blender ---------------------------------------------

def check_render_region():
    section("render region through the RenderEngine")
    scene = reset()
    add_camera(scene)
    bpy.ops.mesh.primitive_cube_add()
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = 333, 211, 37
    scene.strata.samples = 2
    seen = []
    original = strata_engine._run

    def spy(engine, depsgraph, region, result):
        seen.append(((region.full_width, region.full_height, region.x0, region.y0,
                      region.width, region.height), (result.resolution_x, result.resolution_y)))
        original(engine, depsgraph, region, result)

    strata_engine._run = spy
    try:
        for crop in (True, False):
            r.use_border, r.use_crop_to_border = True, crop
            r.border_min_x, r.border_max_x = 0.13, 0.71
            r.border_min_y, r.border_max_y = 0.27, 0.93
            seen.clear()
            result = bpy.ops.render.render()
            check(result == {'FINISHED'} and len(seen) == 1,
                  f"render with border (crop={crop}): {result}, engine ran {len(seen)} time(s)")
            if seen:
                (fw, fh, x0, y0, w, h), got = seen[0]
                check(got == (w, h), f"crop={crop}: Blender's result {got} vs region {w}x{h}")
                check((fw, fh, x0, y0, w, h) == (123, 78, 15, 21, 72, 51),
                      f"crop={crop}: region {(fw, fh, x0, y0, w, h)}")
                print(f"  crop={crop}: region {w}x{h} at ({x0}, {y0}) in {fw}x{fh}, result {got}")
    finally:
        strata_engine._run = original


class _PixelWriteEngine(bpy.types.RenderEngine):
    """Renders a small core scene and writes it into its RenderResult through one
    path ('pointer' or 'rect', from `mode`), timing the write. The caller verifies
    what Blender ended up with by saving the Render Result."""
    bl_idname = 'STRATA_PIXEL_WRITE_CHECK'
    bl_label = "Strata pixel write check"
    mode = 'pointer'
    repeats = 1
    outcome = {}

    def render(self, depsgraph):
        scene = depsgraph.scene_eval
        w, h = scene.render.resolution_x, scene.render.resolution_y
        # A lit quad seen at an angle: every pixel differs, so a misplaced or
        # flipped copy cannot pass the comparison.
        desc = core.SceneDesc()
        quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
        mesh = desc.add_mesh("quad", quad, np.array([0, 1, 2, 0, 2, 3], np.int32))
        desc.add_instance("quad", mesh, Matrix.Rotation(0.4, 4, 'X') @ Matrix.Rotation(0.3, 4, 'Y'))
        desc.add_light("lamp", 'POINT', Matrix.Translation((0.5, 0.3, 1.0)), (50.0, 40.0, 30.0))
        desc.set_camera(projection='PERSP', matrix=Matrix.Translation((0, 0, 4)),
                        half_width=0.2, half_height=0.2 * h / w)
        desc.set_world(background=(0.25, 0.5, 0.75))
        session = core.Session(desc, core.RenderSettings(samples=1), core.FilmDesc(w, h))
        session.start()
        session.wait(120.0)
        out = _PixelWriteEngine.outcome
        out.clear()
        out["expected"] = session.read_pass("Combined")
        result = self.begin_result(0, 0, w, h, layer=depsgraph.view_layer.name)
        try:
            rpass = result.layers[0].passes.find_by_name("Combined", "")
            # A header that is off by a few bytes must be refused.
            out["shifted"] = session.write_render_pass("Combined", rpass.as_pointer() + 8, w, h, 4)
            # The first write touches freshly allocated pages; later ones show the
            # copy itself. Both are reported.
            out["seconds"] = []
            for _ in range(_PixelWriteEngine.repeats):
                t0 = time.perf_counter()
                if _PixelWriteEngine.mode == 'pointer':
                    out["accepted"] = session.write_render_pass("Combined", rpass.as_pointer(), w, h, 4)
                else:
                    rpass.rect = session.read_pass("Combined").reshape(-1, 4)
                    out["accepted"] = True
                out["seconds"].append(time.perf_counter() - t0)
        finally:
            self.end_result(result)


def _saved_render_result(scene):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "result.exr")
        settings = scene.render.image_settings
        settings.file_format, settings.color_depth, settings.color_mode = 'OPEN_EXR', '32', 'RGBA'
        bpy.data.images["Render Result"].save_render(path, scene=scene)
        image = bpy.data.images.load(path, check_existing=False)
        try:
            w, h = image.size
            pixels = np.empty(w * h * 4, np.float32)
            image.pixels.foreach_get(pixels)
        finally:
            bpy.data.images.remove(image)
    return pixels.reshape(h, w, 4)


def check_render_metadata():
    section("render metadata in the multilayer EXR header; relMSE in the stats line")
    scene = reset()
    scene.strata.samples = 8
    add_camera(scene)
    scene.world.color = (0.5, 0.5, 0.5)
    bpy.ops.mesh.primitive_plane_add(size=4.0, location=(0, 0, 0))
    stats = []

    original = strata_engine.stats_line

    def spy(progress, cancelled=False):
        text = original(progress, cancelled)
        stats.append(text)
        return text

    strata_engine.stats_line = spy
    try:
        result = bpy.ops.render.render()
    finally:
        strata_engine.stats_line = original
    check(result == {'FINISHED'}, f"render returned {result}")
    check(any("relMSE\u2248" in t for t in stats),
          f"no relMSE estimate in the stats lines {stats[-2:]}")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "multilayer.exr")
        settings = scene.render.image_settings
        settings.file_format, settings.color_depth = 'OPEN_EXR_MULTILAYER', '32'
        bpy.data.images["Render Result"].save_render(path, scene=scene)
        info = subprocess.run(["oiiotool", "--info", "-v", path], capture_output=True,
                              text=True, check=True).stdout
    fields = {}
    for line in info.splitlines():
        key, _, value = line.strip().partition(": ")
        if key.startswith("strata."):
            fields[key] = value.strip('"')
    prefix = f"strata.{scene.view_layers[0].name}."
    for name in ("render_time", "samples", "samples_per_second", "rays_traced",
                 "rays_per_second", "memory_bytes", "bvh_memory_bytes", "relmse_estimate", "kernel"):
        check(prefix + name in fields, f"EXR header lacks {prefix + name}: {sorted(fields)}")
    if prefix + "samples" in fields:
        check(fields[prefix + "samples"] == "8", f"samples in the header: {fields[prefix + 'samples']}")
    if prefix + "relmse_estimate" in fields:
        rel = float(fields[prefix + "relmse_estimate"])
        check(math.isfinite(rel) and rel > 0, f"relMSE estimate in the header: {rel}")
    if prefix + "rays_traced" in fields:
        check(int(fields[prefix + "rays_traced"]) >= 64 * 48 * 8,
              f"rays traced {fields[prefix + 'rays_traced']} < one per sample")
    if prefix + "kernel" in fields:  # a plane of the default material: no scene feature bit
        kernel = fields[prefix + "kernel"]
        check(not {"surface detail", "dielectrics"} & set(kernel.split(", ")),
              f"kernel variant for a plain plane: {kernel}")
    print(f"  {len(fields)} strata.* header fields: {sorted(fields)}")


def check_pixel_write(width, height, timing):
    section(f"pixel write into a real {width}x{height} RenderPass")
    bpy.utils.register_class(_PixelWriteEngine)
    try:
        scene = reset()
        scene.render.engine = _PixelWriteEngine.bl_idname
        scene.render.resolution_x, scene.render.resolution_y = width, height
        add_camera(scene)
        times = {}
        _PixelWriteEngine.repeats = 5 if timing else 1
        for mode in ('pointer', 'rect'):
            _PixelWriteEngine.mode = mode
            bpy.ops.render.render()
            out = _PixelWriteEngine.outcome
            check(out.get("accepted"), f"{mode}: Blender's own RenderPass must be accepted")
            check(out.get("shifted") is False, f"{mode}: a shifted address must be refused")
            saved = _saved_render_result(scene)
            check(np.array_equal(saved, out["expected"]),
                  f"{mode}: the saved Render Result differs from the session's pixels "
                  f"(max |diff| {np.abs(saved - out['expected']).max():.3g})")
            times[mode] = out["seconds"]
        def ms(t):
            return f"first {t[0] * 1e3:.1f} ms, best {min(t) * 1e3:.1f} ms of {len(t)}"
        line = (f"{width}x{height} RGBA Combined: pointer path {ms(times['pointer'])}; "
                f"rect = ndarray path {ms(times['rect'])}")
        print("  " + line, flush=True)
        if timing:
            print("STRATA_TIMING " + line, flush=True)
    finally:
        bpy.utils.unregister_class(_PixelWriteEngine)


def check_registration():
    section("settings, panels and COMPAT_ENGINES")
    import addon_utils
    scene = reset()
    s = scene.strata
    defaults = (s.samples, s.seed, s.time_limit, s.max_bounces, s.diffuse_bounces,
                s.glossy_bounces, s.transmission_bounces, s.pixel_filter_type)
    check(defaults == (128, 0, 0.0, 12, 4, 4, 12, 'BLACKMAN_HARRIS') and
          math.isclose(s.filter_width, 1.5), f"scene.strata defaults {defaults}, {s.filter_width}")
    r = scene.render
    r.threads_mode = 'FIXED'
    r.threads = 3
    s.pixel_filter_type, s.filter_width, s.samples, s.seed = 'GAUSSIAN', 2.5, 9, 4
    settings = strata_engine.render_settings(scene)
    check((settings.threads, settings.filter, settings.filter_width, settings.samples, settings.seed)
          == (3, 'GAUSSIAN', 2.5, 9, 4), f"render settings from the scene: {settings!r}")
    r.threads_mode = 'AUTO'
    check(strata_engine.render_settings(scene).threads == 0, "AUTO threads must map to 0")
    check(not s.use_consistent_normals and
          strata_engine.render_settings(scene).shading_normals == 'VALID_REFLECTION',
          "smooth normals are bent as Cycles bends them by default")
    s.use_consistent_normals = True
    check(strata_engine.render_settings(scene).shading_normals == 'CONSISTENT',
          "scene.strata.use_consistent_normals = True must reach the core")
    check(s.normal_map_mode == 'CYCLES' and strata_engine.render_settings(scene).normal_map_mode == 'CYCLES',
          "normal maps shade as Cycles' by default")
    s.normal_map_mode = 'MICROFACET'
    check(strata_engine.render_settings(scene).normal_map_mode == 'MICROFACET',
          "scene.strata.normal_map_mode = 'MICROFACET' must reach the core")
    s.normal_map_mode = 'CYCLES'
    check(not s.watertight_intersection and not strata_engine.render_settings(scene).watertight_intersection,
          "ray queries use Embree's triangles by default")
    s.watertight_intersection = True
    check(strata_engine.render_settings(scene).watertight_intersection,
          "scene.strata.watertight_intersection = True must reach the core")
    s.watertight_intersection = False
    for name in ("STRATA_RENDER_PT_sampling", "STRATA_RENDER_PT_light_paths_max_bounces",
                 "STRATA_RENDER_PT_film", "STRATA_LIGHT_PT_light", "STRATA_LIGHT_PT_spot",
                 "STRATA_MATERIAL_PT_surface", "STRATA_WORLD_PT_surface"):
        check(hasattr(bpy.types, name), f"panel {name} not registered")
    shown = ("DATA_PT_lens", "DATA_PT_camera_dof", "DATA_PT_camera_dof_aperture",
             "EEVEE_MATERIAL_PT_context_material", "DATA_PT_context_light", "WORLD_PT_context_world",
             "RENDER_PT_format", "RENDER_PT_output", "DATA_PT_normals",
             "DATA_PT_uv_texture", "RENDER_PT_color_management")
    for name in shown:
        panel = getattr(bpy.types, name, None)
        check("STRATA" in getattr(panel, "COMPAT_ENGINES", ()), f"{name} must be shown for Strata")
    for name in ("DATA_PT_light", "NODE_DATA_PT_light", "DATA_PT_preview", "DATA_PT_EEVEE_light"):
        check('STRATA' not in getattr(bpy.types, name).COMPAT_ENGINES, f"{name} must not be shown")
    addon_utils.disable("strata")
    check('STRATA' not in bpy.types.DATA_PT_lens.COMPAT_ENGINES, "unregister must remove STRATA")
    check(not hasattr(bpy.types.Scene, "strata"), "unregister must remove scene.strata")
    addon_utils.enable("strata")
    check('STRATA' in bpy.types.DATA_PT_lens.COMPAT_ENGINES and hasattr(bpy.types.Scene, "strata"),
          "re-enabling must register again")


class _FakeLayout:
    """Stands in for UILayout (none exists under -b): records prop() calls, checking
    that each names a real RNA property, and accepts everything else."""

    def __init__(self, errors):
        self._errors = errors
        self.props = []

    def prop(self, data, name, **kwargs):
        if data is None or name not in data.bl_rna.properties:
            self._errors.append(f"prop({type(data).__name__}, {name!r}) is not an RNA property")
        self.props.append(name)
        return self

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return lambda *args, **kwargs: self

    def __setattr__(self, name, value):
        object.__setattr__(self, name, value)


class _FakeContext:
    def __init__(self, **kwargs):
        self.__dict__.update(kwargs)


def check_panels_draw():
    section("panels draw with real data (fake layout)")
    scene = reset()
    add_camera(scene)
    errors = []
    mat = bpy.data.materials.new("PanelMat")
    mat.use_nodes = True
    scene.world.use_nodes = True
    lights = [bpy.data.lights.new(k, k) for k in ('POINT', 'SPOT', 'SUN', 'AREA')]
    lights[3].shape = 'RECTANGLE'
    layer = bpy.context.view_layer
    layer.strata.light_path_passes.add().expression = "C D (L"
    ob = bpy.data.objects.new("PanelObject", bpy.data.meshes.new("PanelMesh"))
    drawn = 0
    for cls in bpy.types.Panel.__subclasses__():
        if not cls.__name__.startswith("STRATA_") or not getattr(cls, "is_registered", False):
            continue
        for light in lights:
            ctx = _FakeContext(scene=scene, engine='STRATA', light=light, material=mat,
                               world=scene.world, view_layer=layer, camera=scene.camera.data, object=ob)
            fake = _FakeContext(layout=_FakeLayout(errors))
            if not cls.poll(ctx):
                continue
            try:
                if hasattr(cls, "draw_header"):
                    cls.draw_header(fake, ctx)
                cls.draw(fake, ctx)
                drawn += 1
            except Exception as exc:  # noqa: BLE001 - any failure is a finding
                errors.append(f"{cls.__name__}.draw: {exc!r}")
    list_cls = bpy.types.STRATA_UL_light_path_passes
    list_cls.draw_item(None, None, _FakeLayout(errors), layer.strata, layer.strata.light_path_passes[0],
                       0, None, None, 0)
    check(drawn >= 10, f"only {drawn} panel draws ran")
    check(not errors, "panel draw problems:\n  " + "\n  ".join(sorted(set(errors))))
    print(f"  {drawn} panel draws")


def check_cancel():
    section("Esc keeps the partial image and ends the result")
    # The add-on was re-enabled above: use the registered class and its module.
    engine_class = next(c for c in bpy.types.RenderEngine.__subclasses__()
                        if getattr(c, "bl_idname", "") == 'STRATA' and c.is_registered)
    live_engine = sys.modules[engine_class.__module__.rsplit(".", 1)[0] + ".engine"]
    scene = reset()
    add_camera(scene)
    bpy.ops.mesh.primitive_cube_add()
    scene.strata.samples = 1 << 20
    scene.strata.time_limit = 30.0  # a broken cancel fails the check instead of hanging
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    started = time.monotonic()
    esc_after = 2.0  # > the preview interval, so one preview happens first

    class EscLater:
        """Stands in for the RenderEngine (RNA methods cannot be patched): Esc
        is 'pressed' `esc_after` seconds into the render."""

        def __init__(self, engine):
            self._engine = engine

        def test_break(self):
            return time.monotonic() - started > esc_after

        def __getattr__(self, name):
            return getattr(self._engine, name)

    written = []
    original_run, original_write = live_engine._run, live_engine.write_passes

    def run(engine, depsgraph, region, result):
        original_run(EscLater(engine), depsgraph, region, result)

    def write(session, result, region):
        written.append(session.progress())
        return original_write(session, result, region)

    # Previews as in the UI: every write before the final one is a preview.
    original_previews = live_engine._show_previews
    live_engine._show_previews = lambda: True
    live_engine._run, live_engine.write_passes = run, write
    try:
        result = bpy.ops.render.render()
    finally:
        live_engine._run, live_engine.write_passes = original_run, original_write
        live_engine._show_previews = original_previews
    elapsed = time.monotonic() - started
    if written:
        print(f"  stopped {elapsed - esc_after:.2f} s after Esc with {written[-1].samples_done} "
              f"samples; {len(written)} writes (previews + final)")
    check(result == {'FINISHED'}, f"a cancelled render must finish normally, got {result}")
    check(elapsed < 10.0, f"Esc must stop the render quickly (took {elapsed:.1f} s)")
    check(written and written[-1].cancelled and 0 < written[-1].samples_done < (1 << 20),
          f"the partial image must be written: {written[-1] if written else None}")
    check(len(written) >= 2 and not written[0].finished,
          f"previews must be written while rendering ({len(written)} writes)")


def check_passes():
    section("passes: registration, compositor sockets, path classes sum to Combined")
    live_engine = sys.modules["strata.engine"]
    scene = reset()
    add_camera(scene)
    bpy.ops.mesh.primitive_cube_add()
    bpy.ops.mesh.primitive_plane_add(size=20, location=(0, 0, -1))  # a floor: D D paths exist
    light = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", 'POINT'))
    light.location = (2, -3, 3)
    light.data.energy = 500
    scene.collection.objects.link(light)
    scene.world.color = (0.05, 0.05, 0.05)
    scene.strata.samples = 4
    layer = bpy.context.view_layer
    layer.use_pass_z = True
    layer.use_pass_diffuse_direct = True
    layer.strata.use_pass_path_classes = True
    bpy.ops.strata.light_path_pass_add()
    item = layer.strata.light_path_passes[0]
    item.name, item.expression = "TwoBounce", "C D D L"
    path_names = [name for name, _, _ in live_engine.default_path_passes()]
    want = ["Depth", "DiffDir"] + path_names + ["TwoBounce"]
    scene.use_nodes = True
    rl = scene.node_tree.nodes.new("CompositorNodeRLayers")
    sockets = {o.name for o in rl.outputs if o.enabled}
    check(all(n in sockets for n in want), f"compositor sockets {sorted(sockets)} lack some of {want}")
    seen = {}
    original = live_engine.write_passes

    def spy(session, result, region):
        out = original(session, result, region)
        seen["names"] = session.pass_names()
        seen["pixels"] = {n: session.read_pass(n) for n in session.pass_names()}
        seen["result"] = [p.name for p in result.layers[0].passes]
        seen["written"] = out
        return out

    live_engine.write_passes = spy
    try:
        result = bpy.ops.render.render()
    finally:
        live_engine.write_passes = original
    check(result == {'FINISHED'}, f"render with passes returned {result}")
    check(all(n in seen.get("names", []) for n in want), f"session passes {seen.get('names')}")
    check(all(n in seen.get("result", []) for n in want), f"result passes {seen.get('result')}")
    if "pixels" in seen:
        px = seen["pixels"]
        total = sum(px[n] for n in path_names)
        check(np.allclose(total, px["Combined"][..., :3], rtol=1e-4, atol=1e-6),
              "the path-class passes must sum to Combined")
        check(px["TwoBounce"].max() > 0 and px["Depth"].shape[-1] == 1, "user LPE and Depth pass")
        _, fast, slow = seen["written"]
        check(fast == len(want) + 1 and slow == 0, f"passes written by pointer {fast}, by rect {slow}")
        print(f"  {len(want) + 1} passes written by pointer")
    item.expression = "C D (L"
    try:
        bpy.ops.render.render()
        check(False, "an invalid light path expression must fail the render")
    except RuntimeError as exc:
        check("TwoBounce" in str(exc) and "C D (L" in str(exc), f"message must name the pass: {exc}")
    item.use = False
    layer.strata.use_pass_path_classes = False
    layer.use_pass_z = layer.use_pass_diffuse_direct = False


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    timing = "--timing" in argv
    check_camera_math()
    check_camera_render()
    check_dof()
    check_meshes()
    check_normals_same_on_every_load()
    check_instancing()
    check_lights()
    check_world()
    check_materials()
    check_anisotropic_tangents()
    check_render_region()
    check_registration()
    check_panels_draw()
    check_cancel()
    check_passes()
    check_render_metadata()
    check_pixel_write(1920 if timing else 320, 1080 if timing else 180, timing)
    check_nan_vertex_renders_with_a_warning()
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed:")
        for f in FAILURES:
            print("  " + f)
        sys.exit(1)
    print("all add-on checks passed")


main()
