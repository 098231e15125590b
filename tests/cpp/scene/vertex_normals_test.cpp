// Smooth vertex normals from polygons, as Blender makes them: angle-weighted Newell
// normals, the position where they cancel, and bad indices rejected with the mesh's name.
#include "strata/scene/vertex_normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "strata/core/error.h"

namespace strata {
namespace {

void expect_near(const Vec3& a, const Vec3& b, float tol = 1e-6f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(VertexNormals, EachPolygonCountsWithItsCornersAngle) {
  // Vertex 0 at the origin: a triangle in z = 0 with a right angle there, and one in
  // x = 0 with 45 degrees there. An unweighted mean would give (1, 0, 1) / sqrt 2.
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1};
  const std::vector<std::uint32_t> corners = {0, 1, 2, 0, 4, 3}, starts = {0, 3};
  const std::vector<Vec3> n = vertex_normals("m", p, corners, starts);
  const double pi = std::numbers::pi;
  const Vec3d sum = Vec3d(0, 0, 1) * (pi / 2) + Vec3d(1, 0, 0) * (pi / 4);
  expect_near(n[0], Vec3(sum / length(sum)));
  expect_near(n[3], Vec3(1, 0, 0));  // only the second triangle's
}

TEST(VertexNormals, AQuadsNormalIsNewellsNotATrianglesOwn) {
  // A non-planar quad: Newell's normal is the mean plane's, (0, 0, 1) here by symmetry;
  // either triangle of a split tilts.
  const std::vector<float> p = {0, 0, 0.1f, 1, 0, -0.1f, 1, 1, 0.1f, 0, 1, -0.1f};
  const std::vector<std::uint32_t> corners = {0, 1, 2, 3}, starts = {0};
  const std::vector<Vec3> n = vertex_normals("m", p, corners, starts);
  for (const Vec3& v : n) expect_near(v, Vec3(0, 0, 1));
}

TEST(VertexNormals, AVertexWhoseNormalsCancelTakesItsPosition) {
  // Two copies of one triangle, opposite windings: the sums are zero.
  const std::vector<float> p = {3, 0, 0, 0, 4, 0, 0, 0, 5};
  const std::vector<std::uint32_t> corners = {0, 1, 2, 0, 2, 1}, starts = {0, 3};
  const std::vector<Vec3> n = vertex_normals("m", p, corners, starts);
  expect_near(n[0], Vec3(1, 0, 0));
  expect_near(n[1], Vec3(0, 1, 0));
}

TEST(VertexNormals, BadPolygonsAreRejectedByMeshName) {
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> corners = {0, 1, 2}, bad_corners = {0, 1, 3};
  const std::vector<std::uint32_t> starts = {0}, bad_starts = {2, 0};
  EXPECT_THROW(vertex_normals("Suzanne", p, bad_corners, starts), Error);
  EXPECT_THROW(vertex_normals("Suzanne", p, corners, bad_starts), Error);
  try {
    vertex_normals("Suzanne", p, bad_corners, starts);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Suzanne"), std::string::npos);
  }
}

TEST(VertexNormals, FlatTrianglesTakeTheirFaceNormal) {
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<std::uint32_t> tris = {0, 1, 2, 0, 3, 1};
  const std::vector<Vec3> normals = {Vec3(0.6f, 0, 0.8f), Vec3(0, 0.6f, 0.8f), Vec3(0, 0, 1), Vec3(1, 0, 0)};
  const std::vector<std::uint32_t> smooth = {1, 0};
  const std::vector<float> c = smooth_corner_normals(p, tris, normals, smooth);
  ASSERT_EQ(c.size(), 18u);
  expect_near(Vec3(c[0], c[1], c[2]), normals[0]);
  expect_near(Vec3(c[6], c[7], c[8]), normals[2]);
  for (int k = 0; k < 3; ++k) expect_near(Vec3(c[9 + 3 * k], c[10 + 3 * k], c[11 + 3 * k]), Vec3(0, 1, 0));
}

}  // namespace
}  // namespace strata
