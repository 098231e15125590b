// χ² harness (see support/chi2.h).
#include "support/chi2.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace strata::test {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::string Chi2Result::summary() const {
  std::ostringstream s;
  s << "chi2 = " << statistic << ", dof = " << dof << ", p = " << p_value << ", escaped = " << escaped;
  return s.str();
}

double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  const double gln = std::lgamma(a);
  if (x < a + 1) {  // series for P, then Q = 1 - P
    double sum = 1.0 / a, term = sum, ap = a;
    for (int n = 0; n < 10000; ++n) {
      ap += 1;
      term *= x / ap;
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return std::max(0.0, 1.0 - sum * std::exp(-x + a * std::log(x) - gln));
  }
  // Continued fraction for Q (modified Lentz).
  double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::abs(c) < 1e-300) c = 1e-300;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}

Chi2Result chi2_test(const std::function<int()>& draw, const std::vector<double>& expected, int sample_count) {
  std::vector<double> observed(expected.size(), 0.0);
  int escaped = 0;
  for (int i = 0; i < sample_count; ++i) {
    const int bin = draw();
    if (bin < 0 || bin >= int(expected.size()))
      ++escaped;
    else
      observed[bin] += 1;
  }
  // Sort bins by expected count and pool the small ones.
  std::vector<int> order(expected.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
  Chi2Result r;
  double pooled_obs = 0, pooled_exp = 0;
  int cells = 0;
  for (int i : order) {
    const double e = expected[i] * sample_count;
    if (e < 5) {
      pooled_obs += observed[i];
      pooled_exp += e;
      if (pooled_exp >= 5) {
        r.statistic += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
        ++cells;
        pooled_obs = pooled_exp = 0;
      }
      continue;
    }
    r.statistic += (observed[i] - e) * (observed[i] - e) / e;
    ++cells;
  }
  if (pooled_exp > 0) {
    r.statistic += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
    ++cells;
  }
  r.dof = std::max(1, cells - 1);
  r.p_value = gamma_q(0.5 * r.dof, 0.5 * r.statistic);
  r.escaped = double(escaped) / sample_count;
  return r;
}

int sphere_bin(double x, double y, double z, int theta_bins, int phi_bins) {
  const double theta = std::acos(std::clamp(z, -1.0, 1.0));
  double phi = std::atan2(y, x);
  if (phi < 0) phi += 2 * kPi;
  const int ti = std::min(theta_bins - 1, int(theta / kPi * theta_bins));
  const int pi = std::min(phi_bins - 1, int(phi / (2 * kPi) * phi_bins));
  return ti * phi_bins + pi;
}

std::vector<double> integrate_sphere_bins(const std::function<double(double, double, double)>& pdf, int theta_bins,
                                          int phi_bins, int sub) {
  std::vector<double> out(std::size_t(theta_bins) * phi_bins, 0.0);
  const double dt = kPi / theta_bins, dp = 2 * kPi / phi_bins;
  for (int ti = 0; ti < theta_bins; ++ti)
    for (int pi = 0; pi < phi_bins; ++pi) {
      double sum = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          const double theta = (ti + (a + 0.5) / sub) * dt, phi = (pi + (b + 0.5) / sub) * dp;
          const double st = std::sin(theta);
          sum += pdf(st * std::cos(phi), st * std::sin(phi), std::cos(theta)) * st;
        }
      out[std::size_t(ti) * phi_bins + pi] = sum * dt * dp / (sub * sub);
    }
  return out;
}

}  // namespace strata::test
