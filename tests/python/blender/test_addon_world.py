"""World export: world.color without nodes, a Background node through a reroute, and
a linked colour that falls back to the socket's value with a warning."""
import bpy
import numpy as np

from harness import AddonTestCase, add_camera, check, exported, reset, section, surface_tree


class WorldTest(AddonTestCase):
    """The world as the exporters put it into a SceneDesc."""

    def test_world_background(self):
        """world.color without nodes; Background colour x strength through a reroute; a
        Sky Texture on the colour warns naming the node and the socket's value is used.
        """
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
        tree, out = surface_tree(world, "World Output")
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
