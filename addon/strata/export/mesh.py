"""Mesh export: flat arrays out of an evaluated Blender mesh with bulk `foreach_get`
into numpy (no Python loop per vertex or face), handed to `SceneDesc.add_mesh`.

Per triangle corner: normals (none for a fully flat mesh; vertex normals where
every face is smooth, made by the core from the polygons; split normals, honouring
auto smooth, sharp edges and custom normals, when auto smooth is on; a per-triangle
mix when flat and smooth faces share a mesh), the UV map the materials' textures
read (the active render map by default) and, only for tangent-space normal maps,
MikkTSpace tangents with their bitangent signs; per triangle: the material slot.

Blender-version specifics live here: 3.5 moves positions to
`attributes['position']`, 4.1 removes auto smooth and `calc_normals_split`."""
import time

import numpy as np

from .common import ExportError


def _get(collection, attribute, count, dtype):
    out = np.empty(count, dtype=dtype)
    if count:
        collection.foreach_get(attribute, out)
    return out


def _corner_normals(mesh, triangles, tris, nt):
    """add_mesh's normal arguments: none for a flat mesh; the split normals with auto
    smooth; otherwise the polygons, from which the core makes Blender's vertex normals
    in a fixed order (Blender's own change in their last bits from load to load), with
    the triangles that are smooth when not all are."""
    smooth = _get(tris, "use_smooth", nt, bool)
    if not smooth.any():
        return {}  # flat: the core uses the geometric normal
    if mesh.use_auto_smooth:
        # Split normals: angle-based auto smooth, sharp edges, custom normals.
        mesh.calc_normals_split()
        return dict(corner_normals=_get(tris, "split_normals", nt * 9, np.float32))
    polygons = mesh.polygons
    if len(polygons) == nt:
        # Only triangles: each is its polygon, its corners in the polygon's order, so
        # the loops need not be read (~50 ms per million).
        out = dict(polygon_corners=triangles, polygon_starts=np.arange(0, 3 * nt, 3, dtype=np.int32))
    else:
        out = dict(polygon_corners=_get(mesh.loops, "vertex_index", len(mesh.loops), np.int32),
                   polygon_starts=_get(polygons, "loop_start", len(polygons), np.int32))
    if not smooth.all():
        out["smooth_triangles"] = smooth.astype(np.int32)
    return out


def _render_uv_layer(mesh):
    return next((uv for uv in mesh.uv_layers if uv.active_render), None)


def _uv_layer(mesh, name, warn):
    """The UV map `name` ("" or None: the active render map)."""
    if name:
        layer = mesh.uv_layers.get(name)
        if layer is not None:
            return layer
        if warn is not None:
            warn(f"mesh '{mesh.name}': has no UV map '{name}'; using the active render map")
    return _render_uv_layer(mesh)


def _corner_tangents(mesh, uv_layer, loops, nt, warn):
    """MikkTSpace tangents and bitangent signs per triangle corner, as Blender bakes
    normal maps (Mesh.calc_tangents on the UV map), shaped (T, 3, 4); None when
    Blender cannot compute them."""
    try:
        mesh.calc_tangents(uvmap=uv_layer.name)
    except RuntimeError as exc:
        if warn is not None:
            warn(f"mesh '{mesh.name}': no tangents for its normal map ({exc})")
        return None
    nl = len(mesh.loops)
    tangents = _get(mesh.loops, "tangent", nl * 3, np.float32).reshape(-1, 3)
    signs = _get(mesh.loops, "bitangent_sign", nl, np.float32)
    out = np.empty((nt, 3, 4), np.float32)
    out[..., :3] = tangents[loops].reshape(nt, 3, 3)
    out[..., 3] = signs[loops].reshape(nt, 3)
    mesh.free_tangents()
    return out


def mesh_arrays(mesh, slot_count, uv_map="", tangents=False, warn=None, stats=None,
                texture_space=False):
    """The arrays of `mesh` (evaluated) as add_mesh takes them, or None when it has no
    triangles. `slot_count` is the number of material slots of its object: material
    indices are clamped to it, as Blender does for indices past the last slot.
    `uv_map`: the UV map its textures read ("" the active render map); `tangents`:
    also MikkTSpace tangents (only for tangent-space normal maps and UV-map tangents:
    ~1 s per million triangles); `texture_space`: also the mesh's texture space (only
    for radial tangents, Cycles' default for anisotropy)."""
    mesh.calc_loop_triangles()
    tris = mesh.loop_triangles
    nt = len(tris)
    nv = len(mesh.vertices)
    if nt == 0 or nv == 0:
        return None
    positions = _get(mesh.vertices, "co", nv * 3, np.float32)
    uv_layer = _uv_layer(mesh, uv_map, warn)
    uvs = None
    corner_tangents = None
    if uv_layer is None:
        triangles = _get(tris, "vertices", nt * 3, np.int32)
    else:
        # The corner loops are needed for the UVs anyway; vertex indices through
        # them cost less than a second per-triangle copy (1M triangles: ~0.2 s vs 0.33 s).
        loops = _get(tris, "loops", nt * 3, np.int32)
        triangles = _get(mesh.loops, "vertex_index", len(mesh.loops), np.int32)[loops]
        uvs = _get(uv_layer.data, "uv", len(mesh.loops) * 2, np.float32).reshape(-1, 2)[loops]
        if tangents:
            t0 = time.perf_counter()
            corner_tangents = _corner_tangents(mesh, uv_layer, loops, nt, warn)
            if stats is not None:
                stats["tangent_seconds"] = stats.get("tangent_seconds", 0.0) + time.perf_counter() - t0
    normals = _corner_normals(mesh, triangles, tris, nt)
    # Degenerate faces can give NaN normals or UVs; they must not fail the render.
    for array in (normals.get("corner_normals"), uvs, corner_tangents):
        if array is not None:
            np.nan_to_num(array, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
    slots = None
    if slot_count > 1:
        slots = _get(tris, "material_index", nt, np.int32)
        np.clip(slots, 0, slot_count - 1, out=slots)
    arrays = dict(positions=positions, triangles=triangles, corner_uvs=uvs, material_slots=slots,
                  corner_tangents=corner_tangents, **normals)
    if texture_space:
        arrays["texture_space"] = np.array([tuple(mesh.texspace_location), tuple(mesh.texspace_size)],
                                           dtype=np.float32)
    return arrays


def export_mesh(scene_desc, object_name, mesh, slot_count, uv_map="", tangents=False, warn=None,
                stats=None, texture_space=False):
    """Adds the evaluated `mesh` of object `object_name` to the scene; returns its
    index, or None when it has no triangles. Errors name the object and the mesh."""
    arrays = mesh_arrays(mesh, slot_count, uv_map, tangents, warn, stats, texture_space)
    if arrays is None:
        return None
    try:
        return scene_desc.add_mesh(mesh.name, **arrays)
    except (TypeError, ValueError) as exc:
        raise ExportError(f"object '{object_name}': {exc}") from exc


def _objects_phrase(names):
    shown = ", ".join(f"'{n}'" for n in names[:3])
    more = f" and {len(names) - 3} more" if len(names) > 3 else ""
    return ("object " if len(names) == 1 else "objects ") + shown + more


def defect_warnings(defects, mesh_users):
    """Warnings naming the objects for the core's mesh repairs (Session.mesh_defects():
    triangles dropped for a NaN/Inf vertex or zero area, corner normals replaced by
    the face normal); `mesh_users` maps a mesh index to the objects showing it."""
    out = []
    for d in defects:
        names = mesh_users.get(d["mesh"])
        if not names:
            continue  # no object shows the mesh
        what = _objects_phrase(names)
        reasons = []
        if d["non_finite_triangles"]:
            reasons.append(f"{d['non_finite_triangles']} with a NaN or infinite vertex position")
        if d["degenerate_triangles"]:
            reasons.append(f"{d['degenerate_triangles']} degenerate (zero area)")
        if reasons:
            dropped = d["non_finite_triangles"] + d["degenerate_triangles"]
            out.append(f"{what}: dropped {dropped} of {d['triangles']} triangles "
                       f"({', '.join(reasons)}); the rest renders")
        if d["bad_normals"]:
            out.append(f"{what}: {d['bad_normals']} corner normals are zero-length or not "
                       "finite; those corners use the face normal")
    return out
