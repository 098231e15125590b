// The 4x4 matrix type of the scene description (placement of objects, lamps and the
// camera), here so that math/transform.h can build its affine transforms from it
// without depending on the scene.
#pragma once

#include <array>

namespace strata {

using Matrix4d = std::array<double, 16>;  ///< row-major, m[4*row + col]

inline constexpr Matrix4d identity_matrix() {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

}  // namespace strata
