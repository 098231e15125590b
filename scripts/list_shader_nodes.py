"""Prints every shader node class of this Blender, grouped as the shader editor's Add
menu groups them, then the ShaderNode classes the menu does not offer (legacy nodes
kept for old files, group plumbing).

    blender -b --factory-startup --python scripts/list_shader_nodes.py

One line per node: group, bl_idname, label and, where the menu shows the node only
for some engines or trees, the name of the menu's poll function (docs/nodes.md).
"""
import bpy
import nodeitems_builtins


def menu_nodes():
    """(group, bl_idname, label, poll) for each entry of the Add menu's shader groups."""
    rows = []
    for category in nodeitems_builtins.shader_node_categories:
        items = category.items(None) if callable(category.items) else category.items
        for item in items:
            idname = getattr(item, "nodetype", None)
            if idname is None or not idname.startswith("ShaderNode"):
                continue  # group instances, frames and reroutes
            poll = item.poll.__name__ if getattr(item, "poll", None) else ""
            rows.append((category.name, idname, item.label, poll))
    return rows


def shader_node_classes():
    """Every registered subclass of bpy.types.ShaderNode, by bl_idname."""
    classes = {}
    for name in dir(bpy.types):
        cls = getattr(bpy.types, name)
        if isinstance(cls, type) and issubclass(cls, bpy.types.ShaderNode) and cls is not bpy.types.ShaderNode:
            classes[cls.bl_rna.identifier] = cls.bl_rna.name
    return classes


def main():
    rows = menu_nodes()
    for group, idname, label, poll in rows:
        print(f"{group}\t{idname}\t{label}\t{poll}")
    in_menu = {idname for _, idname, _, _ in rows}
    for idname, label in sorted(shader_node_classes().items()):
        if idname not in in_menu:
            print(f"(not in the Add menu)\t{idname}\t{label}\t")


main()
