// Trigonometric polynomials in phi: f on a circle of constant theta (engine/DESIGN.md
// section 10), their values and derivatives, and their roots from a bracket.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace shs::numerics {

inline constexpr double kTwoPi = 2 * std::numbers::pi;

// T(phi) = a[0] + sum_{m = 1}^{L} a[m] cos(m phi) + b[m] sin(m phi); a and b hold L + 1 terms
// (b[0] unused).
struct Trig {
  std::vector<double> a, b;

  double operator()(double phi) const {
    double value = a[0], c = 1, s = 0;
    const double c1 = std::cos(phi), s1 = std::sin(phi);
    for (size_t m = 1; m < a.size(); ++m) {
      const double next_c = c * c1 - s * s1;
      s = s * c1 + c * s1;
      c = next_c;
      value += a[m] * c + b[m] * s;
    }
    return value;
  }

  // T, T', T'' and an antiderivative of T in one pass (sin and cos of m phi by rotation).
  double Evaluate(double phi, double& slope, double& curvature, double& integral) const {
    double value = a[0], c = 1, s = 0;
    slope = curvature = 0;
    integral = a[0] * phi;
    const double c1 = std::cos(phi), s1 = std::sin(phi);
    for (size_t m = 1; m < a.size(); ++m) {
      const double next_c = c * c1 - s * s1;
      s = s * c1 + c * s1;
      c = next_c;
      const double order = static_cast<double>(m), term = a[m] * c + b[m] * s;
      value += term;
      slope += order * (b[m] * c - a[m] * s);
      curvature -= order * order * term;
      integral += (a[m] * s - b[m] * c) / order;
    }
    return value;
  }
  // T' into out (sized like this).
  void Derivative(Trig& out) const;
};

// A root x of T and T's antiderivative there.
struct Root {
  double x, integral;
};

// A root of t in [lo, hi], where t(lo) = v_lo and t(hi) differ in sign (0 counts as negative),
// from a start x. Halley's method, bisecting whenever a step would leave the bracket or shrink
// it too little. It stops at a step below 1e-5: cubic convergence leaves the root good to
// ~1e-13, and the antiderivative (stationary in the root, extrapolated over the step) to
// rounding; from a Hermite start that is one evaluation. Values within zero of 0 are roots.
Root RefineRoot(const Trig& t, double lo, double hi, double v_lo, double x, double zero = 0);

// A critical point of T: a root of dt = T' in [lo, hi], where dt(lo) = d_lo, dt(hi) = d_hi
// differ in sign, from the chord's root.
double CriticalPoint(const Trig& dt, double lo, double hi, double d_lo, double d_hi);

}  // namespace shs::numerics
