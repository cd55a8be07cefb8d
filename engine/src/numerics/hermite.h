// The cubic Hermite interpolant of a trigonometric polynomial between two grid points, and the
// bound on how far the polynomial strays from it: what decides whether roots can hide there.
#pragma once

#include <algorithm>
#include <cmath>

namespace shs::numerics {

// The cubic p on [0, 1] with values v0, v1 and slopes g0, g1 at its ends (in u, the slopes
// in phi times the interval's width).
struct Hermite {
  double v0, v1, g0, g1;

  double operator()(double u) const {
    const double u2 = u * u, u3 = u2 * u;
    return v0 * (2 * u3 - 3 * u2 + 1) + g0 * (u3 - 2 * u2 + u) + v1 * (3 * u2 - 2 * u3) +
           g1 * (u3 - u2);
  }

  // p is its chord plus u (1 - u) times a linear term: it strays from the chord by at most this.
  double Bow() const {
    const double rise = v1 - v0;
    return 0.25 * std::max(std::fabs(g0 - rise), std::fabs(g1 - rise));
  }
  // The roots of p' in (0, 1), ascending, into u; returns how many.
  int Extrema(double* u) const;
  // The value at p's extremum inside (its end slopes differ in sign); of two, the nearer zero.
  double ExtremumValue() const;
  // The root in (0, 1) when v0 and v1 differ in sign: Newton from the chord's.
  double Root() const;
  // Whether p has a max and a min inside that could hide two roots more than its ends show,
  // for the sign s of v0: both within tolerance of zero's other side where p crosses zero
  // (crossing), else either within tolerance of zero.
  bool MayHidePair(double s, bool crossing, double tolerance) const;
};

// A bound on |T - p| over an interval of width h, for T whose sum of m^4 |c_m| is fourth (which
// bounds T''''): twice the interpolation error M4 h^4 / 384.
inline double HermiteError(double fourth, double h) {
  const double h2 = h * h;
  return 2 * fourth * h2 * h2 / 384;
}

}  // namespace shs::numerics
