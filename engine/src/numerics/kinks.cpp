#include "numerics/kinks.h"

#include <algorithm>
#include <cmath>

namespace shs::numerics {
namespace {

// Three points (u, the followed extremum value e, where it is psi) ascending in u, the middle
// one lowest in s e, for a parabolic search of the extremum's extremum in u.
struct Parabola {
  double u[3], e[3], psi[3];

  // Keeps three points around the lowest, with (v, ev, p) among them.
  void Keep(double v, double ev, double p, double s) {
    const int replace = (v < u[1]) == (s * ev < s * e[1]) ? 2 : 0;
    if (s * ev < s * e[1]) {
      u[replace] = u[1], e[replace] = e[1], psi[replace] = psi[1];
      u[1] = v, e[1] = ev, psi[1] = p;
    } else {
      const int side = v < u[1] ? 0 : 2;
      u[side] = v, e[side] = ev, psi[side] = p;
    }
  }
};

}  // namespace

bool Kinks::Find(const std::vector<Visit>& walk) {
  std::vector<double> added;
  Differ(walk, added);
  Islands(walk, added);
  return Merge(added);
}

// Neighbours with one fresh at least and no known kink between.
void Kinks::Differ(const std::vector<Visit>& walk, std::vector<double>& added) {
  for (size_t k = 1; k < walk.size() && !circles_.Spent(); ++k) {
    const Circle &a = *walk[k - 1].circle, &b = *walk[k].circle;
    if ((!walk[k - 1].fresh && !walk[k].fresh) || Separated(a.u, b.u)) continue;
    if (!circles_.Same(a, b)) {
      added.push_back(Locate(a, b));
    } else {
      Unpaired(a, b, added);
      Unpaired(b, a, added);
    }
  }
}

// A dip close enough to zero (for f's curvature, at most (L+1)^2 |f|, and the gap to the
// neighbours) may cross it between circles and come back.
void Kinks::Islands(const std::vector<Visit>& walk, std::vector<double>& added) {
  const int degree = circles_.degree();
  const double curvature = double(degree + 1) * (degree + 1) * circles_.scale();
  for (size_t k = 1; k + 1 < walk.size() && !circles_.Spent(); ++k) {
    const Circle& c = *walk[k].circle;
    if (!walk[k].fresh) continue;
    const double before = walk[k - 1].circle->u, after = walk[k + 1].circle->u;
    const double gap = std::max(c.u - before, after - c.u);
    if (Separated(before, after)) continue;  // circles crowd kinks anyway
    for (uint32_t d = c.dip_first; d < c.dip_first + c.dip_count; ++d) {
      const Dip dip = circles_.dip(d);
      // Touching zero to rounding: no island to find (as in Unpaired).
      if (std::fabs(dip.value) > curvature * gap * gap || std::fabs(dip.value) <= c.zero) continue;
      Island(before, c.u, after, dip, added);
    }
  }
}

// Kinks found twice (from either side, or again by a later round) are one: where the followed
// extremum value crosses zero slowly (a shallow band, a pair born at a near-double root)
// rounding places it only to ~1e-16 |f| over that slope, and each copy would be a kink to
// grade the rules towards, each round. Two real kinks within 1e-9 bound a sliver whose part in
// Z+ is far below the rules' error.
bool Kinks::Merge(const std::vector<double>& added) {
  const size_t known = kinks_.size();
  kinks_.insert(kinks_.end(), added.begin(), added.end());
  std::sort(kinks_.begin(), kinks_.end());
  const auto twin = [](double a, double b) { return b - a < 1e-9; };
  kinks_.erase(std::unique(kinks_.begin(), kinks_.end(), twin), kinks_.end());
  return kinks_.size() > known;
}

bool Kinks::Separated(double lo, double hi) const {
  const auto it = std::upper_bound(kinks_.begin(), kinks_.end(), lo);
  return it != kinks_.end() && *it < hi;
}

// The kink between circles a and b (a.u < b.u) whose positive sets differ: where the followed
// extremum value crosses zero, or, when that is not bracketed, bisection on the signature down
// to a bracket where it is.
double Kinks::Locate(Circle a, Circle b) {
  for (int depth = 0;; ++depth) {
    const bool from_a = a.count != b.count ? a.count > b.count : a.varies || !b.varies;
    const Dip seed = circles_.Seed(from_a ? a : b, a.count != b.count);
    double psi_other = seed.psi;
    const double e_other = circles_.CriticalValue((from_a ? b : a).u, psi_other);
    if (seed.value * e_other < 0) {
      return from_a ? Illinois(a.u, b.u, seed.value, e_other, seed.psi, psi_other)
                    : Illinois(a.u, b.u, e_other, seed.value, psi_other, seed.psi);
    }
    const double mid = 0.5 * (a.u + b.u);
    if (depth == 30 || circles_.Spent() || !(mid > a.u && mid < b.u)) return mid;
    const Circle m = circles_.MeasureAt(mid);
    if (m.count == 0 && m.sign == 0) return mid;
    (circles_.Same(a, m) ? a : b) = m;
  }
}

// The zero in (lo, hi) of the extremum value followed from psi_lo and psi_hi, by the Illinois
// variant of regula falsi.
double Kinks::Illinois(double lo, double hi, double e_lo, double e_hi, double psi_lo,
                       double psi_hi) {
  int side = 0;
  for (int i = 0; i < 100 && hi - lo > 1e-14 && !circles_.Spent(); ++i) {
    double u = (lo * e_hi - hi * e_lo) / (e_hi - e_lo);
    if (!(u > lo && u < hi)) u = 0.5 * (lo + hi);
    double psi = u - lo < hi - u ? psi_lo : psi_hi;
    double e = circles_.CriticalValue(u, psi);
    if (e == 0) return u;
    if (e != e) {  // lost the extremum there: bisect instead
      u = 0.5 * (lo + hi);
      psi = psi_lo;
      e = circles_.CriticalValue(u, psi);
      if (e != e || e == 0) return u;
      side = 0;
    }
    if ((e > 0) == (e_lo > 0)) {
      lo = u, e_lo = e, psi_lo = psi;
      if (side == -1) e_hi *= 0.5;
      side = -1;
    } else {
      hi = u, e_hi = e, psi_hi = psi;
      if (side == 1) e_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

// Alike circles a and b, where a has a dip that b lacks: follows it to b, and if its value
// changed sign, adds that kink and the one that must undo it (looked for on either side).
void Kinks::Unpaired(const Circle& a, const Circle& b, std::vector<double>& added) {
  const double reach = 2 * kTwoPi / circles_.grid() + 2 * std::fabs(b.u - a.u);
  for (uint32_t i = a.dip_first; i < a.dip_first + a.dip_count; ++i) {
    const Dip dip = circles_.dip(i);  // a copy: measuring appends to the pool
    // f touching zero to rounding: its change of sign, if any, is b's roots (or rounding).
    if (std::fabs(dip.value) <= a.zero || Paired(dip, b, reach)) continue;
    double psi_a = dip.psi;
    const double ea = circles_.CriticalValue(a.u, psi_a), zero_a = circles_.zero();
    double psi_b = psi_a;
    const double eb = circles_.CriticalValue(b.u, psi_b);
    // A change of sign by more than rounding on either side.
    if (!(ea * eb < 0) || std::fabs(ea) <= zero_a || std::fabs(eb) <= circles_.zero()) continue;
    const bool up = a.u < b.u;
    const double kink =
        up ? Illinois(a.u, b.u, ea, eb, psi_a, psi_b) : Illinois(b.u, a.u, eb, ea, psi_b, psi_a);
    added.push_back(kink);
    const Circle& lo = up ? a : b;
    const Circle& hi = up ? b : a;
    const double eta = 1e-6 * (hi.u - lo.u);
    const Circle below = circles_.MeasureAt(kink - eta);
    if (!circles_.Same(lo, below)) added.push_back(Locate(lo, below));
    const Circle above = circles_.MeasureAt(kink + eta);
    if (!circles_.Same(above, hi)) added.push_back(Locate(above, hi));
  }
}

// Whether b has a dip of the same sign within reach of dip's.
bool Kinks::Paired(const Dip& dip, const Circle& b, double reach) const {
  for (uint32_t j = b.dip_first; j < b.dip_first + b.dip_count; ++j) {
    const Dip& other = circles_.dip(j);
    const double d = std::fabs(other.psi - dip.psi);
    if ((other.value > 0) == (dip.value > 0) && std::min(d, kTwoPi - d) < reach) return true;
  }
  return false;
}

// Follows the dip's extremum value over [u0, u2] by parabolic steps towards its extremum in u;
// adds the two kinks of the island if the value crosses zero.
void Kinks::Island(double u0, double u1, double u2, const Dip& dip, std::vector<double>& added) {
  const double s = dip.value > 0 ? 1 : -1;
  Parabola t{{u0, u1, u2}, {}, {}};
  for (int i : {1, 0, 2}) {
    t.psi[i] = i == 1 ? dip.psi : t.psi[1];
    t.e[i] = circles_.CriticalValue(t.u[i], t.psi[i]);
    // Lost, a crossing at a circle (the others see that), or zero to rounding.
    if (!(s * t.e[i] > circles_.zero())) return;
  }
  for (int iteration = 0; iteration < 12; ++iteration) {
    const double slope0 = (t.e[1] - t.e[0]) / (t.u[1] - t.u[0]);
    const double slope2 = (t.e[2] - t.e[1]) / (t.u[2] - t.u[1]);
    const double curvature = (slope2 - slope0) / (t.u[2] - t.u[0]);
    if (!(s * curvature > 0)) return;  // no extremum towards zero
    const double v = 0.5 * (t.u[0] + t.u[1]) - 0.5 * slope0 / curvature;
    if (!(v > t.u[0] && v < t.u[2]) || std::fabs(v - t.u[1]) < 1e-13) return;
    const double predicted = t.e[1] + (v - t.u[1]) * (slope0 + curvature * (v - t.u[0]));
    double p = t.psi[1];
    const double ev = circles_.CriticalValue(v, p);
    if (ev != ev) return;
    if (s * ev < -circles_.zero()) {
      added.push_back(Illinois(t.u[0], v, t.e[0], ev, t.psi[0], p));
      added.push_back(Illinois(v, t.u[2], ev, t.e[2], p, t.psi[2]));
      return;
    }
    if (std::fabs(ev - predicted) < 0.1 * std::fabs(ev)) return;  // an extremum clear of 0
    t.Keep(v, ev, p, s);
  }
}

}  // namespace shs::numerics
