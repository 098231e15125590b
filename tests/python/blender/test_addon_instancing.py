"""Instancing shares meshes (linked duplicates, collection instances, geometry
nodes); curves, text and metaballs export; hidden and empty meshes do not."""
import bpy

from harness import AddonTestCase, add_camera, check, rendered, reset, section


class InstancingTest(AddonTestCase):
    """Instances and non-mesh objects in a real render's export."""

    def test_instances_share_meshes(self):
        """4 linked duplicates, 4 collection instances and 4 geometry-node instances each
        share one mesh (15 instances); a hidden-for-render object and an empty mesh are
        not exported; no warnings.
        """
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
