"""The exported camera: its frame against bpy_extras' world_to_camera_view, a
lamp rendered on the pixel world_to_camera_view names, and depth of field."""
import math

import bpy
import numpy as np
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Matrix, Vector

import strata.engine as strata_engine

from harness import AddonTestCase, add_camera, check, core, exported, reset, section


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


class CameraTest(AddonTestCase):
    """The camera as the exporters put it into a SceneDesc."""

    def test_frame_against_world_to_camera_view(self):
        """Sensor fits, shifts, pixel aspects, percentages, scaled camera objects and
        orthographic cameras project 25 random points as world_to_camera_view does
        (within 1e-5 of the frame).
        """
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

    def test_lamp_lands_on_named_pixel(self):
        """A small emissive square renders (perspective and orthographic, shifted) within
        0.75 px of where world_to_camera_view puts it.
        """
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

    def test_depth_of_field(self):
        """Aperture radius, focus distance (from a focus object and from a distance) and
        the aperture's shape are exported; use_dof off gives a pinhole.
        """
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
