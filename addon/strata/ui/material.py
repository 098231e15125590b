"""Material properties: the surface shader of the active Material Output (target
ALL or CYCLES, the one Strata renders), drawn as a node view the user can edit."""
import bpy
from bpy_extras.node_utils import find_node_input

from .base import StrataPanel


def draw_node_input(layout, tree, input_name):
    """Draws the tree behind `input_name` of the output Strata uses."""
    node = tree.get_output_node('CYCLES')
    if node is None:
        layout.label(text="No output node")
        return
    socket = find_node_input(node, input_name)
    if socket is None:
        layout.label(text="Incompatible output node")
        return
    layout.template_node_view(tree, node, socket)


class STRATA_MATERIAL_PT_surface(StrataPanel, bpy.types.Panel):
    bl_label = "Surface"
    bl_context = "material"

    @classmethod
    def poll(cls, context):
        mat = context.material
        return mat is not None and not mat.grease_pencil and super().poll(context)

    def draw(self, context):
        layout = self.layout
        mat = context.material
        layout.prop(mat, "use_nodes", icon='NODETREE')
        layout.separator()
        layout.use_property_split = True
        if mat.use_nodes and mat.node_tree is not None:
            draw_node_input(layout, mat.node_tree, "Surface")
        else:
            layout.prop(mat, "diffuse_color", text="Base Color")


classes = (
    STRATA_MATERIAL_PT_surface,
)
