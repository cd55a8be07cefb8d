// The circles theta = u of f, measured: the roots of f's polynomial in phi, bracketed on a grid
// of 8 (L + 1) points and refined, and F(u) = integral over phi of max(f, 0), in closed form
// between them (engine/DESIGN.md section 10). circles.cpp measures; circle_roots.cpp finds the
// roots between grid points.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "numerics/hermite.h"
#include "numerics/polar.h"
#include "numerics/trig.h"
#include "shs/basis.h"

namespace shs::numerics {

// What the integration in theta keeps of a circle theta = u: F(u), the integral over phi of
// max(f, 0), and the signature of the positive set (its roots in phi, whether f rises through
// the first, and the sign of f when there are none).
struct Circle {
  double u = 0, weight = 0, positive = 0;
  double noise = 0;  // rounding in positive, a difference of antiderivatives
  double zero = 0;   // rounding in f on the circle
  int sign = 0;      // with no roots: +1 or -1 (0: f vanishes on the whole circle)
  bool rising = false;
  bool varies = false;            // f depends on phi here (not at the poles, nor the rim of HSH)
  uint32_t first = 0, count = 0;  // its roots, in Circles' pool
  uint32_t dip_first = 0, dip_count = 0;  // its dips, in Circles' pool
};

// A local extremum of f(u, .) that points at zero without reaching it. Between two circles its
// value may cross zero (a kink neither circle's roots show) or dip through it (an island).
struct Dip {
  double psi, value;
};

// Measures circles of f and pools their roots and dips. Counts its work (circles measured and
// critical values found) against a budget that the caller sets.
class Circles {
 public:
  Circles(Domain domain, int degree, std::span<const double> coeffs);

  // Circle u of f.
  Circle MeasureAt(double u);
  // The circles us of f, appended to out in order (weights left 0).
  void MeasureAll(const std::vector<double>& us, std::vector<Circle>& out);
  // Circle u of another polynomial t of the degree, zero the rounding in its values.
  Circle Measure(double u, const Trig& t, double zero);

  // Whether two circles' positive sets are one deformed into the other: as many roots, and
  // the cyclic matching that moves the roots least keeps rising roots rising.
  bool Same(const Circle& a, const Circle& b) const;
  // f at the critical point of f(u, .) nearest psi (updated), NaN if none is bracketed close
  // by. A fold of the zero set moves its extremum smoothly while the value crosses zero.
  double CriticalValue(double u, double& psi);
  // The critical point of circle c to follow to a kink next to c, and f there: in its arc of
  // least mass when the neighbour has fewer roots (the pair just born), in its first arc when
  // the arcs swap sign, at the extremum nearest zero when it has no roots. Measures c again.
  Dip Seed(const Circle& c, bool fewer);

  std::span<const double> Roots(const Circle& c) const {
    return {roots_.data() + c.first, c.count};
  }
  // Dip i of the pool (a reference that measuring invalidates).
  const Dip& dip(uint32_t i) const { return dips_[i]; }
  int degree() const { return polar_.degree(); }
  int grid() const { return grid_; }
  double Jacobian(double u) const { return polar_.Jacobian(u); }
  // The rounding in f on the circle loaded last (measured or searched for a critical value).
  double zero() const { return zero_; }
  // The largest |a_0| + sum |c_m| met, a bound on |f|.
  double scale() const { return scale_; }

  size_t work() const { return work_; }
  size_t budget() const { return budget_; }
  void set_budget(size_t budget) { budget_ = budget; }
  bool Spent() const { return work_ >= budget_; }

 private:
  // An interval of the grid (or a part of one): its ends, and t_'s values and slopes there.
  struct Interval {
    double lo, hi, v0, v1, d0, d1;
  };

  // t_ from circle k of polar_'s block, or from circle u alone.
  void Load(size_t k);
  void LoadAt(double u);
  // zero_ and the sizes of t_'s harmonics.
  void Bound(double zero);
  // The circle of t_, in steps.
  Circle MeasureLoaded(double u);
  void Constant(Circle& c);
  void GridValues();
  void ScanGrid();
  void IntegrateArcs(Circle& c) const;
  // The antiderivative at the end of arc i of n (after root i), which gains 2 pi a_0 per turn.
  double ArcEnd(size_t i, size_t n) const;
  double SeedPoint(const Circle& c, bool fewer);

  // circle_roots.cpp: t_'s roots in an interval, appended in order, and its dips.
  void Scan(double lo, double hi, double v0, double v1, double d0, double d1, int depth);
  void FollowDip(const Interval& in, const Hermite& p, double s, double tolerance);
  void AddCrossing(const Interval& in, const Hermite& p);
  void SplitInFour(const Interval& in, int depth);
  int Prune(uint32_t first);
  size_t WeakestArc(uint32_t first) const;
  void Drop(uint32_t first, size_t i);
  void AddRoot(const Root& root, bool rising);

  PolarParts polar_;
  int grid_;                       // points on a circle
  std::vector<double> cos_, sin_;  // cos(m phi_j), sin(m phi_j), m-major, first half of the grid
  // The circle loaded: its polynomial and derivative (derivative_: dt_ is current), the sizes
  // of its harmonics, its grid values and slopes, its roots' antiderivatives and directions.
  Trig t_, dt_;
  bool derivative_ = false;
  double amplitude_ = 0, fourth_ = 0;  // sum |c_m| and sum m^4 |c_m| over m >= 1
  double zero_ = 0;
  std::vector<double> values_, slopes_, integrals_;
  std::vector<bool> rising_;
  // Every circle measured: roots and dips pooled.
  std::vector<double> roots_;
  std::vector<Dip> dips_;
  double scale_ = 0;
  size_t work_ = 0, budget_ = 0;
};

}  // namespace shs::numerics
