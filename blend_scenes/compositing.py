"""Builds compositing.blend next to this script: the caustic scene (caustic.py) with a
compositor node tree that relights the image from Strata's path-class passes. It
shows a user what the passes are for: change the light after rendering, without
rendering again.

    BLENDER_USER_SCRIPTS=<build>/blender_user_scripts blender -b --factory-startup \
        --addons strata --python blend_scenes/compositing.py [-- OTHER_PATH.blend]
    # then, like any .blend (the composite is what -f writes):
    blender -b blend_scenes/compositing.blend -o //relit_ -f 1

Run it with the add-on enabled: the Render Layers node has sockets for Strata's
passes only while the STRATA engine registers them, and the links to those sockets
are saved only if they exist when the file is written.

The tree rebuilds the image from the seven default passes, which sum exactly to
Combined, changing two of them:

    Composite = Emission + Environment + Diffuse Direct
              + Diffuse Indirect x INDIRECT_TINT     (bounced light warmed)
              + Caustic x 2                          (focused light doubled)
              + Glossy Direct + Glossy Indirect

With the tint at white and the gain at 1 it would give Combined back. Nodes: Mix
(Add, factor 1, no clamping) to sum, Mix (Multiply) by an RGB node for the tint,
Caustic added to itself for the gain; a frame labels each step. A Viewer node shows
Combined unchanged beside the result.
"""
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import caustic  # noqa: E402

INDIRECT_TINT = (1.0, 0.75, 0.5)
CAUSTIC_GAIN = 2.0   # realised as Caustic + Caustic
PATH_PASSES = ("Emission", "Environment", "Diffuse Direct", "Diffuse Indirect", "Caustic",
               "Glossy Direct", "Glossy Indirect")


def _mix(tree, blend_type, a, b, location, label):
    node = tree.nodes.new("CompositorNodeMixRGB")
    node.blend_type = blend_type
    node.use_clamp = False
    node.use_alpha = False
    node.inputs["Fac"].default_value = 1.0
    node.label = label
    node.location = location
    tree.links.new(a, node.inputs[1])
    tree.links.new(b, node.inputs[2])
    return node.outputs["Image"]


def build_compositor(scene):
    """The relighting tree. Needs the Render Layers node to show Strata's passes (the
    engine STRATA with path-class passes on the view layer)."""
    scene.use_nodes = True
    scene.render.use_compositing = True
    tree = scene.node_tree
    tree.nodes.clear()
    rl = tree.nodes.new("CompositorNodeRLayers")
    rl.scene, rl.layer = scene, scene.view_layers[0].name
    rl.location = (-600, 0)
    scene.view_layers[0].update_render_passes()
    out = {s.name: s for s in rl.outputs if s.enabled}
    missing = [n for n in PATH_PASSES if n not in out]
    if missing:
        raise RuntimeError(f"the Render Layers node has no socket for {missing}: build this "
                           "file with the Strata add-on enabled (--addons strata)")

    tint = tree.nodes.new("CompositorNodeRGB")
    tint.outputs[0].default_value = (*INDIRECT_TINT, 1.0)
    tint.label = "Indirect tint"
    tint.location = (-350, -350)

    x = -300
    acc = _mix(tree, 'ADD', out["Emission"], out["Environment"], (x, 300), "Emission + Environment")
    acc = _mix(tree, 'ADD', acc, out["Diffuse Direct"], (x + 180, 300), "+ Diffuse Direct")
    warm = _mix(tree, 'MULTIPLY', out["Diffuse Indirect"], tint.outputs[0], (x, -200),
                "Diffuse Indirect x tint")
    acc = _mix(tree, 'ADD', acc, warm, (x + 360, 300), "+ tinted Diffuse Indirect")
    doubled = _mix(tree, 'ADD', out["Caustic"], out["Caustic"], (x, 0), "Caustic x 2")
    acc = _mix(tree, 'ADD', acc, doubled, (x + 540, 300), "+ Caustic x 2")
    acc = _mix(tree, 'ADD', acc, out["Glossy Direct"], (x + 720, 300), "+ Glossy Direct")
    acc = _mix(tree, 'ADD', acc, out["Glossy Indirect"], (x + 900, 300), "+ Glossy Indirect")

    composite = tree.nodes.new("CompositorNodeComposite")
    composite.use_alpha = True
    composite.location = (x + 1100, 300)
    tree.links.new(acc, composite.inputs["Image"])
    viewer = tree.nodes.new("CompositorNodeViewer")
    viewer.location = (x + 1100, -100)
    viewer.label = "Combined, unchanged"
    tree.links.new(out["Image"], viewer.inputs["Image"])

    frame = tree.nodes.new("NodeFrame")
    frame.label = "Relight from Strata's path passes: caustics x 2, indirect light warmed"
    for node in tree.nodes:
        if node not in (rl, frame):
            node.parent = frame
    return tree


def build():
    scene = caustic.build()
    scene.name = "Compositing"
    if not hasattr(scene.view_layers[0], "strata"):
        raise RuntimeError("compositing.py needs the Strata add-on: run with --addons strata")
    build_compositor(scene)
    return scene


if __name__ == "__main__":
    build()
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    caustic.save(os.path.abspath(args[0]) if args else os.path.join(HERE, "compositing.blend"))
