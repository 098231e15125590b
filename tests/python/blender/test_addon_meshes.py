"""Mesh export: normals, UV maps and material slots; smooth normals the same bits on
every load of a file; a NaN vertex dropped with a warning under `blender -b`."""
import math
import os
import subprocess
import tempfile

import bpy
import numpy as np

from harness import AddonTestCase, add_camera, check, exported, mesh_by_name, reset, section


class MeshTest(AddonTestCase):
    """Meshes as the exporters put them into a SceneDesc."""

    def test_normals_uvs_material_slots(self):
        """Flat meshes export without normals, smooth ones with Blender's vertex normals,
        auto smooth and mixed meshes with split normals; the active render UV map is
        exported; material indices are clamped to the slot count.
        """
        section("mesh normals, UVs, material slots")
        scene = reset()
        add_camera(scene)
        bpy.ops.mesh.primitive_cube_add(location=(-3, 0, 0))
        flat = bpy.context.object
        flat.data.name = "FlatCube"
        bpy.ops.mesh.primitive_uv_sphere_add(location=(0, 0, 0), segments=16, ring_count=8)
        smooth = bpy.context.object
        smooth.data.name = "SmoothSphere"
        bpy.ops.object.shade_smooth()
        bpy.ops.mesh.primitive_cube_add(location=(3, 0, 0))
        auto = bpy.context.object
        auto.data.name = "AutoCube"
        bpy.ops.object.shade_smooth()
        auto.data.use_auto_smooth = True
        auto.data.auto_smooth_angle = math.radians(30)
        bpy.ops.mesh.primitive_cylinder_add(location=(0, 3, 0), vertices=8)
        mixed = bpy.context.object
        mixed.data.name = "MixedCylinder"
        flags = np.zeros(len(mixed.data.polygons), bool)
        flags[: len(flags) // 2] = True
        mixed.data.polygons.foreach_set("use_smooth", flags)
        # Second UV map made the render map, with distinct values.
        uv2 = flat.data.uv_layers.new(name="Second")
        coords = np.full(len(flat.data.loops) * 2, 0.25, np.float32)
        uv2.data.foreach_set("uv", coords)
        uv2.active_render = True
        # Three material slots; faces use slots 0..2 and one index past the last slot.
        for k in range(3):
            flat.data.materials.append(bpy.data.materials.new(f"Slot{k}"))
        indices = np.array([0, 1, 2, 2, 1, 7], np.int32)
        flat.data.polygons.foreach_set("material_index", indices)
        flat.data.update()
        bpy.context.view_layer.update()
        desc, warnings = exported(scene)
        check(desc.mesh_count == 4 and desc.instance_count == 4, f"4 meshes and instances, got {desc!r}")

        info = mesh_by_name(desc, "FlatCube")
        check(info is not None and info["corner_normals"] is None, "a flat mesh must export without normals")
        check(info["triangle_count"] == 12, f"cube triangles {info['triangle_count']}")
        check(info["corner_uvs"] is not None and np.allclose(info["corner_uvs"], 0.25),
              "the active render UV map must be exported")
        slots = info["material_slots"]
        check(slots is not None and sorted(set(slots.tolist())) == [0, 1, 2],
              f"material slots clamped to the slot count, got {None if slots is None else set(slots.tolist())}")
        inst = desc.instance_info(0)
        check(len(inst["materials"]) == 3, f"3 materials on the cube instance, got {inst['materials']}")

        info = mesh_by_name(desc, "SmoothSphere")
        n = info["corner_normals"]
        p = info["positions"][info["triangles"]]
        radial = p / np.linalg.norm(p, axis=2, keepdims=True)
        check(n is not None and np.abs(np.sum(n * radial, axis=2) - 1).max() < 0.02,
              "smooth sphere normals must be the (near radial) vertex normals")

        # Blender's own vertex normals, which the core's must equal up to rounding.
        evaluated = smooth.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
        blender_normals = np.empty(3 * len(evaluated.vertices), np.float32)
        evaluated.vertices.foreach_get("normal", blender_normals)
        blender_corners = blender_normals.reshape(-1, 3)[info["triangles"]]
        worst = float(np.abs(n - blender_corners).max()) if n is not None else math.inf
        check(worst < 1e-5, f"smooth sphere normals must be Blender's vertex normals (largest difference {worst:.2e})")

        info = mesh_by_name(desc, "AutoCube")
        n = info["corner_normals"]
        check(n is not None, "auto smooth must give split normals")
        if n is not None:
            # Every corner normal of a cube with 30 degree auto smooth is a face normal.
            axis_aligned = np.isclose(np.abs(n).max(axis=2), 1.0, atol=1e-5)
            check(axis_aligned.all(), "auto-smoothed cube corners must carry face normals")

        info = mesh_by_name(desc, "MixedCylinder")
        n = info["corner_normals"]
        check(n is not None, "a mesh with smooth faces must carry normals")
        if n is not None:
            p = info["positions"][info["triangles"]]
            face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
            face /= np.linalg.norm(face, axis=1, keepdims=True)
            flat_corners = np.all(np.isclose(n, face[:, None, :], atol=1e-4), axis=(1, 2))
            check(flat_corners.any() and not flat_corners.all(),
                  "mixed flat/smooth mesh: flat triangles carry face normals, smooth ones do not")

    def test_normals_same_on_every_load(self):
        """Six loads of one file export the same smooth normals, bit for bit, and they are
        Blender's own.
        """
        section("smooth normals are the same bits on every load of a file")
        # Blender sums vertex normals from many threads: its own differ in their last bits
        # from one load of a file to the next (3 of 4 loads of the caustic scene's spheres).
        scene = reset()
        add_camera(scene)
        bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=5)
        bpy.ops.object.shade_smooth()
        bpy.context.object.data.name = "Ico"
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "ico.blend")
            bpy.ops.wm.save_as_mainfile(filepath=path)
            loads = []
            for _ in range(6):
                bpy.ops.wm.open_mainfile(filepath=path)
                desc, _ = exported(bpy.context.scene)
                loads.append(mesh_by_name(desc, "Ico")["corner_normals"])
            # Only triangles: the exporter hands the triangles over as the polygons.
            ico = bpy.data.objects["Icosphere"]
            evaluated = ico.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
            theirs = np.empty(3 * len(evaluated.vertices), np.float32)
            evaluated.vertices.foreach_get("normal", theirs)
            info = mesh_by_name(desc, "Ico")
            worst = float(np.abs(info["corner_normals"] - theirs.reshape(-1, 3)[info["triangles"]]).max())
            check(worst < 1e-5, f"a triangle mesh's normals must be Blender's (largest difference {worst:.2e})")
        same = sum(np.array_equal(a.view(np.uint32), loads[0].view(np.uint32)) for a in loads)
        check(same == len(loads), f"exported normals identical in {same} of {len(loads)} loads")

    def test_nan_vertex_renders_with_a_warning(self):
        """A cube with a NaN vertex renders under `blender -b` (exit 0, frame written, no
        crash), its bad triangles dropped with a warning naming the object.
        """
        section("a mesh with a NaN vertex renders under `blender -b`, its bad triangles dropped "
                "with a warning naming the object")
        scene = reset()
        add_camera(scene)
        bpy.ops.mesh.primitive_cube_add()
        broken = bpy.context.object
        broken.name = "BrokenThing"
        co = np.zeros(len(broken.data.vertices) * 3, np.float32)
        broken.data.vertices.foreach_get("co", co)
        co[4] = np.nan
        broken.data.vertices.foreach_set("co", co)
        broken.data.update()
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "broken.blend")
            bpy.ops.wm.save_as_mainfile(filepath=path)
            proc = subprocess.run(
                [bpy.app.binary_path, "-b", "--factory-startup", "--addons", "strata", path,
                 "-E", "STRATA", "-o", os.path.join(tmp, "out_"), "-F", "OPEN_EXR", "-f", "1"],
                capture_output=True, text=True, timeout=300)
            output = proc.stdout + proc.stderr
            check(proc.returncode == 0, f"blender -b must exit 0, got {proc.returncode}:\n" + output[-2000:])
            check("object 'BrokenThing': dropped" in output and "NaN" in output,
                  "the warning must name the object and the problem:\n" + output[-2000:])
            check(os.path.exists(os.path.join(tmp, "out_0001.exr")), "the frame must be written")
            check("Segmentation" not in output, "Blender crashed:\n" + output[-2000:])
