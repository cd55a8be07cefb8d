#include "numerics/cell_integrals.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "numerics/quadrature.h"

namespace shs::detail {

void PolarBandIntegrals(Domain domain, int degree, double z0, double z1, std::span<double> out) {
  const bool hemisphere = domain == Domain::kHemisphere;
  const double dz_dt = hemisphere ? 0.5 : 1.0;  // dz = (dz/dt) sin a da
  const auto angle = [&](double z) {
    return std::acos(std::clamp(hemisphere ? 2 * z - 1 : z, -1.0, 1.0));
  };
  const double a0 = angle(z1), a1 = angle(z0);
  const GaussLegendreRule rule = GaussLegendre(degree / 2 + 8);
  std::fill(out.begin(), out.end(), 0.0);
  std::vector<double> y(static_cast<size_t>(BasisCount(degree)));
  for (size_t q = 0; q < rule.nodes.size(); ++q) {
    const double a = 0.5 * (a0 + a1) + 0.5 * (a1 - a0) * rule.nodes[q];
    const double weight = 0.5 * (a1 - a0) * rule.weights[q] * std::sin(a) * dz_dt;
    const double z = hemisphere ? (1 + std::cos(a)) / 2 : std::cos(a);
    // At phi = 0 the cosine terms (m >= 0) are the polar parts themselves.
    EvalBasisReference<double>(domain, degree, Vector3d{std::sqrt(std::max(0.0, 1 - z * z)), 0, z},
                               y);
    for (int l = 0; l <= degree; ++l) {
      for (int m = 0; m <= l; ++m) out[BasisIndex(l, m)] += weight * y[BasisIndex(l, m)];
    }
  }
  for (int l = 1; l <= degree; ++l) {
    for (int m = 1; m <= l; ++m) out[BasisIndex(l, -m)] = out[BasisIndex(l, m)];
  }
}

void AzimuthIntegrals(int degree, double phi0, double phi1, std::span<double> out) {
  out[degree] = phi1 - phi0;
  for (int m = 1; m <= degree; ++m) {
    out[degree + m] = (std::sin(m * phi1) - std::sin(m * phi0)) / m;
    out[degree - m] = (std::cos(m * phi0) - std::cos(m * phi1)) / m;
  }
}

}  // namespace shs::detail
