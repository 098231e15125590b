// Uniform sampling of the solid angle a rectangle subtends (Ureña, Fajardo & King,
// "An Area-Preserving Parametrization for Spherical Rectangles", EGSR 2013): every
// direction towards a rectangular lamp is equally likely, which removes the 1/r^2
// noise of area sampling near the lamp. Pdf = 1 / solid_angle.
//
// It runs for every light sample of a rectangular lamp, so the rectangle's frame is
// built once per lamp (RectangleFrame) and the four interior angles are summed in pairs
// as arguments of complex products: two atan2 instead of four acos (inline
// polynomials, math/fast_trig.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include "strata/math/fast_trig.h"
#include "strata/math/vec.h"

namespace strata {

/// A rectangle with corner `corner` and orthogonal edges ex, ey, as unit axes and lengths.
struct RectangleFrame {
  Vec3 corner, x, y, z;  ///< z = x cross y
  float x_length = 0, y_length = 0;

  static RectangleFrame make(const Vec3& corner, const Vec3& ex, const Vec3& ey) {
    RectangleFrame f;
    f.corner = corner;
    f.x_length = length(ex);
    f.y_length = length(ey);
    f.x = ex / f.x_length;
    f.y = ey / f.y_length;
    f.z = cross(f.x, f.y);
    return f;
  }
};

class SphericalRectangle {
 public:
  /// Below this (sr) the solid angle, a difference of angles near pi/2, has lost too
  /// many digits in float; the lamp is small enough there that area sampling is as good.
  static constexpr float kMinSolidAngle = 1e-3f;

  static std::optional<SphericalRectangle> make(const Vec3& o, const Vec3& corner, const Vec3& ex, const Vec3& ey) {
    return make(o, RectangleFrame::make(corner, ex, ey));
  }

  /// The rectangle seen from `o`. Empty when `o` lies in the rectangle's plane or the
  /// solid angle is below kMinSolidAngle.
  static std::optional<SphericalRectangle> make(const Vec3& o, const RectangleFrame& f) {
    SphericalRectangle r;
    r.o_ = o;
    r.x_ = f.x;
    r.y_ = f.y;
    r.z_ = f.z;
    const Vec3 d = f.corner - o;
    r.z0_ = dot(d, r.z_);
    if (r.z0_ > 0) {
      r.z_ = -r.z_;
      r.z0_ = -r.z0_;
    }
    if (!(r.z0_ < 0)) return std::nullopt;
    const float x0 = dot(d, r.x_), y0 = dot(d, r.y_);
    const float x1 = x0 + f.x_length, y1 = y0 + f.y_length;
    r.x0_ = x0;
    r.y0_ = y0;
    r.x1_ = x1;
    r.y1_ = y1;
    // The interior angle at a corner (x, y, z0) between the great-circle edges through
    // it is arg(+-x y + i |z0| r), r the corner's distance (the edge normals' lengths
    // cancel). Pairs are summed as the argument of a product: corners 1 and 2, 3 and 0.
    const float z2 = r.z0_ * r.z0_, az = -r.z0_;
    const float r0 = std::sqrt(x0 * x0 + y0 * y0 + z2), r1 = std::sqrt(x1 * x1 + y0 * y0 + z2);
    const float r2 = std::sqrt(x1 * x1 + y1 * y1 + z2), r3 = std::sqrt(x0 * x0 + y1 * y1 + z2);
    const float re12 = -x1 * x1 * y0 * y1 - z2 * r1 * r2, im12 = az * x1 * (y0 * r2 - y1 * r1);
    const float re30 = -x0 * x0 * y0 * y1 - z2 * r3 * r0, im30 = az * x0 * (y1 * r0 - y0 * r3);
    // Each pair lies in (0, 2 pi); a product with a positive real part (a sum near 0 or
    // 2 pi: the viewer almost in the lamp's plane) could wrap the wrong way when the
    // imaginary part rounds across 0, so those take the four angles one by one.
    float g12, g30;
    if (re12 < 0 && re30 < 0) {
      g12 = fast_atan2(im12, re12);
      g30 = fast_atan2(im30, re30);
      if (g12 < 0) g12 += 2.0f * kPi;
      if (g30 < 0) g30 += 2.0f * kPi;
    } else {
      const auto corner = [az](float c, float rr) { return fast_atan2(az * rr, c); };
      g12 = corner(x1 * y0, r1) + corner(-x1 * y1, r2);
      g30 = corner(x0 * y1, r3) + corner(-x0 * y0, r0);
    }
    r.b0_ = -y0 / std::sqrt(z2 + y0 * y0);  // z of the edge normal at y = y0
    r.c0_ = z2 / (z2 + y0 * y0);            // 1 - b0^2, without its cancellation
    r.b1_ = y1 / std::sqrt(z2 + y1 * y1);   // z of the edge normal at y = y1
    r.k_ = 2.0f * kPi - g30;
    r.solid_angle_ = g12 - r.k_;
    if (!(r.solid_angle_ > kMinSolidAngle) || !std::isfinite(r.solid_angle_)) return std::nullopt;
    return r;
  }

  float solid_angle() const { return solid_angle_; }

  /// A point on the rectangle as its offset from the viewer, with the offset's squared
  /// length (from the local coordinates, without a subtraction of nearby points).
  struct Offset {
    Vec3 offset;
    float distance2;
  };
  /// Directions towards the point are uniform in solid angle.
  Offset sample_offset(float u1, float u2) const {
    const float au = u1 * solid_angle_ + k_;
    float sin_au, cos_au;
    fast_sincos(au, sin_au, cos_au);
    const float fu = (cos_au * b0_ - b1_) / sin_au;
    // The paper's cu = sign(fu) / sqrt(fu^2 + b0^2) and xu = -cu z0 / sqrt(1 - cu^2),
    // folded into one root: 1 - cu^2 = (fu^2 - c0) / (fu^2 + b0^2), so xu^2 = z0^2 / t.
    const float t = std::max(1e-12f, fu * fu - c0_), z2 = z0_ * z0_;
    const float xu = std::clamp(-std::copysign(1.0f, fu) * z0_ / std::sqrt(t), x0_, x1_);
    // The squared distance to the line x = xu, from t directly: the chain of square
    // roots and divisions it starts is the sample's latency, not xu's root.
    const float d2 = z2 + z2 / t, d = std::sqrt(d2);
    const float h0 = y0_ / std::sqrt(d2 + y0_ * y0_), h1 = y1_ / std::sqrt(d2 + y1_ * y1_);
    const float hv = h0 + u2 * (h1 - h0), hv2 = hv * hv;
    const float yv = std::clamp(hv2 < 1.0f - 1e-6f ? (hv * d) / std::sqrt(1.0f - hv2) : y1_, y0_, y1_);
    return {x_ * xu + y_ * yv + z_ * z0_, xu * xu + yv * yv + z2};
  }
  /// The point itself.
  Vec3 sample(float u1, float u2) const { return o_ + sample_offset(u1, u2).offset; }

 private:
  Vec3 o_, x_, y_, z_;
  float z0_ = 0, x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0, b0_ = 0, b1_ = 0, c0_ = 0, k_ = 0, solid_angle_ = 0;
};

}  // namespace strata
