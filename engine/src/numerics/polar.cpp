#include "numerics/polar.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "simd/basis.h"

namespace shs::numerics {
namespace {

// f on a circle, a sum of (L + 1)^2 terms, rounds to within this times the sum of their sizes.
constexpr double kRounding = 1e-14;

}  // namespace

PolarParts::PolarParts(Domain domain, int degree, std::span<const double> coeffs)
    : hemisphere_(domain == Domain::kHemisphere), degree_(degree), coeffs_(coeffs) {}

// z = cos(u), or on the hemisphere the z whose HSH argument 2 z - 1 is cos(u).
void PolarParts::Direction(double u, double& x, double& z) const {
  if (hemisphere_) {
    z = 0.5 * (1 + std::cos(u));
    x = u >= std::numbers::pi ? 1 : std::sin(0.5 * u) * std::sqrt(1 + z);
  } else {
    z = std::cos(u);
    x = u <= 0 || u >= std::numbers::pi ? 0 : std::sin(u);
  }
}

double PolarParts::Jacobian(double u) const { return (hemisphere_ ? 0.5 : 1.0) * std::sin(u); }

void PolarParts::Evaluate(const double* u, size_t n) {
  n_ = n;
  xs_.resize(n);
  ys_.assign(n, 0.0);
  zs_.resize(n);
  for (size_t k = 0; k < n; ++k) Direction(u[k], xs_[k], zs_[k]);
  radial_.resize(static_cast<size_t>(BasisCount(degree_)) * n);
  simd::EvalBasis<double>(hemisphere_, degree_, n, xs_.data(), ys_.data(), zs_.data(),
                          radial_.data(), n);
}

double PolarParts::Load(size_t k, Trig& t) const {
  std::fill(t.a.begin(), t.a.end(), 0.0);
  std::fill(t.b.begin(), t.b.end(), 0.0);
  double magnitude = 0;
  for (int l = 0; l <= degree_; ++l) {
    for (int m = 0; m <= l; ++m) {
      const double r = radial_[static_cast<size_t>(BasisIndex(l, m)) * n_ + k];
      const double ca = coeffs_[BasisIndex(l, m)] * r;
      t.a[m] += ca;
      magnitude += std::fabs(ca);
      if (m > 0) {
        const double cb = coeffs_[BasisIndex(l, -m)] * r;
        t.b[m] += cb;
        magnitude += std::fabs(cb);
      }
    }
  }
  return kRounding * magnitude;
}

}  // namespace shs::numerics
