// The coefficient vectors the trade benchmarks (and some tests) sample, and the integral the
// accuracy runs estimate in closed form.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "shs/basis.h"

namespace shs::peers {

// A sharp lobe about `axis` (unit), non-negative everywhere: the squared Christoffel-Darboux
// kernel K(t) = (sum_{l <= L/2} (2l+1) / (4 pi) P_l(t))^2 at t = w . axis, L = degree, whose
// SH coefficients are k_l (4 pi / (2l+1)) Y_l^m(axis) (Funk-Hecke), k_l its Legendre ones.
std::vector<double> KernelLobe(int degree, const Vector3d& axis);

// The heat-kernel lobe : f(w) = sum_l (2l+1) / (4 pi) exp(-l (l+1) / (2 kappa))
// P_l(w . axis), coefficients exp(-l (l+1) / (2 kappa)) Y_l^m(axis). Slightly negative in
// places once truncated.
std::vector<double> HeatLobe(int degree, double kappa, const Vector3d& axis);

// Decaying normal coefficients with c_0 lifted by `lift`: smooth, negative over part of the
// domain unless the lift is large. Header-only: the tests share it.
inline std::vector<double> RandomCoefficients(int degree, uint64_t seed, double lift = 0.6) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)));
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) c[BasisIndex(l, m)] = normal(rng) / (1 + l);
  }
  c[0] = std::fabs(c[0]) + lift;
  return c;
}

// Irradiance at normal n under radiance f >= 0 given by SH coefficients on the sphere:
// integral of f(w) max(0, n . w) = sum_lm c_lm A_l Y_l^m(n), A_l = 2 pi int_0^1 t P_l(t) dt.
double Irradiance(int degree, const std::vector<double>& coeffs, const Vector3d& n);

// A fixed oblique axis, and `count` axes from a fixed seed (uniform on the sphere).
Vector3d ObliqueAxis();
std::vector<Vector3d> RandomAxes(int count, uint64_t seed);

}  // namespace shs::peers
