// The roots of a circle's polynomial between grid points. The cubic Hermite interpolant stays
// within HermiteError of t_: where it clears that, there is no root; where an extremum inside
// comes closer (a pair of roots just born between grid points) it is found; where two might
// (the end slopes agree, or a max and a min beside one root), the interval is split. Arcs on
// which f is within rounding of zero are then merged away (Prune).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "numerics/circles.h"

namespace shs::numerics {

// The ends come as scalars, in registers: this is the integrator's hottest call.
void Circles::Scan(double lo, double hi, double v0, double v1, double d0, double d1, int depth) {
  const Interval in{lo, hi, v0, v1, d0, d1};
  const double h = in.hi - in.lo, tolerance = HermiteError(fourth_, h);
  const Hermite p{in.v0, in.v1, in.d0 * h, in.d1 * h};
  const bool crossing = (in.v0 > 0) != (in.v1 > 0);
  const double s = in.v0 > 0 ? 1 : -1;
  // An extremum pointing at zero; one on a grid point (as at phi = 0 for f even in phi)
  // counts for both intervals there.
  const bool toward = !crossing && s * in.d0 <= 0 && s * in.d1 >= 0 && (in.d0 != 0 || in.d1 != 0);
  const double clear = crossing ? 0 : std::min(s * in.v0, s * in.v1) - p.Bow();
  if (!crossing && clear > tolerance) {
    if (toward) {
      // Exact enough, and cheap, far from zero.
      const bool near = clear < 0.05 * (std::fabs(t_.a[0]) + amplitude_);
      dips_.push_back({in.lo + 0.5 * h, near ? p.ExtremumValue() : s * clear});
    }
    return;
  }
  if (toward) {
    FollowDip(in, p, s, tolerance);
  } else if (depth < 4 && p.MayHidePair(s, crossing, tolerance)) {
    SplitInFour(in, depth);
  } else if (crossing) {
    AddCrossing(in, p);
  }
}

// An extremum pointing at zero within the tolerance of it: t_'s own, a critical point, and if
// it passes zero the two roots either side.
void Circles::FollowDip(const Interval& in, const Hermite& p, double s, double tolerance) {
  const double extremum = p.ExtremumValue();
  dips_.push_back({in.lo + 0.5 * (in.hi - in.lo), extremum});
  if (s * extremum > tolerance) return;
  if (!derivative_) t_.Derivative(dt_);
  derivative_ = true;
  const double psi = CriticalPoint(dt_, in.lo, in.hi, in.d0, in.d1), e = t_(psi);
  dips_.back() = {psi, e};
  if (!(s * e < -zero_)) return;  // not through zero, or by rounding only
  const double left = psi - in.lo, right = in.hi - psi;
  const Hermite pl{in.v0, e, in.d0 * left, 0}, pr{e, in.v1, 0, in.d1 * right};
  AddRoot(RefineRoot(t_, in.lo, psi, in.v0, in.lo + left * pl.Root(), zero_), s < 0);
  AddRoot(RefineRoot(t_, psi, in.hi, e, psi + right * pr.Root(), zero_), s > 0);
}

// One root where the ends differ in sign. On a grid point to rounding (sin(m phi) at phi = 0,
// and wherever m phi is a multiple of pi there): no search.
void Circles::AddCrossing(const Interval& in, const Hermite& p) {
  if (std::fabs(in.v0) <= zero_ || std::fabs(in.v1) <= zero_) {
    const double x = std::fabs(in.v0) <= std::fabs(in.v1) ? in.lo : in.hi;
    double slope, curvature, integral;
    t_.Evaluate(x, slope, curvature, integral);
    AddRoot({x, integral}, in.v0 <= 0);
    return;
  }
  const double x = in.lo + (in.hi - in.lo) * p.Root();
  AddRoot(RefineRoot(t_, in.lo, in.hi, in.v0, x, zero_), in.v0 <= 0);
}

void Circles::SplitInFour(const Interval& in, int depth) {
  const double h = in.hi - in.lo;
  double v = in.v0, d = in.d0;
  for (int k = 1; k <= 4; ++k) {
    const double x = in.lo + 0.25 * h * k;
    double slope = in.d1, curvature, integral;
    const double value = k == 4 ? in.v1 : t_.Evaluate(x, slope, curvature, integral);
    Scan(x - 0.25 * h, x, v, value, d, slope, depth + 1);
    v = value;
    d = slope;
  }
}

// Merges the arcs between the roots just found (from first in roots_) on which f is within
// rounding of zero (on average at most zero_) into their neighbours, the weakest first: there
// f touches zero (a double root, as where a squared polynomial vanishes), and the roots that
// rounding makes of it would come and go from circle to circle, each a kink to locate. F
// moves by at most zero_ times their length. Returns the sign of f if no root is left, else 0.
int Circles::Prune(uint32_t first) {
  for (;;) {
    const size_t n = roots_.size() - first;
    if (n < 2) return 0;
    const size_t weakest = WeakestArc(first);
    if (weakest == n) return 0;
    if (n == 2) {
      const int sign = rising_[1 - weakest] ? 1 : -1;
      roots_.resize(first);
      integrals_.clear();
      rising_.clear();
      return sign;
    }
    // Roots weakest and weakest + 1 (cyclically) go.
    if (weakest + 1 < n) {
      Drop(first, weakest + 1);
      Drop(first, weakest);
    } else {
      Drop(first, weakest);
      Drop(first, 0);
    }
  }
}

// The arc of least mean |f| among those within rounding of zero; n (the roots' count) if none.
size_t Circles::WeakestArc(uint32_t first) const {
  const size_t n = roots_.size() - first;
  size_t weakest = n;
  double least = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const bool last = i + 1 == n;
    const double width =
        (last ? roots_[first] + kTwoPi : roots_[first + i + 1]) - roots_[first + i];
    const double mass = std::fabs(ArcEnd(i, n) - integrals_[i]);
    if (!(mass <= zero_ * width)) continue;
    const double level = width > 0 ? mass / width : 0;
    if (level < least) least = level, weakest = i;
  }
  return weakest;
}

void Circles::Drop(uint32_t first, size_t i) {
  roots_.erase(roots_.begin() + static_cast<std::ptrdiff_t>(first + i));
  integrals_.erase(integrals_.begin() + static_cast<std::ptrdiff_t>(i));
  rising_.erase(rising_.begin() + static_cast<std::ptrdiff_t>(i));
}

void Circles::AddRoot(const Root& root, bool rising) {
  roots_.push_back(root.x);
  integrals_.push_back(root.integral);
  rising_.push_back(rising);
}

}  // namespace shs::numerics
