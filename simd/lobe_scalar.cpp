// The scalar twin of lobe-inl.h, and the deterministic path that baking re-decides close calls
// with: plain double arithmetic and libm, the same on every CPU this binary runs on.
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "simd/lobe.h"
#include "simd/recurrence.h"

namespace shs::simd {

void EvalLobeScalar(bool hemisphere, int l, int m, size_t n, const double* u, const double* v,
                    double* y) {
  const Recurrence<double> rec = RecurrenceFor<double>(l);
  const double scale = hemisphere ? std::numbers::sqrt2 : 1.0;
  const int am = std::abs(m);
  for (size_t k = 0; k < n; ++k) {
    const bool upper = u[k] <= 0.5;
    const double sign = upper ? 1 : -1, uu = upper ? 2 * u[k] : 2 - 2 * u[k];
    if (am == 0) {
      double v1 = rec.pole[0] * scale, e1 = 0, e2 = 0, parity = 1;
      size_t tri = 0;
      for (int j = 1; j <= l; ++j) {
        tri += static_cast<size_t>(j);
        const double e = rec.a[tri] * (e1 + uu * v1) - rec.ab[tri] * e2;
        e2 = e1;
        e1 = e;
        v1 = rec.pole[j] * scale - e;
        parity *= sign;
      }
      y[k] = parity * v1;
      continue;
    }
    size_t tri = TriangleIndex(am, am);
    double q1 = rec.a[tri] * scale, q2 = 0;
    for (int j = am + 1; j <= l; ++j) {
      tri += static_cast<size_t>(j);
      const double q = rec.a[tri] * sign * (q1 - uu * q1) - rec.ab[tri] * q2;
      q2 = q1;
      q1 = q;
    }
    const double s = 2 * std::sqrt(u[k] * (1 - u[k]));
    const double angle = 2 * std::numbers::pi * am * v[k];
    y[k] = q1 * std::pow(s, am) * (m > 0 ? std::cos(angle) : std::sin(angle));
  }
}

}  // namespace shs::simd
