#include "shs/density.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "kernels.h"
#include "proposal/choice.h"
#include "proposal/proposal.h"
#include "quadrature.h"
#include "shs/error.h"
#include "shs/lobes.h"
#include "simd/basis.h"
#include "validate.h"

namespace shs {

const char* SampleModeName(SampleMode mode) {
  switch (mode) {
    case SampleMode::kMixture:
      return "mixture";
    case SampleMode::kExact:
      return "exact";
    case SampleMode::kPaper:
      return "paper";
  }
  return "unknown";
}

const char* ProposalName(Proposal proposal) {
  switch (proposal) {
    case Proposal::kLobes:
      return "lobes";
    case Proposal::kKernels:
      return "kernels";
    case Proposal::kAuto:
      return "auto";
  }
  return "unknown";
}

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
// The most graded cuts beside a kink (3^40 spans any gap from the 1e-9 twins merge).
constexpr int kGrading = 40;
// The most circles measured, as a multiple of the first layout's nodes (see Integrate).
constexpr size_t kBudget = 16;
// f on a circle, a sum of (L + 1)^2 terms, rounds to within this times the sum of their sizes.
constexpr double kRounding = 1e-14;

// f at fixed theta as a trigonometric polynomial in phi:
// a[0] + sum_m a[m] cos(m phi) + b[m] sin(m phi).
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
  void Derivative(Trig& out) const {
    for (size_t m = 0; m < a.size(); ++m) {
      out.a[m] = static_cast<double>(m) * b[m];
      out.b[m] = -static_cast<double>(m) * a[m];
    }
  }
};

// A root of t in [lo, hi], where t(lo) = v_lo and t(hi) differ in sign (0 counts as negative),
// from a start x, with t's antiderivative there. Halley's method, bisecting whenever a step
// would leave the bracket or shrink it too little. It stops at a step below 1e-5: cubic
// convergence leaves the root good to ~1e-13, and the antiderivative (stationary in the root,
// extrapolated over the step) to rounding. From a Hermite start that is one evaluation.
struct Root {
  double x, integral;
};

Root RefineRoot(const Trig& t, double lo, double hi, double v_lo, double x, double zero = 0) {
  const bool rising = v_lo <= 0;
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int i = 0; i < 100 && hi - lo > 1e-15; ++i) {
    double slope, curvature, integral;
    const double f = t.Evaluate(x, slope, curvature, integral);
    if (std::fabs(f) <= zero) return {x, integral};
    ((f > 0) == rising ? hi : lo) = x;
    const double denominator = 2 * slope * slope - f * curvature;
    const double step = denominator != 0 ? -2 * f * slope / denominator : 0, next = x + step;
    const bool inside = step != 0 && next > lo && next < hi;
    if (inside && std::fabs(step) < 1e-5) {
      return {next, integral + step * (f + step * (0.5 * slope + step * curvature / 6))};
    }
    x = inside && std::fabs(step) < 0.25 * (hi - lo) ? next : 0.5 * (lo + hi);
  }
  double slope, curvature, integral;
  t.Evaluate(x, slope, curvature, integral);
  return {x, integral};
}

// A critical point of T: a root of dt = T' in [lo, hi], where dt(lo) = d_lo, dt(hi) = d_hi.
double CriticalPoint(const Trig& dt, double lo, double hi, double d_lo, double d_hi) {
  return RefineRoot(dt, lo, hi, d_lo, lo + (hi - lo) * d_lo / (d_lo - d_hi)).x;
}

// The cubic p on [0, 1] with values v0, v1 and slopes g0, g1 at its ends (cubic Hermite).
struct Hermite {
  double v0, v1, g0, g1;

  double operator()(double u) const {
    const double u2 = u * u, u3 = u2 * u;
    return v0 * (2 * u3 - 3 * u2 + 1) + g0 * (u3 - 2 * u2 + u) + v1 * (3 * u2 - 2 * u3) +
           g1 * (u3 - u2);
  }

  // The roots of p' = qa u^2 + qb u + g0 in (0, 1), ascending; returns how many.
  int Extrema(double* u) const {
    const double qa = 6 * (v0 - v1) + 3 * (g0 + g1), qb = 6 * (v1 - v0) - 4 * g0 - 2 * g1;
    const double disc = qb * qb - 4 * qa * g0;
    if (!(disc >= 0)) return 0;
    const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
    double roots[2] = {qa != 0 ? q / qa : -1.0, q != 0 ? g0 / q : -1.0};
    if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
    int count = 0;
    for (double r : roots) {
      if (r > 0 && r < 1) u[count++] = r;
    }
    return count;
  }

  // The root in (0, 1) when v0 and v1 differ in sign: Newton from the chord's.
  double Root() const {
    double u = v0 / (v0 - v1);
    for (int i = 0; i < 3; ++i) {
      const double u2 = u * u;
      const double slope =
          6 * (v0 - v1) * (u2 - u) + g0 * (3 * u2 - 4 * u + 1) + g1 * (3 * u2 - 2 * u);
      const double next = slope != 0 ? u - (*this)(u) / slope : -1;
      if (!(next > 0 && next < 1)) break;
      u = next;
    }
    return u;
  }
};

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
  uint32_t first = 0, count = 0;  // its roots, in PositivePart::roots_
  uint32_t dip_first = 0, dip_count = 0;  // in PositivePart::dips_
};

// A local extremum of f(u, .) that points at zero without reaching it. Between two circles its
// value may cross zero (a kink neither circle's roots show) or dip through it (an island).
struct Dip {
  double psi, value;
};

// A stretch of theta between cuts, some of them kinks of F. With no kink it takes a 6-point
// Gauss rule; towards a kink at an end the 12-point rule mapped u = u* + (width) t^2, which
// makes F - smooth ~ |u - u*|^(3/2) (a root pair born) or ~ |u - u*| (the whole circle changing
// sign) analytic in t; kinked at both ends, it is halved first.
struct Stretch {
  double lo, hi;
  bool kink_lo, kink_hi;
  uint32_t first = 0, count = 0;  // its nodes, in PositivePart::circles_
  bool operator==(const Stretch& o) const {
    return lo == o.lo && hi == o.hi && kink_lo == o.kink_lo && kink_hi == o.kink_hi;
  }
};

// Z+ as the integral over theta (the HSH argument's angle on the hemisphere) of F(theta).
// Circles start on 8 (L+1) even panels, 6 Gauss nodes each. Neighbouring circles whose
// positive sets differ, or whose near-zero extrema do not pair up, bracket a kink: an extremum
// value of f(theta, .) crossing zero, followed to its zero (~1e-14). The poles and the rim are
// circles too, so that caps there are seen. Stretches are then cut at kinks and halved where
// their rule looks unconverged, and the circles measured anew, until neither finds more.
class PositivePart {
 public:
  PositivePart(Domain domain, int degree, std::span<const double> coeffs)
      : hemisphere_(domain == Domain::kHemisphere),
        degree_(degree),
        coeffs_(coeffs),
        grid_(8 * (degree + 1)),
        panels_(8 * (degree + 1)),
        rule_(detail::GaussLegendre(6)),
        kink_rule_(detail::GaussLegendre(12)) {
    for (Trig* t : {&t_, &dt_}) {
      t->a.assign(static_cast<size_t>(degree) + 1, 0.0);
      t->b.assign(static_cast<size_t>(degree) + 1, 0.0);
    }
    // cos(m phi_j) and sin(m phi_j), m-major, for the first half of the grid.
    const int half = grid_ / 2;
    cos_.resize(static_cast<size_t>(half) * (degree + 1));
    sin_.resize(cos_.size());
    for (int m = 0; m <= degree; ++m) {
      for (int j = 0; j < half; ++j) {
        cos_[static_cast<size_t>(m) * half + j] = std::cos(kTwoPi * j * m / grid_);
        sin_[static_cast<size_t>(m) * half + j] = std::sin(kTwoPi * j * m / grid_);
      }
    }
    values_.resize(static_cast<size_t>(grid_));
    slopes_.resize(values_.size());
    LegendreTable(rule_, legendre_);
    LegendreTable(kink_rule_, kink_legendre_);
  }

  // Bounded work: at most 40 rounds, and circles measured (kinks located, nodes laid out)
  // up to kBudget times the first layout's nodes; with the budget spent, kinks not yet located
  // are cut at their brackets' midpoints and the last complete layout gives Z+, a Gauss rule
  // over panels no coarser than the first.
  double Integrate() {
    ends_[0] = MeasureAt(0);
    ends_[1] = MeasureAt(std::numbers::pi);
    Layout();
    const double coarse = Total();
    budget_ = kBudget * circles_.size();
    for (int round = 0; round < 40 && !Spent() && (FindKinks() || Refine()); ++round) {
      if (!Layout()) break;
    }
    const double total = Total();
    return std::isfinite(total) ? total : coarse;
  }

 private:
  bool Spent() const { return work_ >= budget_; }

  // A direction at angle u and phi = 0: z = cos(u), or on the hemisphere the z whose HSH
  // argument 2 z - 1 is cos(u).
  void Direction(double u, double& x, double& z) const {
    if (hemisphere_) {
      z = 0.5 * (1 + std::cos(u));
      x = u >= std::numbers::pi ? 1 : std::sin(0.5 * u) * std::sqrt(1 + z);
    } else {
      z = std::cos(u);
      x = u <= 0 || u >= std::numbers::pi ? 0 : std::sin(u);
    }
  }
  double Jacobian(double u) const { return (hemisphere_ ? 0.5 : 1.0) * std::sin(u); }  // dz/du

  // Radial parts Y_{l,|m|}(u, phi = 0) of n angles into radial_, basis-major.
  void Radial(const double* u, size_t n) {
    xs_.resize(n);
    ys_.assign(n, 0.0);
    zs_.resize(n);
    for (size_t k = 0; k < n; ++k) Direction(u[k], xs_[k], zs_[k]);
    radial_.resize(static_cast<size_t>(BasisCount(degree_)) * n);
    simd::EvalBasis<double>(hemisphere_, degree_, n, xs_.data(), ys_.data(), zs_.data(),
                            radial_.data(), n);
  }

  // t_ from column k of radial_ (n columns), and bounds on the harmonics' size.
  void Load(size_t k, size_t n) {
    std::fill(t_.a.begin(), t_.a.end(), 0.0);
    std::fill(t_.b.begin(), t_.b.end(), 0.0);
    double magnitude = 0;
    for (int l = 0; l <= degree_; ++l) {
      for (int m = 0; m <= l; ++m) {
        const double r = radial_[static_cast<size_t>(BasisIndex(l, m)) * n + k];
        const double ca = coeffs_[BasisIndex(l, m)] * r;
        t_.a[m] += ca;
        magnitude += std::fabs(ca);
        if (m > 0) {
          const double cb = coeffs_[BasisIndex(l, -m)] * r;
          t_.b[m] += cb;
          magnitude += std::fabs(cb);
        }
      }
    }
    zero_ = kRounding * magnitude;
    amplitude_ = 0;
    fourth_ = 0;
    for (int m = 1; m <= degree_; ++m) {
      const double size = std::fabs(t_.a[m]) + std::fabs(t_.b[m]), m2 = double(m) * m;
      amplitude_ += size;
      fourth_ += m2 * m2 * size;
    }
  }

  void LoadAt(double u) {
    Radial(&u, 1);
    Load(0, 1);
  }

  Circle MeasureAt(double u) {
    LoadAt(u);
    return Measure(u);
  }

  // The circle of t_: its roots and F in closed form between them.
  Circle Measure(double u) {
    ++work_;
    Circle c;
    c.u = u;
    c.first = static_cast<uint32_t>(roots_.size());
    c.dip_first = static_cast<uint32_t>(dips_.size());
    c.varies = amplitude_ > 0;
    c.zero = zero_;
    const double a0 = t_.a[0];
    scale_ = std::max(scale_, std::fabs(a0) + amplitude_);
    if (!c.varies) {
      c.sign = (a0 > 0) - (a0 < 0);
      c.positive = a0 > 0 ? kTwoPi * a0 : 0;
      // f constant on the circle (f zonal about z): its value is the extremum to follow, for
      // a ring of the other sign between circles. Not at a pole or the rim: no island there.
      if (u > 0 && u < std::numbers::pi && a0 != 0) {
        dips_.push_back({0, a0});
        c.dip_count = 1;
      }
      return c;
    }
    // Values and slopes on the grid by halves, phi + pi flipping the odd harmonics; the
    // loops over j vectorize.
    const int half = grid_ / 2;
    double* even = values_.data();
    double* odd = values_.data() + half;
    double* even_slope = slopes_.data();
    double* odd_slope = slopes_.data() + half;
    std::fill(values_.begin(), values_.end(), 0.0);
    std::fill(slopes_.begin(), slopes_.end(), 0.0);
    for (int m = 1; m <= degree_; ++m) {
      const double* cm = &cos_[static_cast<size_t>(m) * half];
      const double* sm = &sin_[static_cast<size_t>(m) * half];
      const double am = t_.a[m], bm = t_.b[m], dam = -m * am, dbm = m * bm;
      double* v = m % 2 == 0 ? even : odd;
      double* d = m % 2 == 0 ? even_slope : odd_slope;
      for (int j = 0; j < half; ++j) {
        v[j] += am * cm[j] + bm * sm[j];
        d[j] += dbm * cm[j] + dam * sm[j];
      }
    }
    for (int j = 0; j < half; ++j) {
      const double e = even[j] + a0, o = odd[j], de = even_slope[j], dd = odd_slope[j];
      even[j] = e + o;
      odd[j] = e - o;
      even_slope[j] = de + dd;
      odd_slope[j] = de - dd;
    }
    const double h = kTwoPi / grid_;
    derivative_ = false;
    rising_.clear();
    integrals_.clear();
    for (int j = 0; j < grid_; ++j) {
      const int next = j + 1 == grid_ ? 0 : j + 1;
      Scan(h * j, h * (j + 1), values_[j], values_[next], slopes_[j], slopes_[next], 0);
    }
    const int left = Prune(c.first);
    c.count = static_cast<uint32_t>(roots_.size()) - c.first;
    c.dip_count = static_cast<uint32_t>(dips_.size()) - c.dip_first;
    if (c.count == 0) {
      c.sign = left != 0 ? left : values_[0] > 0 ? 1 : -1;
      c.positive = c.sign > 0 ? kTwoPi * a0 : 0;
      return c;
    }
    c.rising = rising_[0];
    c.noise = 1e-15 * (c.count + 1) * (kTwoPi * std::fabs(a0) + amplitude_);
    // Between roots by the antiderivative, which gains 2 pi a_0 per turn.
    for (uint32_t i = 0; i < c.count; ++i) {
      if (!rising_[i]) continue;
      const double end = i + 1 == c.count ? integrals_[0] + kTwoPi * a0 : integrals_[i + 1];
      c.positive += end - integrals_[i];
    }
    return c;
  }

  // The roots of t_ in [lo, hi] (values v, slopes d at the ends), appended in order. The cubic
  // Hermite interpolant stays within M4 h^4 / 384 of t_ (M4 = sum m^4 |c_m| bounds t_''''):
  // where it clears that, there is no root; where an extremum inside comes closer (a pair of
  // roots just born between grid points) it is found; where two might (the end slopes agree,
  // or a max and a min beside one root), the interval is split.
  void Scan(double lo, double hi, double v0, double v1, double d0, double d1, int depth) {
    const double h = hi - lo, h2 = h * h, tolerance = 2 * fourth_ * h2 * h2 / 384;
    const Hermite p{v0, v1, d0 * h, d1 * h};
    const double rise = v1 - v0;
    // p is its chord plus u (1 - u) times a linear term: it strays from the chord by <= bow.
    const double bow = 0.25 * std::max(std::fabs(p.g0 - rise), std::fabs(p.g1 - rise));
    const bool crossing = (v0 > 0) != (v1 > 0);
    const double s = v0 > 0 ? 1 : -1;
    // An extremum pointing at zero; one on a grid point (as at phi = 0 for f even in phi)
    // counts for both intervals there.
    const bool toward = !crossing && s * d0 <= 0 && s * d1 >= 0 && (d0 != 0 || d1 != 0);
    const double clear = crossing ? 0 : std::min(s * v0, s * v1) - bow;
    if (!crossing && clear > tolerance) {
      if (toward) {
        // Exact enough, and cheap, far from zero.
        const bool near = clear < 0.05 * (std::fabs(t_.a[0]) + amplitude_);
        dips_.push_back({lo + 0.5 * h, near ? ExtremumValue(p) : s * clear});
      }
      return;
    }
    double extrema[2];
    const int inside = depth < 4 ? p.Extrema(extrema) : 0;
    const auto at = [&](int i) { return s * p(extrema[i]); };
    if (crossing) {
      if (!(inside == 2 && -at(0) > -tolerance && -at(1) < tolerance)) {
        // On a grid point to rounding (sin(m phi) at phi = 0, and wherever m phi is a multiple
        // of pi there): no search.
        if (std::fabs(v0) <= zero_ || std::fabs(v1) <= zero_) {
          const double x = std::fabs(v0) <= std::fabs(v1) ? lo : hi;
          double slope, curvature, integral;
          t_.Evaluate(x, slope, curvature, integral);
          AddRoot({x, integral}, v0 <= 0);
        } else {
          AddRoot(RefineRoot(t_, lo, hi, v0, lo + h * p.Root(), zero_), v0 <= 0);
        }
        return;
      }
    } else if (!toward) {
      if (!(inside == 2 && std::min(at(0), at(1)) <= tolerance)) return;
    } else {
      const double extremum = ExtremumValue(p);
      dips_.push_back({lo + 0.5 * h, extremum});
      if (s * extremum > tolerance) return;
      if (!derivative_) t_.Derivative(dt_);
      derivative_ = true;
      const double psi = CriticalPoint(dt_, lo, hi, d0, d1), e = t_(psi);
      dips_.back() = {psi, e};
      if (!(s * e < -zero_)) return;  // not through zero, or by rounding only
      const double left = psi - lo, right = hi - psi;
      const Hermite pl{v0, e, d0 * left, 0}, pr{e, v1, 0, d1 * right};
      AddRoot(RefineRoot(t_, lo, psi, v0, lo + left * pl.Root(), zero_), s < 0);
      AddRoot(RefineRoot(t_, psi, hi, e, psi + right * pr.Root(), zero_), s > 0);
      return;
    }
    // Split in four.
    double v = v0, d = d0;
    for (int k = 1; k <= 4; ++k) {
      const double x = lo + 0.25 * h * k;
      double slope = d1, curvature, integral;
      const double value = k == 4 ? v1 : t_.Evaluate(x, slope, curvature, integral);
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
  int Prune(uint32_t first) {
    for (;;) {
      const size_t n = roots_.size() - first;
      if (n < 2) return 0;
      size_t weakest = n;
      double least = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < n; ++i) {
        const bool last = i + 1 == n;
        const double width =
            (last ? roots_[first] + kTwoPi : roots_[first + i + 1]) - roots_[first + i];
        const double mass = std::fabs(
            (last ? integrals_[0] + kTwoPi * t_.a[0] : integrals_[i + 1]) - integrals_[i]);
        if (!(mass <= zero_ * width)) continue;
        const double level = width > 0 ? mass / width : 0;
        if (level < least) least = level, weakest = i;
      }
      if (weakest == n) return 0;
      if (n == 2) {
        const int sign = rising_[1 - weakest] ? 1 : -1;
        roots_.resize(first);
        integrals_.clear();
        rising_.clear();
        return sign;
      }
      // Roots weakest and weakest + 1 (cyclically) go.
      const auto drop = [&](size_t i) {
        roots_.erase(roots_.begin() + static_cast<std::ptrdiff_t>(first + i));
        integrals_.erase(integrals_.begin() + static_cast<std::ptrdiff_t>(i));
        rising_.erase(rising_.begin() + static_cast<std::ptrdiff_t>(i));
      };
      if (weakest + 1 < n) {
        drop(weakest + 1);
        drop(weakest);
      } else {
        drop(weakest);
        drop(0);
      }
    }
  }

  // The value at the one extremum of p inside (its end slopes differ in sign).
  static double ExtremumValue(const Hermite& p) {
    double u[2];
    const int n = p.Extrema(u);
    double best = n > 0 ? p(u[0]) : p(0.5);
    if (n == 2 && std::fabs(p(u[1])) < std::fabs(best)) best = p(u[1]);
    return best;
  }

  void AddRoot(const Root& root, bool rising) {
    roots_.push_back(root.x);
    integrals_.push_back(root.integral);
    rising_.push_back(rising);
  }

  // Whether two circles' positive sets are one deformed into the other: as many roots, and
  // the cyclic matching that moves the roots least (among shifts next to the one pairing a's
  // first root with its nearest) keeps rising roots rising, rather than swapping all arcs.
  bool Same(const Circle& a, const Circle& b) const {
    if (a.count != b.count) return false;
    if (a.count == 0) return a.sign == b.sign;
    const uint32_t n = a.count;
    const double* ra = &roots_[a.first];
    const double* rb = &roots_[b.first];
    const auto distance = [](double x, double y) {
      const double d = std::fabs(x - y);
      return std::min(d, kTwoPi - d);
    };
    uint32_t nearest = 0;
    for (uint32_t i = 1; i < n; ++i) {
      if (distance(rb[i], ra[0]) < distance(rb[nearest], ra[0])) nearest = i;
    }
    double same = std::numeric_limits<double>::infinity(), swapped = same;
    for (uint32_t shift : {nearest + n - 1, nearest, nearest + 1}) {
      double moved = 0;
      for (uint32_t i = 0; i < n; ++i) moved += distance(ra[i], rb[(i + shift) % n]);
      const bool rising = (shift % n % 2 == 1) != b.rising;
      double& best = rising == a.rising ? same : swapped;
      best = std::min(best, moved);
    }
    return same <= swapped;
  }

  // f at the critical point of f(u, .) nearest psi (updated), NaN if none is bracketed close
  // by. A fold of the zero set moves its extremum smoothly while the value crosses zero.
  double CriticalValue(double u, double& psi) {
    ++work_;
    LoadAt(u);
    if (!(amplitude_ > 0)) return t_.a[0];
    t_.Derivative(dt_);
    // Reaching 1/8, 1/2 and 2 grid steps either side.
    for (int widen = 0; widen < 3; ++widen) {
      const double reach = kTwoPi / (8 * grid_) * std::pow(4.0, widen);
      const double lo = psi - reach, hi = psi + reach, d0 = dt_(lo), d1 = dt_(hi);
      if ((d0 > 0) == (d1 > 0)) continue;
      psi = CriticalPoint(dt_, lo, hi, d0, d1);
      return t_(psi);
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  // The critical point of circle c (t_ reloaded) to follow to a kink next to c: in its arc of
  // least mass when the neighbour has fewer roots (the pair just born), in its first arc when
  // the arcs swap sign, at the extremum nearest zero when it has no roots.
  double Seed(const Circle& c, bool fewer) {
    LoadAt(c.u);
    const Circle again = Measure(c.u);
    if (!again.varies) return 0;
    t_.Derivative(dt_);
    const double reach = kTwoPi / grid_;
    if (again.count == 0) {
      int best = 0;
      for (int j = 1; j < grid_; ++j) {
        if (again.sign * values_[j] < again.sign * values_[best]) best = j;
      }
      const double psi = reach * best, d0 = dt_(psi - reach), d1 = dt_(psi + reach);
      return (d0 > 0) != (d1 > 0) ? CriticalPoint(dt_, psi - reach, psi + reach, d0, d1) : psi;
    }
    const uint32_t n = again.count;
    uint32_t arc = 0;
    double least = std::numeric_limits<double>::infinity();
    for (uint32_t i = 0; fewer && i < n; ++i) {
      const double end = i + 1 == n ? integrals_[0] + kTwoPi * t_.a[0] : integrals_[i + 1];
      if (std::fabs(end - integrals_[i]) < least) least = std::fabs(end - integrals_[i]), arc = i;
    }
    const double lo = roots_[again.first + arc];
    const double hi = arc + 1 == n ? roots_[again.first] + kTwoPi : roots_[again.first + arc + 1];
    return CriticalPoint(dt_, lo, hi, dt_(lo), dt_(hi));
  }

  // The kink between circles a and b (a.u < b.u) whose positive sets differ: where the
  // followed extremum value crosses zero, or, when that is not bracketed, bisection on the
  // signature down to a bracket where it is.
  double Locate(Circle a, Circle b) {
    for (int depth = 0;; ++depth) {
      const bool from_a = a.count != b.count ? a.count > b.count : a.varies || !b.varies;
      double psi = Seed(from_a ? a : b, a.count != b.count), psi_other = psi;
      const double e = amplitude_ > 0 ? t_(psi) : t_.a[0];
      const double e_other = CriticalValue((from_a ? b : a).u, psi_other);
      if (e * e_other < 0) {
        return from_a ? Illinois(a.u, b.u, e, e_other, psi, psi_other)
                      : Illinois(a.u, b.u, e_other, e, psi_other, psi);
      }
      const double mid = 0.5 * (a.u + b.u);
      if (depth == 30 || Spent() || !(mid > a.u && mid < b.u)) return mid;
      const Circle m = MeasureAt(mid);
      if (m.count == 0 && m.sign == 0) return mid;
      (Same(a, m) ? a : b) = m;
    }
  }

  // The zero in (lo, hi) of the extremum value followed from psi_lo and psi_hi, by the
  // Illinois variant of regula falsi.
  double Illinois(double lo, double hi, double e_lo, double e_hi, double psi_lo, double psi_hi) {
    int side = 0;
    for (int i = 0; i < 100 && hi - lo > 1e-14 && !Spent(); ++i) {
      double u = (lo * e_hi - hi * e_lo) / (e_hi - e_lo);
      if (!(u > lo && u < hi)) u = 0.5 * (lo + hi);
      double psi = u - lo < hi - u ? psi_lo : psi_hi;
      double e = CriticalValue(u, psi);
      if (e == 0) return u;
      if (e != e) {  // lost the extremum there: bisect instead
        u = 0.5 * (lo + hi);
        psi = psi_lo;
        e = CriticalValue(u, psi);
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

  // One walk over neighbouring circles (the poles or rim included) with one new at least and
  // no kink between; returns whether it found kinks.
  bool FindKinks() {
    std::vector<const Circle*> walk;
    const auto visit = [&](const Circle& c) {
      if (c.count != 0 || c.sign != 0) walk.push_back(&c);  // f = 0 on it: skip it
    };
    visit(ends_[0]);
    for (const Stretch& s : stretches_) {
      for (uint32_t k = s.first; k < s.first + s.count; ++k) visit(circles_[k]);
    }
    visit(ends_[1]);
    std::vector<double> added;
    for (size_t k = 1; k < walk.size() && !Spent(); ++k) {
      const Circle &a = *walk[k - 1], &b = *walk[k];
      if ((!Fresh(a) && !Fresh(b)) || Separated(a.u, b.u)) continue;
      if (!Same(a, b)) {
        added.push_back(Locate(a, b));
      } else {
        Unpaired(a, b, added);
        Unpaired(b, a, added);
      }
    }
    // Islands: a dip close enough to zero (for f's curvature, at most (L+1)^2 |f|, and the
    // gap to the neighbours) may cross it between circles and come back.
    const double curvature = double(degree_ + 1) * (degree_ + 1) * scale_;
    for (size_t k = 1; k + 1 < walk.size() && !Spent(); ++k) {
      const Circle& c = *walk[k];
      if (!Fresh(c)) continue;
      const double gap = std::max(c.u - walk[k - 1]->u, walk[k + 1]->u - c.u);
      if (Separated(walk[k - 1]->u, walk[k + 1]->u)) continue;  // circles crowd kinks anyway
      for (uint32_t d = c.dip_first; d < c.dip_first + c.dip_count; ++d) {
        const Dip dip = dips_[d];
        // Touching zero to rounding: no island to find (as in Unpaired).
        if (std::fabs(dip.value) > curvature * gap * gap || std::fabs(dip.value) <= c.zero)
          continue;
        Island(walk[k - 1]->u, c.u, walk[k + 1]->u, dip, added);
      }
    }
    fresh_from_ = circles_.size();
    fresh_ends_ = false;
    // Kinks found twice (from either side, or again by a later round) are one: where the
    // followed extremum value crosses zero slowly (a shallow band, a pair born at a near-double
    // root) rounding places it only to ~1e-16 |f| over that slope, and each copy would be a
    // kink to grade the rules towards, each round. Two real kinks within 1e-9 bound a sliver
    // whose part in Z+ is far below the rules' error.
    const size_t known = kinks_.size();
    kinks_.insert(kinks_.end(), added.begin(), added.end());
    std::sort(kinks_.begin(), kinks_.end());
    const auto twin = [](double a, double b) { return b - a < 1e-9; };
    kinks_.erase(std::unique(kinks_.begin(), kinks_.end(), twin), kinks_.end());
    return kinks_.size() > known;
  }

  bool Fresh(const Circle& c) const {
    if (&c == &ends_[0] || &c == &ends_[1]) return fresh_ends_;
    return static_cast<size_t>(&c - circles_.data()) >= fresh_from_;
  }

  bool Separated(double lo, double hi) const {
    const auto it = std::upper_bound(kinks_.begin(), kinks_.end(), lo);
    return it != kinks_.end() && *it < hi;
  }

  // Alike circles a and b, where a has a dip that b lacks: follows it to b, and if its value
  // changed sign, adds that kink and the one that must undo it (looked for on either side).
  void Unpaired(const Circle& a, const Circle& b, std::vector<double>& added) {
    const double reach = 2 * kTwoPi / grid_ + 2 * std::fabs(b.u - a.u);
    for (uint32_t i = a.dip_first; i < a.dip_first + a.dip_count; ++i) {
      const Dip dip = dips_[i];  // a copy: measuring appends to dips_
      // f touching zero to rounding: its change of sign, if any, is b's roots (or rounding).
      if (std::fabs(dip.value) <= a.zero) continue;
      bool paired = false;
      for (uint32_t j = b.dip_first; j < b.dip_first + b.dip_count && !paired; ++j) {
        const double d = std::fabs(dips_[j].psi - dip.psi);
        paired = (dips_[j].value > 0) == (dip.value > 0) && std::min(d, kTwoPi - d) < reach;
      }
      if (paired) continue;
      double psi_a = dip.psi;
      const double ea = CriticalValue(a.u, psi_a), zero_a = zero_;
      double psi_b = psi_a;
      const double eb = CriticalValue(b.u, psi_b);
      // A change of sign by more than rounding on either side.
      if (!(ea * eb < 0) || std::fabs(ea) <= zero_a || std::fabs(eb) <= zero_) continue;
      const bool up = a.u < b.u;
      const double kink =
          up ? Illinois(a.u, b.u, ea, eb, psi_a, psi_b) : Illinois(b.u, a.u, eb, ea, psi_b, psi_a);
      added.push_back(kink);
      const Circle& lo = up ? a : b;
      const Circle& hi = up ? b : a;
      const double eta = 1e-6 * (hi.u - lo.u);
      const Circle below = MeasureAt(kink - eta);
      if (!Same(lo, below)) added.push_back(Locate(lo, below));
      const Circle above = MeasureAt(kink + eta);
      if (!Same(above, hi)) added.push_back(Locate(above, hi));
    }
  }

  // Follows the dip's extremum value over [u0, u2] by parabolic steps towards its extremum in
  // u; adds the two kinks of the island if the value crosses zero.
  void Island(double u0, double u1, double u2, const Dip& dip, std::vector<double>& added) {
    const double s = dip.value > 0 ? 1 : -1;
    double u[3] = {u0, u1, u2}, e[3], psi[3];
    for (int i : {1, 0, 2}) {
      psi[i] = i == 1 ? dip.psi : psi[1];
      e[i] = CriticalValue(u[i], psi[i]);
      // Lost, a crossing at a circle (the others see that), or zero to rounding.
      if (!(s * e[i] > zero_)) return;
    }
    for (int iteration = 0; iteration < 12; ++iteration) {
      const double slope0 = (e[1] - e[0]) / (u[1] - u[0]), slope2 = (e[2] - e[1]) / (u[2] - u[1]);
      const double curvature = (slope2 - slope0) / (u[2] - u[0]);
      if (!(s * curvature > 0)) return;  // no extremum towards zero
      const double v = 0.5 * (u[0] + u[1]) - 0.5 * slope0 / curvature;
      if (!(v > u[0] && v < u[2]) || std::fabs(v - u[1]) < 1e-13) return;
      const double predicted = e[1] + (v - u[1]) * (slope0 + curvature * (v - u[0]));
      double p = psi[1];
      const double ev = CriticalValue(v, p);
      if (ev != ev) return;
      if (s * ev < -zero_) {
        added.push_back(Illinois(u[0], v, e[0], ev, psi[0], p));
        added.push_back(Illinois(v, u[2], ev, e[2], p, psi[2]));
        return;
      }
      if (std::fabs(ev - predicted) < 0.1 * std::fabs(ev)) return;  // an extremum clear of 0
      // Keep three points around the lowest.
      const int replace = (v < u[1]) == (s * ev < s * e[1]) ? 2 : 0;
      if (s * ev < s * e[1]) {
        u[replace] = u[1], e[replace] = e[1], psi[replace] = psi[1];
        u[1] = v, e[1] = ev, psi[1] = p;
      } else {
        const int side = v < u[1] ? 0 : 2;
        u[side] = v, e[side] = ev, psi[side] = p;
      }
    }
  }

  // (2k + 1) P_k at the rule's nodes, k-major: against node values times weights these give
  // the Legendre coefficients of the integrand over the piece.
  static void LegendreTable(const detail::GaussLegendreRule& rule, std::vector<double>& out) {
    const size_t n = rule.nodes.size();
    out.assign(n * n, 0.0);
    for (size_t q = 0; q < n; ++q) {
      double p0 = 0, p1 = 1;
      for (size_t k = 0; k < n; ++k) {
        out[n * k + q] = (2 * k + 1) * p1;
        const double p2 = ((2 * k + 1) * rule.nodes[q] * p1 - k * p0) / (k + 1);
        p0 = p1;
        p1 = p2;
      }
    }
  }

  double Total() const {
    double total = 0;
    for (const Stretch& s : stretches_) {
      for (uint32_t k = s.first; k < s.first + s.count; ++k) {
        total += circles_[k].weight * circles_[k].positive;
      }
    }
    return total;
  }

  // Halves stretches whose rule looks unconverged: its error estimated from the last four
  // Legendre coefficients c of each piece as max |c_{n-2,n-1}| times the square of their decay
  // (c_{n-1} / c_{n-3} or c_{n-2} / c_{n-4}), against 1e-12 of Z+ and above rounding. F is
  // analytic between kinks, but a root sweeping past a near-degenerate point of f (f and f_phi
  // both small) puts a singularity of F close to the real line. A stretch more than 4 times as
  // wide as a neighbour (across a cut that is no kink) is halved too: it sees whatever made
  // that one small, just beyond its end.
  bool Refine() {
    const double tolerance = 1e-12 * std::fabs(Total());
    bool split = false;
    for (size_t i = 0; i < stretches_.size(); ++i) {
      const Stretch& s = stretches_[i];
      const double width = s.hi - s.lo;
      if (!(width > 1e-9)) continue;
      const bool kinked = s.kink_lo || s.kink_hi;
      const uint32_t n = static_cast<uint32_t>((kinked ? kink_rule_ : rule_).nodes.size());
      const std::vector<double>& legendre = kinked ? kink_legendre_ : legendre_;
      double worst = 0, noise = 0;
      for (uint32_t piece = s.first; piece + n <= s.first + s.count; piece += n) {
        double c[4];
        for (uint32_t k = 0; k < 4; ++k) {
          c[k] = 0;
          for (uint32_t q = 0; q < n; ++q) {
            const Circle& node = circles_[piece + q];
            c[k] += legendre[n * (n - 4 + k) + q] * node.weight * node.positive;
          }
        }
        for (uint32_t q = 0; q < n; ++q) {
          noise += 2 * n * std::fabs(circles_[piece + q].weight) * circles_[piece + q].noise;
        }
        const double high = std::max(std::fabs(c[2]), std::fabs(c[3]));
        const double decay = std::min(
            1.0, std::max(std::fabs(c[3]) / std::fabs(c[1]), std::fabs(c[2]) / std::fabs(c[0])));
        worst = std::max(worst, high * decay * decay);
      }
      const bool wide =
          (i > 0 && !s.kink_lo && width > 4 * (s.lo - stretches_[i - 1].lo)) ||
          (i + 1 < stretches_.size() && !s.kink_hi && width > 4 * (stretches_[i + 1].hi - s.hi));
      if ((worst > tolerance && worst > 4 * noise) || wide) {
        splits_.push_back(0.5 * (s.lo + s.hi));
        split = true;
      }
    }
    std::sort(splits_.begin(), splits_.end());
    return split;
  }

  // Stretches from the panel bounds (a bound giving way to a kink within a quarter panel), the
  // kinks and the halvings; next to a kink with another close by (delta away, as at a small
  // island), cuts graded away from it (delta, 3 delta, 9 delta, ...), since the rule there also
  // sees that one just beyond its end. Circles of unchanged stretches are kept.
  // Returns false, changing nothing, where the new nodes would overrun the budget (twice over:
  // the first layout always goes).
  bool Layout() {
    const double width = std::numbers::pi / panels_;
    std::vector<std::pair<double, bool>> cuts;  // (u, is a kink)
    size_t next_kink = 0;
    for (int p = 0; p <= panels_; ++p) {
      const double bound = p == panels_ ? std::numbers::pi : width * p;
      while (next_kink < kinks_.size() && kinks_[next_kink] < bound) {
        cuts.push_back({kinks_[next_kink++], true});
      }
      const bool near_before =
          !cuts.empty() && cuts.back().second && bound - cuts.back().first < 0.25 * width;
      const bool near_after = next_kink < kinks_.size() && kinks_[next_kink] - bound < 0.25 * width;
      if (p == 0 || p == panels_ || !(near_before || near_after)) cuts.push_back({bound, false});
    }
    for (double split : splits_) cuts.push_back({split, false});
    std::sort(cuts.begin(), cuts.end());
    std::vector<std::pair<double, bool>> graded;
    for (size_t i = 0; i < cuts.size(); ++i) {
      const double here = cuts[i].first;
      const bool inner = cuts[i].second && i > 0 && i + 1 < cuts.size();
      if (inner && cuts[i + 1].second) {
        const double delta = cuts[i + 1].first - here, room = here - cuts[i - 1].first;
        for (int k = 0; k < kGrading && delta * std::pow(3.0, k) < room; ++k) {
          graded.push_back({here - delta * std::pow(3.0, k), false});
        }
      }
      graded.push_back(cuts[i]);
      if (inner && cuts[i - 1].second) {
        const double delta = here - cuts[i - 1].first, room = cuts[i + 1].first - here;
        for (int k = 0; k < kGrading && delta * std::pow(3.0, k) < room; ++k) {
          graded.push_back({here + delta * std::pow(3.0, k), false});
        }
      }
    }
    std::sort(graded.begin(), graded.end());
    // A cut that is no kink gives way to any cut within 1e-9.
    cuts.clear();
    for (size_t i = 0; i < graded.size(); ++i) {
      const bool close_before = !cuts.empty() && graded[i].first - cuts.back().first < 1e-9;
      const bool close_after =
          i + 1 < graded.size() && graded[i + 1].first - graded[i].first < 1e-9;
      if (!graded[i].second && (close_before || (close_after && graded[i + 1].second))) continue;
      if (graded[i].second && close_before && !cuts.back().second) cuts.pop_back();
      cuts.push_back(graded[i]);
    }
    std::vector<Stretch> layout;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      const Stretch s{cuts[i].first, cuts[i + 1].first, cuts[i].second, cuts[i + 1].second};
      if (s.hi > s.lo) layout.push_back(s);
    }
    // New circles go to the end of circles_, in layout order, each stretch's sorted by u.
    size_t old = 0;
    std::vector<std::pair<double, double>> fresh;  // (u, weight) of new nodes
    uint32_t next = static_cast<uint32_t>(circles_.size());
    for (Stretch& s : layout) {
      while (old < stretches_.size() && stretches_[old].lo < s.lo) ++old;
      if (old < stretches_.size() && stretches_[old] == s) {
        s.first = stretches_[old].first;
        s.count = stretches_[old].count;
        continue;
      }
      const size_t before = fresh.size();
      Nodes(s, fresh);
      std::sort(fresh.begin() + static_cast<std::ptrdiff_t>(before), fresh.end());
      s.first = next;
      s.count = static_cast<uint32_t>(fresh.size() - before);
      next += s.count;
    }
    // Radial parts a block at a time, a block's table a few hundred KiB at most.
    if (budget_ > 0 && work_ + fresh.size() > 2 * budget_) return false;
    std::vector<double> us(fresh.size());
    for (size_t k = 0; k < fresh.size(); ++k) us[k] = fresh[k].first;
    const size_t block = std::clamp<size_t>(32768 / BasisCount(degree_), 8, 256);
    for (size_t start = 0; start < us.size(); start += block) {
      const size_t n = std::min(block, us.size() - start);
      Radial(&us[start], n);
      for (size_t k = start; k < start + n; ++k) {
        Load(k - start, n);
        Circle c = Measure(us[k]);
        c.weight = fresh[k].second * Jacobian(us[k]);
        circles_.push_back(c);
      }
    }
    stretches_ = std::move(layout);
    return true;
  }

  // Gauss nodes (u, weight) of a stretch, mapped towards its kinked ends.
  void Nodes(const Stretch& s, std::vector<std::pair<double, double>>& out) const {
    const auto piece = [&](double lo, double hi, int toward) {  // -1: lo, +1: hi, 0: neither
      const double width = hi - lo;
      const detail::GaussLegendreRule& rule = toward == 0 ? rule_ : kink_rule_;
      for (size_t q = 0; q < rule.nodes.size(); ++q) {
        const double t = 0.5 * (rule.nodes[q] + 1), w = 0.5 * rule.weights[q];
        if (toward == 0) out.push_back({lo + width * t, width * w});
        if (toward < 0) out.push_back({lo + width * t * t, 2 * width * t * w});
        if (toward > 0) out.push_back({hi - width * t * t, 2 * width * t * w});
      }
    };
    if (s.kink_lo && s.kink_hi) {
      const double mid = 0.5 * (s.lo + s.hi);
      piece(s.lo, mid, -1);
      piece(mid, s.hi, 1);
    } else {
      piece(s.lo, s.hi, s.kink_lo ? -1 : s.kink_hi ? 1 : 0);
    }
  }

  bool hemisphere_;
  int degree_;
  std::span<const double> coeffs_;
  int grid_, panels_;  // points on a circle, panels in theta
  detail::GaussLegendreRule rule_, kink_rule_;
  std::vector<double> legendre_, kink_legendre_;
  // Scratch for one circle: its trigonometric polynomial and derivative (derivative_: dt_ is
  // current), grid values, roots' antiderivatives and directions, radial parts.
  Trig t_, dt_;
  bool derivative_ = false;
  double amplitude_ = 0, fourth_ = 0;  // sum |c_m| and sum m^4 |c_m| over m >= 1
  double zero_ = 0;  // the rounding in f on the circle: kRounding times the sum of |terms|
  std::vector<double> cos_, sin_, values_, slopes_, integrals_, radial_, xs_, ys_, zs_;
  std::vector<bool> rising_;
  // Every circle measured: roots and dips pooled, the poles (or pole and rim), the nodes.
  std::vector<double> roots_;
  std::vector<Dip> dips_;
  double scale_ = 0;  // the largest |a_0| + sum |c_m| met, a bound on |f|
  Circle ends_[2];
  std::vector<Circle> circles_;
  size_t fresh_from_ = 0;  // circles_ from here, and ends_ if fresh_ends_, are new to FindKinks
  bool fresh_ends_ = true;
  std::vector<Stretch> stretches_;
  std::vector<double> kinks_, splits_;
  size_t work_ = 0, budget_ = 0;  // circles measured or critical values found; the cap on them
};

}  // namespace

double IntegratePositivePart(Domain domain, int degree, std::span<const double> coeffs) {
  constexpr const char* kWhere = "IntegratePositivePart";
  detail::CheckDegree(kWhere, degree, kMaxDegree<double>, "double");
  detail::CheckCoefficients(kWhere, degree, coeffs);
  // Z+ scales with f: work at max |c| = 1, so that thresholds neither overflow nor underflow.
  double largest = 0;
  for (double c : coeffs) largest = std::max(largest, std::fabs(c));
  if (largest == 0) return 0;
  std::vector<double> scaled(coeffs.begin(), coeffs.end());
  for (double& c : scaled) c /= largest;
  return PositivePart(domain, degree, scaled).Integrate() * largest;
}

namespace {

void CheckArguments(const SequenceSet* set, SampleMode mode, Proposal proposal,
                    double expected_samples, std::span<const double> coeffs) {
  constexpr const char* kWhere = "Density";
  if (set == nullptr) detail::Fail(ErrorCode::kInvalidArgument, kWhere, "no sequence set");
  if (mode != SampleMode::kMixture && mode != SampleMode::kExact && mode != SampleMode::kPaper) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown sample mode");
  }
  if (static_cast<int>(proposal) > static_cast<int>(Proposal::kAuto)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown proposal");
  }
  if (!(expected_samples >= 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "expected sample count " + detail::Format(expected_samples) + " is below 1");
  }
  const int degree = set->degree();
  if (coeffs.size() != static_cast<size_t>(BasisCount(degree))) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 std::to_string(coeffs.size()) + " coefficients given, the set's degree " +
                     std::to_string(degree) + " needs " + std::to_string(BasisCount(degree)));
  }
  detail::CheckCoefficients(kWhere, degree, coeffs);
}

// A coefficient's lobe Y_i^{sign c_i}, if it has one (not for 0, nor for a negative c_0: Y_0
// is never negative), as a slot 2 i + sign.
int LobeSlot(std::span<const double> coeffs, size_t i) {
  const double c = coeffs[i];
  if (c == 0 || (i == 0 && c < 0)) return -1;
  return static_cast<int>(2 * i + (c > 0 ? 0 : 1));
}

// The weight |c_i| M_i of every coefficient's lobe, from the set or (for lobes it lacks) the
// moments; 0 for coefficients without a lobe.
std::vector<double> LobeWeights(const SequenceSet& set, std::span<const double> coeffs) {
  std::vector<double> weight(coeffs.size(), 0.0);
  for (size_t i = 0; i < coeffs.size(); ++i) {
    const int slot = LobeSlot(coeffs, i);
    if (slot < 0) continue;
    const int stored = set.FindSlot(static_cast<size_t>(slot));
    const int l = BasisDegree(static_cast<int>(i));
    const Sign sign = slot % 2 == 0 ? Sign::kPositive : Sign::kNegative;
    const double mass =
        stored >= 0 ? set.StoredMass(static_cast<size_t>(stored))
                    : GetLobeMoments(set.domain(), l, static_cast<int>(i) - l * (l + 1)).Mass(sign);
    weight[i] = std::fabs(coeffs[i]) * mass;
  }
  return weight;
}

}  // namespace

Density::Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
                 SampleMode mode, double prune, Proposal proposal, double expected_samples)
    : set_(std::move(set)), mode_(mode) {
  constexpr const char* kWhere = "Density";
  CheckArguments(set_.get(), mode, proposal, expected_samples, coeffs);
  Normalize(coeffs, prune);
  std::string missing;
  double lobe_mass = 0;
  std::vector<Lobe> lobes = ListLobes(coeffs, proposal == Proposal::kKernels, missing, lobe_mass);
  // With c_0 >= 0, f integrates to c_0 sqrt(area) >= 0 and is not identically 0, so it is
  // positive somewhere; only c_0 < 0 needs the integral to tell. Otherwise Z+ waits for its
  // first use (a pdf): exact mode's draws need only f+ / g, and Z+ can cost milliseconds.
  if (coeffs_[0] <= 0) {
    positive_mass_ = IntegratePositivePart(set_->domain(), degree(), coeffs_);
    if (!(positive_mass_ > 0)) {
      detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                   "the density is nowhere positive (the integral of max(f, 0) is 0)");
    }
  }
  // Until Z+ is known, int f = c_0 sqrt(area) <= Z+ stands in for it (the kernels refine it).
  positive_estimate_ =
      positive_mass_ > 0 ? positive_mass_ : coeffs_[0] * std::sqrt(DomainArea(set_->domain()));
  const detail::ProposalQuery query{
      proposal,         mode_,     set_.get(),          missing.empty(),
      expected_samples, lobe_mass, positive_mass_ >= 0, coeffs_};
  if (detail::ChooseKernels(query, positive_estimate_)) {
    BuildKernels();
    return;
  }
  if (!missing.empty()) detail::Fail(ErrorCode::kInvalidArgument, kWhere, missing);
  BuildLobes(std::move(lobes), lobe_mass);
}

void Density::Normalize(std::span<const double> coeffs, double prune) {
  constexpr const char* kWhere = "Density";
  // Sampling is invariant to the scale of f, so the coefficients are kept scaled to
  // max |c| = 1: float paths neither overflow for 1e300 nor underflow for 1e-300.
  double largest = 0;
  for (double c : coeffs) largest = std::max(largest, std::fabs(c));
  if (largest == 0) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "all coefficients are zero: the density is nowhere positive");
  }
  coeffs_.resize(coeffs.size());
  for (size_t i = 0; i < coeffs.size(); ++i) coeffs_[i] = coeffs[i] / largest;
  scale_ = largest;
  if (!(prune >= 0 && prune < 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "prune threshold " + detail::Format(prune) + " is outside [0, 1)");
  }
  if (prune == 0) return;
  // The coefficients of the lobes below prune W set to zero: from here on f is the pruned
  // density.
  const std::vector<double> weight = LobeWeights(*set_, coeffs_);
  double total = 0, dropped = 0;
  for (double w : weight) total += w;
  for (size_t i = 0; i < coeffs_.size(); ++i) {
    if (weight[i] > 0 && weight[i] < prune * total) {
      dropped += weight[i];
      ++pruned_lobes_;
      coeffs_[i] = 0;
    }
  }
  pruned_fraction_ = total > 0 ? dropped / total : 0;
}

// Not listed when kernels are forced; a lobe the set lacks matters only to the lobe proposal.
std::vector<Density::Lobe> Density::ListLobes(std::span<const double> given, bool kernels_only,
                                              std::string& missing, double& lobe_mass) const {
  std::vector<Lobe> lobes;
  bool any_lobe = false;  // max(0, c_i Y_i) > 0 somewhere
  lobes.reserve(coeffs_.size());
  for (int i = 0; i < static_cast<int>(coeffs_.size()); ++i) {
    const int slot = LobeSlot(coeffs_, static_cast<size_t>(i));
    if (slot < 0) continue;
    any_lobe = true;
    if (kernels_only) continue;
    const double c = coeffs_[i];
    const int stored = set_->FindSlot(static_cast<size_t>(slot));
    if (stored < 0) {
      if (missing.empty()) {
        const LobeId id{i, c > 0 ? Sign::kPositive : Sign::kNegative};
        missing = "coefficient " + std::to_string(i) + " (" + detail::Format(given[i]) +
                  ") needs lobe " + LobeName(id) + ", which the set did not bake";
      }
      continue;
    }
    const auto k = static_cast<size_t>(stored);
    const int l = BasisDegree(i);
    lobes.push_back({static_cast<uint32_t>(stored), std::fabs(c) * set_->StoredMass(k),
                     c > 0 ? 1.0 : -1.0, l, i - l * (l + 1), set_->StoredBound(k)});
    lobe_mass += lobes.back().weight;
  }
  if (!any_lobe) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "the density is nowhere positive: no coefficient has a positive lobe");
  }
  return lobes;
}

void Density::BuildLobes(std::vector<Lobe> lobes, double lobe_mass) {
  // W and the largest g, in the caller's scale, must be finite for ProposalMass, Evaluate and
  // EvaluateProposal to be (the samples and pdfs are scale-free and would be anyway).
  double peak = 0;
  for (const Lobe& lobe : lobes)
    peak += std::fabs(coeffs_[BasisIndex(lobe.l, lobe.m)]) * lobe.bound;
  if (!std::isfinite(lobe_mass * scale_) || !std::isfinite(peak * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "coefficients up to " + detail::Format(scale_) +
                     " in magnitude make f overflow double (its bound is " + detail::Format(peak) +
                     " times that)");
  }
  proposal_density_ = detail::MakeLobeProposal(domain(), degree(), coeffs_, std::move(lobes));
}

void Density::BuildKernels() {
  auto kernels = std::make_shared<const detail::KernelProposal>(
      detail::GetKernelTable(degree()), coeffs_, static_cast<uint32_t>(set_->FindKernel()));
  if (!std::isfinite(kernels->mass() * scale_) || !std::isfinite(kernels->Peak() * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "coefficients up to " + detail::Format(scale_) +
                     " in magnitude make the kernel proposal overflow double");
  }
  proposal_ = Proposal::kKernels;
  proposal_density_ = std::move(kernels);
}

double Density::NormalizedProposalMass() const { return proposal_density_->mass(); }

double Density::EstimatedAcceptance() const {
  return std::min(1.0, positive_estimate_ / NormalizedProposalMass());
}

std::span<const Density::Lobe> Density::lobes() const { return proposal_density_->lobes(); }

double Density::NormalizedPositiveMass() const {
  std::call_once(*positive_once_, [this] {
    if (positive_mass_ < 0)
      positive_mass_ = IntegratePositivePart(set_->domain(), degree(), coeffs_);
  });
  return positive_mass_;
}

// The coefficients were validated at construction; only the directions are checked here.
void Density::EvaluateFG(std::span<const double> x, std::span<const double> y,
                         std::span<const double> z, std::span<double> f,
                         std::span<double> g) const {
  detail::CheckDirections<double>("Density", {x, y, z});
  proposal_density_->EvaluateFG(x.size(), x.data(), y.data(), z.data(), f.data(), g.data(), {});
}

void Density::EvaluateFG(const Vector3d& w, double& f, double& g) const {
  detail::CheckDirection("Density", w);
  proposal_density_->EvaluateFG(w, f, g);
}

double Density::Evaluate(const Vector3d& w) const {
  double f, g;
  EvaluateFG(w, f, g);
  return f * scale_;
}

double Density::EvaluateProposal(const Vector3d& w) const {
  double f, g;
  EvaluateFG(w, f, g);
  return g * scale_;
}

double Density::PDF(const Vector3d& w) const {
  if (domain() == Domain::kHemisphere && w.z < 0) return 0;
  double f, g;
  EvaluateFG(w, f, g);
  switch (mode_) {
    case SampleMode::kMixture:
      return g / NormalizedProposalMass();
    case SampleMode::kExact:
      return std::max(f, 0.0) / NormalizedPositiveMass();
    case SampleMode::kPaper:
      break;
  }
  throw Error(ErrorCode::kUnsupported,
              "Density::PDF: the paper's pdf depends on the basis function a sample came "
              "from, not on its direction alone");
}

void Density::TargetPDF(std::span<const double> x, std::span<const double> y,
                        std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::TargetPDF", "out", out.size(), x.size());
  const double mass = NormalizedPositiveMass();
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) {
    out[k] = hemisphere && z[k] < 0 ? 0.0 : std::max(f[k], 0.0) / mass;
  }
}

void Density::ProposalPDF(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::ProposalPDF", "out", out.size(), x.size());
  const double mass = NormalizedProposalMass();
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) {
    out[k] = hemisphere && z[k] < 0 ? 0.0 : g[k] / mass;
  }
}

}  // namespace shs
