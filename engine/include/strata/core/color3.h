// Color3: a linear RGB colour in the scene-linear space, as the scene descriptions hold it.
#pragma once

namespace strata {

struct Color3 {
  float r = 0, g = 0, b = 0;
};

}  // namespace strata
