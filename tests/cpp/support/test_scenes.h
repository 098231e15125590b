// Small scene descriptions for analytic tests: planes, spheres, cameras.
#pragma once

#include <cstdint>
#include <vector>

#include "strata/math/rng.h"
#include "strata/math/vec.h"
#include "strata/settings/render_settings.h"
#include "strata/scene/scene_desc.h"

namespace strata::test {

Matrix4d translation(double x, double y, double z);
/// A square in the XY plane, centred at the origin, facing +Z, side `size`.
MeshDesc plane_mesh(const std::string& name, float size);
/// A UV sphere of radius r around the origin (flat triangles, outward winding).
MeshDesc sphere_mesh(const std::string& name, float radius, int segments, int rings);
/// The same sphere shaded smooth: each corner's normal is its vertex's radial direction.
MeshDesc smooth_sphere_mesh(const std::string& name, float radius, int segments, int rings);
/// A camera at `position` looking down -Z (Blender's default orientation).
CameraDesc camera_looking_down(double x, double y, double z, Projection projection, double half_extent);
FilmDesc film(int width, int height);
/// A transform placing a lamp at `position` with its -Z (emitting) axis along `direction`.
Matrix4d lamp_pointing(const Vec3d& position, const Vec3d& direction);
/// `count` lamps of every type (points with and without a radius, spots, areas of each
/// shape, and one sun per 25), random but reproducible from `seed`, with positions in
/// [-extent, extent]^2 x [height, 2 height] and powers over three decades.
std::vector<LightDesc> random_lamps(std::uint64_t seed, int count, double extent, double height);
/// A direction uniform on the unit sphere; z = z_sign (2u - 1). z_sign only picks the
/// stream: the robustness tests use -1, the one their figures in docs/accuracy.md came from.
Vec3 random_unit_vector(Pcg32& rng, float z_sign = 1.0f);

}  // namespace strata::test
