#include "numerics/trig.h"

#include <cmath>
#include <cstddef>

namespace shs::numerics {

void Trig::Derivative(Trig& out) const {
  for (size_t m = 0; m < a.size(); ++m) {
    out.a[m] = static_cast<double>(m) * b[m];
    out.b[m] = -static_cast<double>(m) * a[m];
  }
}

Root RefineRoot(const Trig& t, double lo, double hi, double v_lo, double x, double zero) {
  const bool rising = v_lo <= 0;
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int i = 0; i < 100 && hi - lo > 1e-15; ++i) {
    double slope, curvature, integral;
    const double f = t.Evaluate(x, slope, curvature, integral);
    if (std::fabs(f) <= zero) return {x, integral};
    ((f > 0) == rising ? hi : lo) = x;
    const double denominator = 2 * slope * slope - f * curvature;
    const double step = denominator != 0 ? -2 * f * slope / denominator : 0, next = x + step;
    const bool inside = step != 0 && next > lo && next < hi;
    if (inside && std::fabs(step) < 1e-5) {
      return {next, integral + step * (f + step * (0.5 * slope + step * curvature / 6))};
    }
    x = inside && std::fabs(step) < 0.25 * (hi - lo) ? next : 0.5 * (lo + hi);
  }
  double slope, curvature, integral;
  t.Evaluate(x, slope, curvature, integral);
  return {x, integral};
}

double CriticalPoint(const Trig& dt, double lo, double hi, double d_lo, double d_hi) {
  return RefineRoot(dt, lo, hi, d_lo, lo + (hi - lo) * d_lo / (d_lo - d_hi)).x;
}

}  // namespace shs::numerics
