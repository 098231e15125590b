"""Depsgraph export: walks `depsgraph.object_instances` once and fills a
`SceneDesc` (from engine.py) with meshes, instances, materials, lights, camera and
world. One module per Blender data type does the conversion.

Sharing: every instance of the same evaluated mesh data (linked duplicates,
collection instances, geometry-node instances) reuses one core mesh, keyed by the
data's address. `DepsgraphObjectInstance` objects are only valid during the
iteration, so everything needed is copied out inside the loop.

Curves, text, surfaces and metaballs: Blender 3.4 presents their evaluated mesh as
a separate MESH instance whose `object.original` is the curve object, so the curve
object's own entry is skipped. Only when no such mesh appears (other Blender
versions) is the object converted with `to_mesh()` after the walk."""
from . import camera, light, material, mesh, world
from .common import ExportError, Warnings, matrix_rows
from .object import holdout_and_indirect_only, is_shadow_catcher, ray_visibility, shadow_terminator

from .mesh import defect_warnings

__all__ = ["ExportError", "Warnings", "export_scene", "color_config_path", "defect_warnings"]


def color_config_path():
    """Blender's own OCIO config (its scene_linear role is the render's space)."""
    import bpy
    import os
    datafiles = bpy.utils.system_resource('DATAFILES') or ""
    path = os.path.join(datafiles, "colormanagement", "config.ocio")
    return path if os.path.isfile(path) else ""

# Object types whose evaluated geometry is reached through `to_mesh()`.
_TO_MESH_TYPES = {'CURVE', 'SURFACE', 'FONT', 'META'}
_IGNORED_TYPES = {'CAMERA', 'EMPTY', 'ARMATURE', 'LATTICE', 'SPEAKER', 'LIGHT_PROBE'}


class _SceneExport:
    def __init__(self, scene_desc, depsgraph, warn):
        self.scene = scene_desc
        self.depsgraph = depsgraph
        self.warn = warn
        self.materials = material.MaterialTable(scene_desc, warn)
        self.meshes = {}  # (data, what the materials need of it) -> mesh index or None
        # mesh_users: core mesh index -> the objects showing it (for the core's mesh
        # defect counts, which the warnings attribute to objects).
        self.stats = dict(objects=0, instances=0, lights=0, skipped=0, tangent_seconds=0.0,
                          mesh_users={})
        self.mesh_originals = set()  # originals whose evaluated mesh was an entry
        self.deferred = []  # (object, name, matrix) of curve-like entries

    def _material_ids(self, ob, slot_count):
        mats = [slot.material for slot in ob.material_slots]
        if not mats and ob.data is not None and hasattr(ob.data, "materials"):
            mats = list(ob.data.materials)
        ids = [self.materials.id_of(m) for m in mats]
        # Pad so every slot the mesh uses has a material (missing: default grey).
        while len(ids) < max(slot_count, 1):
            ids.append(self.materials.default_id())
        return ids

    def _mesh_index(self, ob, slot_count, needs):
        data = ob.data
        if ob.type == 'MESH':
            key = ('MESH', data.as_pointer(), needs)
        else:
            # to_mesh() results belong to the evaluated object, not to shared data.
            key = (ob.type, data.as_pointer() if data is not None else 0, ob.original.name_full,
                   needs)
        if key in self.meshes:
            return self.meshes[key]
        uv_map, tangents, texture_space = needs
        if ob.type == 'MESH':
            index = mesh.export_mesh(self.scene, ob.name, data, slot_count, uv_map, tangents,
                                     self.warn, self.stats, texture_space)
        else:
            try:
                evaluated = ob.to_mesh()
            except RuntimeError as exc:
                self.warn(f"object '{ob.name}': could not convert to a mesh ({exc}); skipped")
                evaluated = None
            try:
                index = (mesh.export_mesh(self.scene, ob.name, evaluated, slot_count, uv_map,
                                          tangents, self.warn, self.stats, texture_space)
                         if evaluated is not None else None)
            finally:
                if evaluated is not None:
                    ob.to_mesh_clear()
        self.meshes[key] = index
        return index

    def add_instance(self, instance):
        ob = instance.object
        is_instance = instance.is_instance
        name = ob.name
        parent = instance.parent
        if is_instance and parent is not None and parent.original != ob.original:
            name = f"{parent.name}/{ob.name}"
        kind = ob.type
        visibility = ray_visibility(ob, parent if is_instance else None)
        holdout, indirect_only = holdout_and_indirect_only(ob, self.depsgraph.view_layer)
        if indirect_only:
            visibility["visible_camera"] = False
        catcher = is_shadow_catcher(ob, parent if is_instance else None)
        if kind == 'LIGHT':
            light.export_light(self.scene, name, ob.data, instance.matrix_world.copy(), self.warn,
                               dict({k: v for k, v in visibility.items() if k != "visible_shadow"},
                                    is_shadow_catcher=catcher))
            self.stats["lights"] += 1
            return
        if kind in _IGNORED_TYPES:
            return
        if kind != 'MESH' and kind not in _TO_MESH_TYPES:
            self.warn(f"object '{ob.name}': {kind.lower()} objects are not supported yet; skipped")
            self.stats["skipped"] += 1
            return
        if not instance.show_self:
            return
        matrix = instance.matrix_world.copy()
        # Object Info's Color, Alpha and Random, for shading programs.
        settings = dict(visibility, is_holdout=holdout, is_shadow_catcher=catcher,
                        color=tuple(float(c) for c in ob.color[:3]), alpha=float(ob.color[3]),
                        random_id=int(instance.random_id) & 0xFFFFFFFF if is_instance else None)
        if kind != 'MESH':
            self.deferred.append((ob, name, matrix, settings))
            return
        self.mesh_originals.add(ob.original.as_pointer())
        self._place(ob, name, matrix, is_instance, settings)

    def finish(self):
        """Curve-like objects whose evaluated mesh did not appear as an entry."""
        for ob, name, matrix, visibility in self.deferred:
            if ob.original.as_pointer() not in self.mesh_originals:
                self._place(ob, name, matrix, False, visibility)
        self.deferred.clear()

    def _place(self, ob, name, matrix, is_instance, visibility):
        # Materials first: they say whether the mesh must carry UVs and tangents.
        slot_count = max(len(ob.material_slots), 1)
        materials = self._material_ids(ob, slot_count)
        needs = self.materials.mesh_needs(materials, f"object '{ob.name}'")
        index = self._mesh_index(ob, slot_count, needs)
        if index is None:
            return  # no triangles
        try:
            self.scene.add_instance(name, index, matrix_rows(matrix), materials,
                                    pass_index=int(ob.pass_index), **shadow_terminator(ob), **visibility)
        except (TypeError, ValueError) as exc:
            raise ExportError(f"object '{name}': {exc}") from exc
        self.stats["instances" if is_instance else "objects"] += 1
        self.stats["mesh_users"].setdefault(index, []).append(name)


def export_scene(scene_desc, depsgraph, camera_object, width, height, warn):
    """Fills `scene_desc` from the evaluated `depsgraph` (its view layer only).
    `camera_object` is the evaluated camera; `width` x `height` the full frame.
    Raises ExportError (naming the object) for a scene that cannot be rendered."""
    job = _SceneExport(scene_desc, depsgraph, warn)
    for instance in depsgraph.object_instances:
        job.add_instance(instance)
    job.finish()
    camera.export_camera(scene_desc, depsgraph, camera_object, width, height)
    if job.materials.textures.count:
        scene_desc.color_config = color_config_path()
    world.export_world(scene_desc, depsgraph.scene_eval.world, warn)
    return job.stats
