"""Render passes: registration, compositor sockets, path classes summing to
Combined, a user light path expression, and an invalid expression failing the render."""
import sys

import bpy
import numpy as np

from harness import AddonTestCase, add_camera, check, render_spying, reset, section


class PassTest(AddonTestCase):
    """Passes through the render job."""

    def test_passes(self):
        """Depth, DiffDir, the path classes and a user LPE have compositor sockets and are
        in the session and the result; the path classes sum to Combined; every pass is
        written by pointer; an invalid expression fails the render naming the pass.
        """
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

        def spy(original, session, result, region):
            out = original(session, result, region)
            seen["names"] = session.pass_names()
            seen["pixels"] = {n: session.read_pass(n) for n in session.pass_names()}
            seen["result"] = [p.name for p in result.layers[0].passes]
            seen["written"] = out
            return out

        result = render_spying(live_engine, "write_passes", spy)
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
