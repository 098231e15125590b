"""Material node translation: closures, emission, base colour and warnings of node
trees (groups, muted and mixed shaders, textures, unsupported nodes); the default
material; pass indices; the tangents anisotropic closures ask for."""
import bpy
import numpy as np

from harness import (AddonTestCase, add_camera, check, exported, make_material, mesh_by_name,
                     reset, section)


class MaterialTest(AddonTestCase):
    """Materials as the exporters put them into a SceneDesc."""

    def test_node_trees(self):
        """Each case's closures, emission and base colour; a warning naming the node for
        linked textures and unsupported nodes; material and object pass indices; the
        default grey material for an object without one.
        """
        section("materials")
        scene = reset()
        add_camera(scene)
        cases = []  # (material, expected closures (partial dicts), emission, base colour, warning)

        mat, tree, out = make_material("Diffuse")
        node = tree.nodes.new("ShaderNodeBsdfDiffuse")
        node.inputs["Color"].default_value = (0.2, 0.4, 0.6, 1)
        node.inputs["Roughness"].default_value = 0.3
        tree.links.new(node.outputs[0], out.inputs["Surface"])
        mat.pass_index = 7
        cases.append((mat, [dict(type="DIFFUSE", color=(0.2, 0.4, 0.6), roughness=0.3, weight=(1, 1, 1))],
                      (0, 0, 0), (0.2, 0.4, 0.6), None))

        mat, tree, out = make_material("Lamp")
        node = tree.nodes.new("ShaderNodeEmission")
        node.inputs["Color"].default_value = (1.0, 0.5, 0.25, 1)
        node.inputs["Strength"].default_value = 4.0
        tree.links.new(node.outputs[0], out.inputs["Surface"])
        cases.append((mat, [], (4.0, 2.0, 1.0), (0, 0, 0), None))

        mat, tree, out = make_material("Principled")
        node = tree.nodes.new("ShaderNodeBsdfPrincipled")
        node.inputs["Base Color"].default_value = (0.7, 0.1, 0.1, 1)
        node.inputs["Metallic"].default_value = 0.3
        node.inputs["Roughness"].default_value = 0.2
        node.inputs["Transmission"].default_value = 0.1
        node.inputs["IOR"].default_value = 1.33
        node.inputs["Emission"].default_value = (0.0, 1.0, 0.0, 1)
        node.inputs["Emission Strength"].default_value = 3.0
        node.distribution = 'MULTI_GGX'
        tree.links.new(node.outputs[0], out.inputs["Surface"])
        cases.append((mat, [dict(type="PRINCIPLED", color=(0.7, 0.1, 0.1), metallic=0.3, roughness=0.2,
                                 transmission=0.1, ior=1.33, distribution="MULTI_GGX")],
                      (0.0, 3.0, 0.0), None, None))

        mat, tree, out = make_material("Metal")
        node = tree.nodes.new("ShaderNodeBsdfGlossy")
        node.distribution = 'BECKMANN'
        node.inputs["Roughness"].default_value = 0.15
        glass = tree.nodes.new("ShaderNodeBsdfGlass")
        glass.inputs["IOR"].default_value = 1.5
        add = tree.nodes.new("ShaderNodeAddShader")
        tree.links.new(node.outputs[0], add.inputs[0])
        tree.links.new(glass.outputs[0], add.inputs[1])
        tree.links.new(add.outputs[0], out.inputs["Surface"])
        cases.append((mat, [dict(type="GLOSSY", distribution="BECKMANN", roughness=0.15),
                            dict(type="GLASS", ior=1.5)], (0, 0, 0), None, None))

        # A group holding a Diffuse BSDF whose colour comes from the group's input, fed
        # through a muted Mix Shader (pass-through) and a reroute; an RGB node outside.
        group = bpy.data.node_groups.new("Wrapped", 'ShaderNodeTree')
        group.inputs.new('NodeSocketColor', "Tint")
        group.outputs.new('NodeSocketShader', "Shader")
        gin, gout = group.nodes.new('NodeGroupInput'), group.nodes.new('NodeGroupOutput')
        diffuse = group.nodes.new("ShaderNodeBsdfDiffuse")
        group.links.new(gin.outputs["Tint"], diffuse.inputs["Color"])
        group.links.new(diffuse.outputs[0], gout.inputs["Shader"])
        mat, tree, out = make_material("Grouped")
        gnode = tree.nodes.new("ShaderNodeGroup")
        gnode.node_tree = group
        rgb = tree.nodes.new("ShaderNodeRGB")
        rgb.outputs[0].default_value = (0.3, 0.6, 0.9, 1)
        tree.links.new(rgb.outputs[0], gnode.inputs["Tint"])
        mix = tree.nodes.new("ShaderNodeMixShader")
        mix.mute = True
        tree.links.new(gnode.outputs[0], mix.inputs[1])
        reroute = tree.nodes.new("NodeReroute")
        tree.links.new(mix.outputs[0], reroute.inputs[0])
        tree.links.new(reroute.outputs[0], out.inputs["Surface"])
        cases.append((mat, [dict(type="DIFFUSE", color=(0.3, 0.6, 0.9))], (0, 0, 0), (0.3, 0.6, 0.9), None))

        mat, tree, out = make_material("Mixed")
        a = tree.nodes.new("ShaderNodeBsdfDiffuse")
        a.inputs["Color"].default_value = (1.0, 0.0, 0.0, 1)
        b = tree.nodes.new("ShaderNodeEmission")
        b.inputs["Strength"].default_value = 2.0
        mix = tree.nodes.new("ShaderNodeMixShader")
        mix.inputs["Fac"].default_value = 0.25
        tree.links.new(a.outputs[0], mix.inputs[1])
        tree.links.new(b.outputs[0], mix.inputs[2])
        tree.links.new(mix.outputs[0], out.inputs["Surface"])
        cases.append((mat, [dict(type="DIFFUSE", color=(1.0, 0.0, 0.0), weight=(0.75, 0.75, 0.75))],
                      (0.5, 0.5, 0.5), (0.75, 0.0, 0.0), None))

        # A colour that varies over the surface: the core compiles the graph into a
        # shading program (its closures' constant parts are the base).
        mat, tree, out = make_material("Textured")
        node = tree.nodes.new("ShaderNodeBsdfDiffuse")
        node.inputs["Color"].default_value = (0.1, 0.2, 0.3, 1)
        tex = tree.nodes.new("ShaderNodeTexCoord")
        tree.links.new(tex.outputs["UV"], node.inputs["Color"])
        tree.links.new(node.outputs[0], out.inputs["Surface"])
        cases.append((mat, [dict(type="DIFFUSE")], (0, 0, 0), None, None))

        mat, tree, out = make_material("Cartoon")
        node = tree.nodes.new("ShaderNodeBsdfToon")
        node.name = "MyToon"
        tree.links.new(node.outputs[0], out.inputs["Surface"])
        cases.append((mat, [dict(type="DIFFUSE", color=(0.8, 0.8, 0.8))], (0, 0, 0), None, "MyToon"))

        mat = bpy.data.materials.new("NoNodes")
        mat.use_nodes = False
        mat.diffuse_color = (0.5, 0.6, 0.7, 1)
        cases.append((mat, [], (0, 0, 0), (0.5, 0.6, 0.7), None))

        for k, (mat, _, _, _, _) in enumerate(cases):
            bpy.ops.mesh.primitive_plane_add(location=(k * 3, 0, 0))
            bpy.context.object.data.materials.append(mat)
            bpy.context.object.name = f"Obj{mat.name}"
            bpy.context.object.pass_index = k + 1
        bpy.ops.mesh.primitive_plane_add(location=(0, 5, 0))
        bpy.context.object.name = "NoMaterial"
        bpy.context.view_layer.update()
        desc, warnings = exported(scene)
        mats = {desc.material_info(i)["name"]: desc.material_info(i) for i in range(desc.material_count)}
        for mat, closures, emission, base, warning in cases:
            info = mats.get(mat.name)
            check(info is not None, f"material {mat.name} not exported")
            if info is None:
                continue
            got = info["closures"]
            ok = len(got) == len(closures)
            for want, have in zip(closures, got):
                for key, value in want.items():
                    if isinstance(value, str):
                        ok &= have[key] == value
                    else:
                        ok &= bool(np.allclose(have[key], value, atol=1e-6))
            check(ok, f"material {mat.name}: closures {got}, want {closures}")
            check(np.allclose(info["emission"], emission, atol=1e-6),
                  f"material {mat.name}: emission {info['emission']}, want {emission}")
            if base is not None:
                check(np.allclose(info["base_color"], base, atol=1e-6),
                      f"material {mat.name}: base colour {info['base_color']}, want {base}")
            if warning:
                check(any(warning in w and mat.name in w for w in warnings),
                      f"material {mat.name}: expected a warning naming '{warning}': {warnings}")
        check(mats["Diffuse"]["pass_index"] == 7, "material pass index")
        check(mats["Textured"]["program_instructions"] > 0 and mats["Diffuse"]["program_instructions"] == 0,
              "a varying graph is a shading program, a constant one is not")
        default = mats.get("Strata Default")
        check(default is not None and np.allclose(default["base_color"], 0.8), "default grey material")
        for i in range(desc.instance_count):
            inst = desc.instance_info(i)
            if inst["name"] == "NoMaterial":
                check(desc.material_info(inst["materials"][0])["name"] == "Strata Default",
                      "an object without material gets the default grey")
            if inst["name"] == "ObjDiffuse":
                check(inst["pass_index"] == 1, f"object pass index {inst['pass_index']}")

    def test_anisotropic_tangents(self):
        """Anisotropic closures carry Cycles' tangent: an unlinked Tangent input is the
        radial Z tangent (the mesh then carries its texture space), a Tangent node in UV
        Map mode asks for MikkTSpace tangents; isotropic materials ask for neither.
        """
        section("anisotropic tangents")
        scene = reset()
        add_camera(scene)
        bsdfs = {}
        for name, x in (("Radial", -2.0), ("UVTangent", 0.0), ("Isotropic", 2.0)):
            bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, location=(x, 0, 0))
            ob = bpy.context.object
            ob.name = ob.data.name = name
            mat, tree, out = make_material(name)
            if name == "UVTangent":
                node = tree.nodes.new("ShaderNodeBsdfAnisotropic")
                node.inputs["Anisotropy"].default_value = -0.4
                node.inputs["Rotation"].default_value = 0.2
                tangent = tree.nodes.new("ShaderNodeTangent")
                tangent.direction_type = 'UV_MAP'
                tangent.uv_map = ob.data.uv_layers[0].name
                tree.links.new(tangent.outputs[0], node.inputs["Tangent"])
            else:
                node = tree.nodes.new("ShaderNodeBsdfPrincipled")
                node.inputs["Anisotropic"].default_value = 0.7 if name == "Radial" else 0.0
                node.inputs["Anisotropic Rotation"].default_value = 0.25
            tree.links.new(node.outputs[0], out.inputs["Surface"])
            ob.data.materials.append(mat)
            bsdfs[name] = ob
        ob = bsdfs["Radial"]
        ob.data.use_auto_texspace = False
        ob.data.texspace_location = (0.1, 0.0, 0.0)  # a texture space of the user's
        desc, warnings = exported(scene)
        check(not warnings, f"unexpected warnings {warnings}")
        materials = {desc.material_info(i)["name"]: desc.material_info(i) for i in range(desc.material_count)}
        radial, uv, iso = materials["Radial"], materials["UVTangent"], materials["Isotropic"]
        check(radial["tangent"] == "RADIAL_Z", f"an unlinked Tangent is RADIAL_Z, got {radial['tangent']}")
        check(abs(radial["closures"][0]["anisotropic_rotation"] - 0.25) < 1e-6, "rotation exported")
        check(uv["tangent"] == "UV_MAP" and uv["closures"][0]["type"] == "ANISOTROPIC",
              f"Anisotropic BSDF with a UV tangent: {uv['tangent']}, {uv['closures'][0]['type']}")
        check(abs(uv["closures"][0]["anisotropic"] + 0.4) < 1e-6, "anisotropy exported")
        check(iso["tangent"] is None, f"an isotropic material has no tangent, got {iso['tangent']}")
        m_radial, m_uv, m_iso = (mesh_by_name(desc, n) for n in ("Radial", "UVTangent", "Isotropic"))
        check(m_radial["texture_space"] is not None and abs(m_radial["texture_space"][0][0] - 0.1) < 1e-6
              and m_radial["corner_tangents"] is None, "radial: texture space, no MikkTSpace tangents")
        check(m_uv["texture_space"] is None and m_uv["corner_tangents"] is not None,
              "UV tangent: MikkTSpace tangents, no texture space")
        check(m_iso["texture_space"] is None and m_iso["corner_tangents"] is None, "isotropic: neither")
