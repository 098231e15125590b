"""Hard case where normal maps meet the shadow terminator: the smooth-shaded low-poly
white diffuse sphere of terminator.py, with UVs and a tangent-space normal map of
cones (normalmap_furnace.py's, tilting up to `max_tilt_deg`), under the same grazing
sun in a black world. A 12-segment sphere's facets are up to 15 degrees from its
interpolated normals, so whatever a renderer measures the mapped normal's tilt
against (Cycles: the interpolated normal, in its bump shadowing term) decides how
the lit side darkens towards the terminator.

    build_normalmap_terminator(scene, image_dir, segments=12, max_tilt_deg=30)

The map is saved as a PNG into `image_dir`. Shadow Terminator Geometry Offset is 0
(the remedy is not what this scene is about). Used by
tests/blender/test_hard_normalmap_terminator.py. Run inside Blender."""
import os

import bpy

from normalmap_furnace import cone_map_image, tangent_normal_map
from scene_parts import diffuse_material
from terminator import build_terminator


def build_normalmap_terminator(scene, image_dir, segments=12, max_tilt_deg=30.0):
    ob = build_terminator(scene, segments, geometry_offset=0.0)
    # terminator.py's sphere has no UVs; Blender's UV sphere of the same resolution does.
    bpy.data.objects.remove(ob)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=segments, ring_count=max(segments // 2, 3), radius=1.0)
    ob = bpy.context.object
    ob.name = "BumpySphere"
    bpy.ops.object.shade_smooth()
    if hasattr(ob, "cycles"):
        ob.cycles.shadow_terminator_geometry_offset = 0.0

    image = cone_map_image("TerminatorCones", os.path.join(image_dir, f"terminator_cones_{int(max_tilt_deg)}.png"),
                           max_tilt_deg)

    mat = diffuse_material("WhiteBumps", (1.0, 1.0, 1.0))
    diffuse = next(n for n in mat.node_tree.nodes if n.type == 'BSDF_DIFFUSE')
    tangent_normal_map(mat.node_tree, image, diffuse, 'Linear')
    ob.data.materials.append(mat)
    return ob
