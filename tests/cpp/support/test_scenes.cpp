// Scene builders for tests (see support/test_scenes.h).
#include "support/test_scenes.h"

#include <algorithm>
#include <cmath>

#include "strata/math/frame.h"
#include "strata/math/rng.h"

namespace strata::test {

Matrix4d translation(double x, double y, double z) { return {1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1}; }

MeshDesc plane_mesh(const std::string& name, float size) {
  const float h = 0.5f * size;
  MeshDesc m;
  m.name = name;
  m.positions = {-h, -h, 0, h, -h, 0, h, h, 0, -h, h, 0};
  m.triangles = {0, 1, 2, 0, 2, 3};
  return m;
}

MeshDesc sphere_mesh(const std::string& name, float radius, int segments, int rings) {
  MeshDesc m;
  m.name = name;
  for (int r = 0; r <= rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      m.positions.push_back(float(radius * std::sin(theta) * std::cos(phi)));
      m.positions.push_back(float(radius * std::sin(theta) * std::sin(phi)));
      m.positions.push_back(float(radius * std::cos(theta)));
    }
  }
  auto idx = [&](int r, int s) { return std::uint32_t(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = idx(r, s), b = idx(r + 1, s), c = idx(r + 1, s + 1), d = idx(r, s + 1);
      if (r != 0) m.triangles.insert(m.triangles.end(), {a, b, d});
      if (r != rings - 1) m.triangles.insert(m.triangles.end(), {d, b, c});
    }
  return m;
}

MeshDesc smooth_sphere_mesh(const std::string& name, float radius, int segments, int rings) {
  MeshDesc m = sphere_mesh(name, radius, segments, rings);
  for (const std::uint32_t v : m.triangles) {
    const float x = m.positions[3 * v], y = m.positions[3 * v + 1], z = m.positions[3 * v + 2];
    const float len = std::sqrt(x * x + y * y + z * z);
    m.corner_normals.insert(m.corner_normals.end(), {x / len, y / len, z / len});
  }
  return m;
}

CameraDesc camera_looking_down(double x, double y, double z, Projection projection, double half_extent) {
  CameraDesc c;
  c.projection = projection;
  c.camera_to_world = translation(x, y, z);
  c.half_width = c.half_height = half_extent;
  c.clip_start = 0.01;
  c.clip_end = 1000;
  return c;
}

FilmDesc film(int width, int height) {
  FilmDesc f;
  f.full_width = f.width = width;
  f.full_height = f.height = height;
  return f;
}

Matrix4d lamp_pointing(const Vec3d& position, const Vec3d& direction) {
  const Frame f = Frame::from_normal(Vec3(-normalize(direction)));  // columns: X, Y, -direction
  return {f.t.x, f.b.x, f.n.x, position.x, f.t.y, f.b.y, f.n.y, position.y,
          f.t.z, f.b.z, f.n.z, position.z, 0, 0, 0, 1};
}

Vec3 random_unit_vector(Pcg32& rng, float z_sign) {
  const float z = z_sign * (2 * rng.next_float() - 1), phi = 2 * kPi * rng.next_float();
  const float r = std::sqrt(std::max(0.0f, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

std::vector<LightDesc> random_lamps(std::uint64_t seed, int count, double extent, double height) {
  Pcg32 rng(seed, 7);
  std::vector<LightDesc> lamps;
  for (int i = 0; i < count; ++i) {
    LightDesc d;
    d.name = "Lamp" + std::to_string(i);
    const Vec3d pos{(2 * rng.next_float() - 1) * extent, (2 * rng.next_float() - 1) * extent,
                    height * (1 + rng.next_float())};
    // Mostly downwards, some sideways or up.
    const Vec3d dir{2 * rng.next_float() - 1, 2 * rng.next_float() - 1, -2 * rng.next_float() + 0.4};
    d.light_to_world = lamp_pointing(pos, dir);
    const float power = 10.0f * std::pow(10.0f, 3.0f * rng.next_float());
    d.power = {power * (0.5f + rng.next_float()), power, power * (0.5f + rng.next_float())};
    if (i % 25 == 24) {
      d.type = LightType::Sun;
      d.power = {0.5f, 0.5f, 0.4f};
      d.angle = i % 50 == 49 ? 0.0f : 0.1f;
    } else {
      switch (i % 6) {
        case 0: d.type = LightType::Point; break;
        case 1: d.type = LightType::Point; d.radius = 0.05f + 0.3f * rng.next_float(); break;
        case 2: d.type = LightType::Spot; d.spot_size = 0.3f + 1.5f * rng.next_float(); break;
        case 3:
          d.type = LightType::Spot;
          d.radius = 0.1f;
          d.spot_size = 0.5f + rng.next_float();
          d.spot_blend = 0.5f;
          break;
        case 4: d.type = LightType::Area; d.shape = AreaShape::Rectangle; d.size_y = 0.3f; break;
        default: d.type = LightType::Area; d.shape = AreaShape::Disk; d.size_x = 0.5f; break;
      }
    }
    lamps.push_back(d);
  }
  return lamps;
}

}  // namespace strata::test
