// One χ² goodness-of-fit harness for every sampler: samples are dropped into bins,
// the expected probability of each bin comes from integrating the sampler's pdf, and
// bins with small expected counts are pooled (Mitsuba 3's chi2.py does the same).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace strata::test {

struct Chi2Result {
  double statistic = 0;
  int dof = 0;
  double p_value = 1;
  double escaped = 0;  ///< fraction of samples outside every bin
  std::string summary() const;
};

/// `draw()` returns the bin of one new sample, or -1 when it falls outside all bins.
/// `expected[i]` is the probability of bin i. Bins expecting fewer than 5 samples
/// are pooled together. Samples where the pdf is zero are caught by the callers'
/// pointwise checks (pdf of each sample), which a pooled bin could hide.
Chi2Result chi2_test(const std::function<int()>& draw, const std::vector<double>& expected, int sample_count);

/// Probability of each (theta, phi) bin of the sphere for a solid-angle pdf,
/// integrated with `sub` x `sub` midpoints per bin.
std::vector<double> integrate_sphere_bins(const std::function<double(double, double, double)>& pdf, int theta_bins,
                                          int phi_bins, int sub = 8);
/// The (theta, phi) bin of a unit direction.
int sphere_bin(double x, double y, double z, int theta_bins, int phi_bins);

/// Regularised upper incomplete gamma Q(a, x): the χ² p-value is Q(dof/2, stat/2).
double gamma_q(double a, double x);

}  // namespace strata::test
