// A ray segment: origin, unit direction and the parametric interval [tmin, tmax].
#pragma once

#include <limits>

#include "strata/math/vec.h"

namespace strata {

struct Ray {
  Vec3 origin;
  Vec3 direction;  ///< unit length
  float tmin = 0;
  float tmax = std::numeric_limits<float>::infinity();
};

}  // namespace strata
