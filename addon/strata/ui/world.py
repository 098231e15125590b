"""World properties: the surface shader of the active World Output (the background
Strata renders), or the world colour without nodes."""
import bpy

from .base import StrataPanel
from .material import draw_node_input


class STRATA_WORLD_PT_surface(StrataPanel, bpy.types.Panel):
    bl_label = "Surface"
    bl_context = "world"

    @classmethod
    def poll(cls, context):
        return context.world is not None and super().poll(context)

    def draw(self, context):
        layout = self.layout
        world = context.world
        layout.prop(world, "use_nodes", icon='NODETREE')
        layout.separator()
        layout.use_property_split = True
        if world.use_nodes and world.node_tree is not None:
            draw_node_input(layout, world.node_tree, "Surface")
        else:
            layout.prop(world, "color")


classes = (
    STRATA_WORLD_PT_surface,
)
