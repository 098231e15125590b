"""Hard cases of scale and position: the Cornell box moved far from the origin, and
shrunk or grown by powers of ten, with lamp power scaled so radiance is unchanged.

    transform_scene(scene, scale=1e-4, offset=(0, 0, 0))

Used by tests/blender/test_hard_scale.py (the .blend files are built on the fly from
blend_scenes/cornell.blend, so there is nothing else to keep in sync)."""
from mathutils import Matrix, Vector


def transform_scene(scene, scale=1.0, offset=(0.0, 0.0, 0.0)):
    """Applies x -> scale * x + offset to every object, camera clipping and lamp
    sizes; lamp powers follow so that every radiance and irradiance stays the same
    (area lamps emit power / (4 area), point lamps of radius r  power / (4 pi^2 r^2))."""
    m = Matrix.Translation(Vector(offset)) @ Matrix.Scale(scale, 4)
    for ob in scene.objects:
        if ob.parent is None:
            ob.matrix_world = m @ ob.matrix_world
    for ob in scene.objects:
        if ob.type == 'CAMERA':
            ob.data.clip_start *= scale
            ob.data.clip_end *= scale
            if ob.data.dof.use_dof:
                ob.data.dof.focus_distance *= scale
            if ob.data.type == 'ORTHO':
                ob.data.ortho_scale *= scale
        elif ob.type == 'LIGHT':
            light = ob.data
            if light.type in {'AREA', 'POINT', 'SPOT'}:
                light.energy *= scale * scale  # radiance ~ power / area
            # Object scale already scales area lamps; point/spot radii are data.
            if light.type in {'POINT', 'SPOT'}:
                light.shadow_soft_size *= scale
