"""Render metadata: the strata.* fields of the multilayer EXR header and the relMSE
estimate in the stats line."""
import math
import os
import subprocess
import tempfile

import bpy

import strata.engine as strata_engine

from harness import AddonTestCase, add_camera, check, render_spying, reset, section


class MetadataTest(AddonTestCase):
    """What a render writes besides its pixels."""

    def test_exr_header_and_stats_line(self):
        """The stats line shows a relMSE estimate; the EXR header has every strata.*
        field, with the samples, a finite positive relMSE, at least a ray per sample, and
        no scene feature in the kernel variant of a plain plane.
        """
        section("render metadata in the multilayer EXR header; relMSE in the stats line")
        scene = reset()
        scene.strata.samples = 8
        add_camera(scene)
        scene.world.color = (0.5, 0.5, 0.5)
        bpy.ops.mesh.primitive_plane_add(size=4.0, location=(0, 0, 0))
        stats = []


        def spy(original, progress, cancelled=False):
            text = original(progress, cancelled)
            stats.append(text)
            return text

        result = render_spying(strata_engine, "stats_line", spy)
        check(result == {'FINISHED'}, f"render returned {result}")
        check(any("relMSE\u2248" in t for t in stats),
              f"no relMSE estimate in the stats lines {stats[-2:]}")
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "multilayer.exr")
            settings = scene.render.image_settings
            settings.file_format, settings.color_depth = 'OPEN_EXR_MULTILAYER', '32'
            bpy.data.images["Render Result"].save_render(path, scene=scene)
            info = subprocess.run(["oiiotool", "--info", "-v", path], capture_output=True,
                                  text=True, check=True).stdout
        fields = {}
        for line in info.splitlines():
            key, _, value = line.strip().partition(": ")
            if key.startswith("strata."):
                fields[key] = value.strip('"')
        prefix = f"strata.{scene.view_layers[0].name}."
        for name in ("render_time", "samples", "samples_per_second", "rays_traced",
                     "rays_per_second", "memory_bytes", "bvh_memory_bytes", "relmse_estimate", "kernel"):
            check(prefix + name in fields, f"EXR header lacks {prefix + name}: {sorted(fields)}")
        if prefix + "samples" in fields:
            check(fields[prefix + "samples"] == "8", f"samples in the header: {fields[prefix + 'samples']}")
        if prefix + "relmse_estimate" in fields:
            rel = float(fields[prefix + "relmse_estimate"])
            check(math.isfinite(rel) and rel > 0, f"relMSE estimate in the header: {rel}")
        if prefix + "rays_traced" in fields:
            check(int(fields[prefix + "rays_traced"]) >= 64 * 48 * 8,
                  f"rays traced {fields[prefix + 'rays_traced']} < one per sample")
        if prefix + "kernel" in fields:  # a plane of the default material: no scene feature bit
            kernel = fields[prefix + "kernel"]
            check(not {"surface detail", "dielectrics"} & set(kernel.split(", ")),
                  f"kernel variant for a plain plane: {kernel}")
        print(f"  {len(fields)} strata.* header fields: {sorted(fields)}")
