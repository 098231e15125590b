// Camera rays: projection, shift, orthographic origins, clipping, thin lens focus.
#include "strata/camera/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "strata/math/rng.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

TEST(Camera, PerspectiveCornersMatchTheHalfExtents) {
  CameraDesc d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 0.5);
  d.half_width = 0.8;
  d.half_height = 0.45;
  const Camera cam(d, test::film(160, 90), {});
  const Ray centre = cam.generate_ray(80, 45, 0.5f, 0.5f);
  EXPECT_NEAR(centre.direction.z, -1.0f, 1e-6f);
  const Ray corner = cam.generate_ray(160, 90, 0.5f, 0.5f);  // top-right corner of the frame
  EXPECT_NEAR(corner.direction.x / -corner.direction.z, 0.8f, 1e-5f);
  EXPECT_NEAR(corner.direction.y / -corner.direction.z, 0.45f, 1e-5f);
  const Ray lower_left = cam.generate_ray(0, 0, 0.5f, 0.5f);  // rows go bottom-up
  EXPECT_LT(lower_left.direction.x, 0.0f);
  EXPECT_LT(lower_left.direction.y, 0.0f);
}

TEST(Camera, ShiftMovesTheFrameCentre) {
  CameraDesc d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 0.5);
  d.shift_x = 0.25;
  d.shift_y = -0.1;
  const Camera cam(d, test::film(100, 100), {});
  const Ray centre = cam.generate_ray(50, 50, 0.5f, 0.5f);
  EXPECT_NEAR(centre.direction.x / -centre.direction.z, 0.25f, 1e-5f);
  EXPECT_NEAR(centre.direction.y / -centre.direction.z, -0.1f, 1e-5f);
}

TEST(Camera, ClippingIsADepthAlongTheViewAxis) {
  CameraDesc d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 1.0);
  d.clip_start = 2;
  d.clip_end = 10;
  const Camera cam(d, test::film(100, 100), {});
  const Ray r = cam.generate_ray(100, 100, 0.5f, 0.5f);  // 45 degrees in x and y
  EXPECT_NEAR(r.tmin * -r.direction.z, 2.0f, 1e-5f);
  EXPECT_NEAR(r.tmax * -r.direction.z, 10.0f, 1e-4f);
}

TEST(Camera, OrthographicRaysAreParallelAndStartOnTheFrame) {
  CameraDesc d = test::camera_looking_down(1, 2, 3, Projection::Orthographic, 2.0);
  const Camera cam(d, test::film(100, 50), Camera::position(d));
  const Ray a = cam.generate_ray(0, 0, 0.5f, 0.5f), b = cam.generate_ray(100, 50, 0.5f, 0.5f);
  EXPECT_EQ(a.direction, b.direction);
  // Camera-relative: the camera sits at the origin of the render's world.
  EXPECT_NEAR(a.origin.x, -2.0f, 1e-6f);
  EXPECT_NEAR(b.origin.y, 2.0f, 1e-6f);
}

TEST(Camera, ThinLensRaysMeetOnTheFocalPlane) {
  CameraDesc d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 0.5);
  d.aperture_radius = 0.1;
  d.focus_distance = 4;
  d.aperture_blades = 6;
  const Camera cam(d, test::film(64, 64), {});
  Pcg32 rng(1, 2);
  const Ray pin = cam.generate_ray(40, 20, 0.5f, 0.5f);
  const Vec3 focus = pin.origin + pin.direction * (4.0f / -pin.direction.z);
  float spread = 0;
  for (int i = 0; i < 100; ++i) {
    const Ray r = cam.generate_ray(40, 20, rng.next_float(), rng.next_float());
    EXPECT_LE(std::hypot(r.origin.x, r.origin.y), 0.1f + 1e-6f);
    const Vec3 at = r.origin + r.direction * ((4.0f - (-r.origin.z)) / -r.direction.z);
    EXPECT_NEAR(length(at - focus), 0.0f, 1e-4f);
    spread = std::max(spread, std::hypot(r.origin.x, r.origin.y));
  }
  EXPECT_GT(spread, 0.05f);  // the lens is really sampled
}

TEST(Camera, ScaledCameraObjectDoesNotScaleTheFrame) {
  CameraDesc d = test::camera_looking_down(0, 0, 0, Projection::Orthographic, 1.0);
  d.camera_to_world = {3, 0, 0, 0, 0, 3, 0, 0, 0, 0, 3, 0, 0, 0, 0, 1};
  const Camera cam(d, test::film(10, 10), {});
  EXPECT_NEAR(cam.generate_ray(10, 10, 0.5f, 0.5f).origin.x, 1.0f, 1e-6f);
}

// Ray directions are unit length: for a rotation given in floats (as Blender's matrices
// are, so its axes are orthogonal only to ~1e-7) and for a sheared camera (a parent
// with non-uniform scale), whose directions must be normalised again in world space.
TEST(Camera, RayDirectionsAreUnitForRotatedAndShearedCameras) {
  const float c = std::cos(0.7f), s = std::sin(0.7f), a = std::cos(1.1f), b = std::sin(1.1f);
  // Rows of Rz(0.7) * Rx(1.1), each entry rounded to float.
  const Matrix4d rotated = {double(c), double(-s * a), double(s * b), 1.0,  double(s), double(c * a),
                            double(-c * b), 2.0, 0.0, double(b), double(a), 3.0, 0, 0, 0, 1};
  Matrix4d sheared = identity_matrix();
  sheared[1] = 0.6;  // camera Y leans towards world X
  for (const Matrix4d& m : {rotated, sheared}) {
    CameraDesc d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 0.9);
    d.camera_to_world = m;
    const Camera cam(d, test::film(64, 48), {});
    Pcg32 rng(5, 6);
    double worst = 0;
    for (int i = 0; i < 10000; ++i) {
      const Ray r = cam.generate_ray(64 * rng.next_float(), 48 * rng.next_float(), 0.5f, 0.5f);
      worst = std::max(worst, std::abs(double(length(r.direction)) - 1.0));
    }
    EXPECT_LT(worst, 4e-7) << (&m == &rotated ? "rotated" : "sheared");
  }
}

TEST(Camera, InvalidDescriptionsAreRejected) {
  CameraDesc d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 0.5);
  d.half_width = 0;
  EXPECT_THROW(Camera(d, test::film(8, 8), {}), std::exception);
  d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 0.5);
  d.clip_end = d.clip_start;
  EXPECT_THROW(Camera(d, test::film(8, 8), {}), std::exception);
  d = test::camera_looking_down(0, 0, 0, Projection::Perspective, 0.5);
  d.camera_to_world[3] = NAN;
  EXPECT_THROW(Camera(d, test::film(8, 8), {}), std::exception);
}

}  // namespace
}  // namespace strata
