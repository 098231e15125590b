// What the BSDF tests share: directions, the incident angles every lobe is checked
// at, and check_lobe(), the pointwise, χ², energy and reciprocity checks of one lobe.
#pragma once

#include <string>
#include <utility>
#include <variant>

#include "strata/bsdf/lobes.h"

namespace strata::test {

/// The unit direction at polar angle theta and azimuth phi (z up).
Vec3 direction(float theta, float phi);

inline constexpr float kIncidentAngles[] = {0.05f, 0.6f, 1.1f, 1.45f, 1.55f};  // 1.55 rad: 89 degrees

MicrofacetDistribution microfacet_distribution(MicrofacetModel m, float ax, float ay);

struct LobeCase {
  std::string name;
  AnyLobe lobe;
  bool reciprocal;
  bool conserves;        ///< all energy reflected or transmitted (within a tolerance)
  bool chi2 = true;      ///< too peaked to bin: pointwise checks only
  double max_energy = 1.0;  ///< the model's own bound on the integral of f cos
  float chi2_max_theta = 2.0f;  ///< above this incidence the peak is too narrow to bin
  float transmitted_scale = 1.0f;  ///< eta^2: undoes the radiance scaling for the energy check
};

template <typename F>
auto visit(const AnyLobe& l, F&& f) {
  return std::visit(std::forward<F>(f), l);
}

/// Every lobe's contract (bsdf/lobe.h) at kIncidentAngles: χ² of sample() against
/// pdf(), pdf() equal to the pdf sample() returned, sample weights equal to eval / pdf,
/// energy never above the model's bound (and near one where it conserves energy),
/// reciprocity where the model is reciprocal.
void check_lobe(const LobeCase& c);

/// The mean sample weight (the lobe's albedo seen from wo, by sampling), checking
/// that pdf() is what each sample states; `transmitted`: the part below the surface.
double sampled_albedo(const AnyLobe& lobe, const Vec3& wo, double* transmitted = nullptr);

}  // namespace strata::test
