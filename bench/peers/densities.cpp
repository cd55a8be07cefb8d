#include "peers/densities.h"

#include <cmath>
#include <numbers>
#include <span>

#include "numerics/quadrature.h"

namespace shs::peers {
namespace {

// P_0..P_n at t, by the three-term recurrence.
std::vector<double> Legendre(int n, double t) {
  std::vector<double> p(n + 1, 1.0);
  if (n >= 1) p[1] = t;
  for (int l = 2; l <= n; ++l) p[l] = ((2 * l - 1) * t * p[l - 1] - (l - 1) * p[l - 2]) / l;
  return p;
}

// SH coefficients of the zonal function sum_l a_l P_l(w . axis).
std::vector<double> Zonal(int degree, std::span<const double> a, const Vector3d& axis) {
  std::vector<double> y(static_cast<size_t>(BasisCount(degree)));
  EvalBasisReference<double>(Domain::kSphere, degree, axis, y);
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) y[BasisIndex(l, m)] *= a[l] * 4 * std::numbers::pi / (2 * l + 1);
  }
  return y;
}

}  // namespace

std::vector<double> KernelLobe(int degree, const Vector3d& axis) {
  // Legendre coefficients k_l = (2l+1)/2 int K P_l: the integrand has degree <= 2 L, so
  // L + 1 Gauss points are exact.
  const detail::GaussLegendreRule rule = detail::GaussLegendre(degree + 1);
  std::vector<double> k(degree + 1, 0.0);
  for (size_t q = 0; q < rule.nodes.size(); ++q) {
    const std::vector<double> p = Legendre(degree, rule.nodes[q]);
    double root = 0;
    for (int l = 0; l <= degree / 2; ++l) root += (2 * l + 1) / (4 * std::numbers::pi) * p[l];
    for (int l = 0; l <= degree; ++l)
      k[l] += rule.weights[q] * root * root * p[l] * (2 * l + 1) / 2;
  }
  return Zonal(degree, k, axis);
}

std::vector<double> HeatLobe(int degree, double kappa, const Vector3d& axis) {
  std::vector<double> a(degree + 1);
  for (int l = 0; l <= degree; ++l) {
    a[l] = (2 * l + 1) / (4 * std::numbers::pi) * std::exp(-l * (l + 1) / (2 * kappa));
  }
  return Zonal(degree, a, axis);
}

double Irradiance(int degree, const std::vector<double>& coeffs, const Vector3d& n) {
  // A_l = 2 pi int_0^1 t P_l(t) dt, a polynomial of degree l + 1 on [0, 1].
  const detail::GaussLegendreRule rule = detail::GaussLegendre(degree / 2 + 2);
  std::vector<double> a(degree + 1, 0.0);
  for (size_t q = 0; q < rule.nodes.size(); ++q) {
    const double t = (rule.nodes[q] + 1) / 2;
    const std::vector<double> p = Legendre(degree, t);
    for (int l = 0; l <= degree; ++l) a[l] += 2 * std::numbers::pi * rule.weights[q] / 2 * t * p[l];
  }
  std::vector<double> y(static_cast<size_t>(BasisCount(degree)));
  EvalBasisReference<double>(Domain::kSphere, degree, n, y);
  double e = 0;
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) e += coeffs[BasisIndex(l, m)] * a[l] * y[BasisIndex(l, m)];
  }
  return e;
}

Vector3d ObliqueAxis() {
  const double x = 0.48, y = -0.36, z = 0.8;  // unit: 0.2304 + 0.1296 + 0.64
  return {x, y, z};
}

std::vector<Vector3d> RandomAxes(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vector3d> axes;
  for (int k = 0; k < count; ++k) {
    const double z = 1 - 2 * u(rng), phi = 2 * std::numbers::pi * u(rng);
    const double s = std::sqrt(1 - z * z);
    axes.push_back({s * std::cos(phi), s * std::sin(phi), z});
  }
  return axes;
}

}  // namespace shs::peers
