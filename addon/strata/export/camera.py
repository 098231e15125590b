"""Camera export: perspective and orthographic projection with Blender's sensor fit,
shift and pixel aspect, clipping, and depth of field from the camera's aperture.

The frame extent follows Blender's BKE_camera_params_compute_viewplane, so the
rendered image lines up pixel for pixel with `world_to_camera_view` and with Cycles:
  - sensor size: sensor_height for VERTICAL fit, sensor_width otherwise (AUTO too);
  - fit: AUTO picks HORIZONTAL when width * pixel_aspect_x >= height * pixel_aspect_y;
  - the fitted side spans sensor/lens at unit distance (perspective) or ortho_scale
    metres (orthographic); the other side follows the aspect including ycor =
    pixel_aspect_y / pixel_aspect_x;
  - shift is measured in units of the fitted side.
Depth of field follows Cycles: aperture radius = lens (m) / (2 f-stop) for
perspective, 1 / (2 f-stop) for orthographic; focus distance along the view axis."""
from .common import ExportError, matrix_rows


def frame_extent(projection, lens, sensor_width, sensor_height, sensor_fit, ortho_scale,
                 shift_x, shift_y, width, height, pixel_aspect_x, pixel_aspect_y):
    """Half extents and shift of the full frame (unit distance for 'PERSP', metres
    for 'ORTHO'): (half_width, half_height, shift_x, shift_y)."""
    ycor = pixel_aspect_y / pixel_aspect_x
    if sensor_fit == 'AUTO':
        fit = 'HORIZONTAL' if width * pixel_aspect_x >= height * pixel_aspect_y else 'VERTICAL'
    else:
        fit = sensor_fit
    if projection == 'ORTHO':
        extent = ortho_scale
    else:
        sensor = sensor_height if sensor_fit == 'VERTICAL' else sensor_width
        extent = sensor / lens
    viewfac = width if fit == 'HORIZONTAL' else ycor * height
    pixsize = extent / viewfac  # size of one pixel column
    return (0.5 * width * pixsize, 0.5 * ycor * height * pixsize,
            shift_x * viewfac * pixsize, shift_y * viewfac * pixsize)


def _without_scale(matrix):
    """Camera matrices are used without scale (as Blender and Cycles do)."""
    loc, rot, _scale = matrix.decompose()
    out = rot.to_matrix().to_4x4()
    out.translation = loc
    return out


def _focus_distance(depsgraph, camera_object, camera_matrix):
    dof = camera_object.data.dof
    target = dof.focus_object
    if target is None:
        return float(dof.focus_distance)
    if not target.is_evaluated:
        target = target.evaluated_get(depsgraph)
    target_matrix = target.matrix_world
    if target.pose is not None and dof.focus_subtarget:
        bone = target.pose.bones.get(dof.focus_subtarget)
        if bone is not None:
            target_matrix = target_matrix @ bone.matrix
    view_dir = camera_matrix.col[2].xyz.normalized()
    offset = camera_matrix.translation - target_matrix.translation
    return abs(view_dir.dot(offset))


def export_camera(scene_desc, depsgraph, camera_object, width, height):
    """Sets the scene's camera from the evaluated `camera_object` for a full frame of
    `width` x `height` pixels (after resolution percentage)."""
    if camera_object is None:
        raise ExportError("the scene has no camera")
    cam = camera_object.data
    if camera_object.type != 'CAMERA' or cam is None:
        raise ExportError(f"camera '{camera_object.name}' is not a camera object")
    if cam.type not in {'PERSP', 'ORTHO'}:
        raise ExportError(f"camera '{camera_object.name}': {cam.type.lower()} cameras are not "
                          f"supported yet (use perspective or orthographic)")
    render = depsgraph.scene_eval.render
    half_w, half_h, shift_x, shift_y = frame_extent(
        cam.type, cam.lens, cam.sensor_width, cam.sensor_height, cam.sensor_fit,
        cam.ortho_scale, cam.shift_x, cam.shift_y, width, height,
        render.pixel_aspect_x, render.pixel_aspect_y)
    matrix = _without_scale(camera_object.matrix_world)

    aperture = dict(aperture_radius=0.0)
    if cam.dof.use_dof:
        fstop = max(float(cam.dof.aperture_fstop), 1e-5)
        radius = 1.0 / (2.0 * fstop) if cam.type == 'ORTHO' else (cam.lens * 1e-3) / (2.0 * fstop)
        focus = _focus_distance(depsgraph, camera_object, matrix)
        if focus > 0.0:
            aperture = dict(aperture_radius=radius, focus_distance=focus,
                            aperture_blades=int(cam.dof.aperture_blades),
                            aperture_rotation=float(cam.dof.aperture_rotation),
                            aperture_ratio=float(cam.dof.aperture_ratio))
    try:
        scene_desc.set_camera(projection=cam.type, matrix=matrix_rows(matrix),
                              half_width=half_w, half_height=half_h,
                              shift_x=shift_x, shift_y=shift_y,
                              clip_start=float(cam.clip_start), clip_end=float(cam.clip_end),
                              **aperture)
    except (TypeError, ValueError) as exc:
        raise ExportError(f"camera '{camera_object.name}': {exc}") from exc
