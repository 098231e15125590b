"""Light export: every lamp type with its power, matrix, radius, cone, angle and
area shape."""
import math

import bpy
import numpy as np
from mathutils import Euler

from harness import AddonTestCase, add_camera, check, exported, reset, section


class LightTest(AddonTestCase):
    """Lights as the exporters put them into a SceneDesc."""

    def test_every_lamp_type(self):
        """Point, spot, sun and the four area shapes export with type, power (energy x
        colour), matrix_world unchanged, radius, spot cone, sun angle and area size.
        """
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
