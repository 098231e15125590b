// Table lookups of Color Ramp and the curve nodes, as Cycles' kernel looks up its
// ramp tables (svm/ramp.h): a position in [0, 1] over `size` entries of `stride`
// floats, linear between entries unless constant; outside [0, 1] either clamped or
// extrapolated along the slope of the table's last two entries at that end.
#pragma once

#include <cmath>

#include "math_eval.h"

namespace strata::shader {

/// Component `c` of a table of `size` entries of `stride` floats at position f.
inline float ramp_lookup(const float* table, int size, int stride, int c, float f, bool interpolate,
                         bool extrapolate) {
  const auto at = [&](int i) { return table[i * stride + c]; };
  if ((f < 0.0f || f > 1.0f) && extrapolate) {
    float t0, dy;
    if (f < 0.0f) {
      t0 = at(0);
      dy = t0 - at(1);
      f = -f;
    } else {
      t0 = at(size - 1);
      dy = t0 - at(size - 2);
      f = f - 1.0f;
    }
    return t0 + dy * f * float(size - 1);
  }
  f = clamp_cmp(f, 0.0f, 1.0f) * float(size - 1);
  const int i = std::min(std::max(int(f), 0), size - 1);  // also for a NaN position
  const float t = f - float(i);
  float a = at(i);
  if (interpolate && t > 0.0f) a = (1.0f - t) * a + t * at(i + 1);
  return a;
}

/// A table in a program's data: its entry count, then its entries.
struct RampTable {
  const float* entries = nullptr;
  int size = 0;
};

inline RampTable ramp_table(const float* data, std::uint32_t offset) {
  return {data + offset + 1, int(data[offset])};
}

}  // namespace strata::shader
