// The pieces of the Z+ integrator (engine/src/numerics) alone, against closed forms:
// trigonometric polynomials and their roots, the cubic Hermite bound, the measure of a circle,
// the rule in theta at a kink, the kinks themselves, and the Gauss-Legendre rule under it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "numerics/circles.h"
#include "numerics/hermite.h"
#include "numerics/kinks.h"
#include "numerics/panels.h"
#include "numerics/quadrature.h"
#include "numerics/trig.h"
#include "shs/basis.h"

namespace shs::numerics {
namespace {

constexpr double kPi = std::numbers::pi;

Trig RandomTrig(int degree, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Trig t{std::vector<double>(static_cast<size_t>(degree) + 1),
         std::vector<double>(static_cast<size_t>(degree) + 1, 0.0)};
  for (int m = 0; m <= degree; ++m) {
    t.a[m] = normal(rng) / (1 + m);
    if (m > 0) t.b[m] = normal(rng) / (1 + m);
  }
  return t;
}

// T = cos(phi - alpha) - c, a polynomial of degree `degree` (higher terms 0), with roots
// alpha +- acos(c).
Trig ShiftedCosine(int degree, double alpha, double c) {
  Trig t{std::vector<double>(static_cast<size_t>(degree) + 1, 0.0),
         std::vector<double>(static_cast<size_t>(degree) + 1, 0.0)};
  t.a[0] = -c;
  t.a[1] = std::cos(alpha);
  t.b[1] = std::sin(alpha);
  return t;
}

double Wrap(double phi) { return phi - kTwoPi * std::floor(phi / kTwoPi); }

// acos(c) and the integral of max(cos(phi) - c, 0) over a turn, 2 (sqrt(1 - c^2) - c acos(c)),
// without cancellation in 1 - c.
double HalfWidth(double c) { return 2 * std::asin(std::sqrt(0.5 * (1 - c))); }
double CosinePositivePart(double c) {
  return 2 * (std::sqrt((1 - c) * (1 + c)) - c * HalfWidth(c));
}

// The value of basis function (l, m) at a direction.
double BasisAt(int l, int m, const Vector3d& w) {
  std::vector<double> y(static_cast<size_t>(BasisCount(l)));
  EvalBasis<double>(Domain::kSphere, l, w, y);
  return y[BasisIndex(l, m)];
}

TEST(Trig, EvaluatesItsSeriesDerivativesAndAntiderivative) {
  const Trig t = RandomTrig(7, 1);
  Trig dt = t;
  t.Derivative(dt);
  for (double phi : {0.0, 0.3, 1.7, 3.1, 5.9}) {
    double value = t.a[0], slope = 0, curvature = 0, integral = t.a[0] * phi;
    for (int m = 1; m <= 7; ++m) {
      const double c = std::cos(m * phi), s = std::sin(m * phi);
      value += t.a[m] * c + t.b[m] * s;
      slope += m * (t.b[m] * c - t.a[m] * s);
      curvature -= m * m * (t.a[m] * c + t.b[m] * s);
      integral += (t.a[m] * s - t.b[m] * c) / m;
    }
    double got_slope, got_curvature, got_integral;
    EXPECT_NEAR(t.Evaluate(phi, got_slope, got_curvature, got_integral), value, 1e-13);
    EXPECT_NEAR(t(phi), value, 1e-13);
    EXPECT_NEAR(got_slope, slope, 1e-12);
    EXPECT_NEAR(got_curvature, curvature, 1e-11);
    EXPECT_NEAR(got_integral, integral, 1e-13);
    EXPECT_NEAR(dt(phi), slope, 1e-12);
  }
}

// (cos phi - cos r1)(cos phi - cos r2) = 1/2 + c1 c2 - (c1 + c2) cos phi + 1/2 cos 2 phi.
TEST(Trig, RefineRootFindsTheRootsOfAFactoredPolynomial) {
  const double r1 = 0.7, r2 = 2.2, c1 = std::cos(r1), c2 = std::cos(r2);
  const Trig t{{0.5 + c1 * c2, -(c1 + c2), 0.5}, {0, 0, 0}};
  // Its antiderivative, for the root's integral.
  const auto antiderivative = [&](double x) {
    return (0.5 + c1 * c2) * x - (c1 + c2) * std::sin(x) + 0.25 * std::sin(2 * x);
  };
  for (double root : {r1, r2, kTwoPi - r2, kTwoPi - r1}) {
    const double lo = root - 0.3, hi = root + 0.2;
    const Root found = RefineRoot(t, lo, hi, t(lo), lo + 0.1);
    EXPECT_NEAR(found.x, root, 1e-12);
    EXPECT_NEAR(found.integral, antiderivative(found.x), 1e-13);
  }
}

TEST(Trig, CriticalPointIsTheExtremumOfAShiftedCosine) {
  const Trig t = ShiftedCosine(3, 1.2, 0.4);
  Trig dt = t;
  t.Derivative(dt);
  for (double extremum : {1.2, 1.2 + kPi}) {
    const double lo = extremum - 0.4, hi = extremum + 0.5;
    EXPECT_NEAR(CriticalPoint(dt, lo, hi, dt(lo), dt(hi)), extremum, 1e-12);
  }
}

// A cubic is its own Hermite interpolant.
TEST(Hermite, ReproducesCubics) {
  const auto q = [](double u) { return 0.3 - 1.1 * u + 2.5 * u * u - 1.7 * u * u * u; };
  const auto dq = [](double u) { return -1.1 + 5.0 * u - 5.1 * u * u; };
  const Hermite p{q(0), q(1), dq(0), dq(1)};
  for (int k = 0; k <= 8; ++k) EXPECT_NEAR(p(k / 8.0), q(k / 8.0), 1e-14);
  double extrema[2];
  ASSERT_EQ(p.Extrema(extrema), 2);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(dq(extrema[i]), 0, 1e-13);
  EXPECT_LT(extrema[0], extrema[1]);
  // Of a cubic through zero once in (0, 1), three Newton steps from the chord's root.
  const auto r = [](double u) { return (u - 0.4) * (1 + u * u); };
  const auto dr = [](double u) { return 1 + u * u + 2 * u * (u - 0.4); };
  EXPECT_NEAR(Hermite({r(0), r(1), dr(0), dr(1)}).Root(), 0.4, 1e-7);
}

// |T - p| <= HermiteError on every grid interval of 8 (L + 1) points, p strays from its chord
// by at most Bow, and Root (a start for RefineRoot) lies inside.
TEST(Hermite, BoundsATrigonometricPolynomialBetweenGridPoints) {
  for (int degree : {1, 4, 12}) {
    const Trig t = RandomTrig(degree, 10 + degree);
    double fourth = 0;
    for (int m = 1; m <= degree; ++m) {
      fourth += std::pow(m, 4.0) * (std::fabs(t.a[m]) + std::fabs(t.b[m]));
    }
    const int grid = 8 * (degree + 1);
    const double h = kTwoPi / grid;
    double worst = 0;
    for (int j = 0; j < grid; ++j) {
      double d0, d1, curvature, integral;
      const double lo = h * j, v0 = t.Evaluate(lo, d0, curvature, integral);
      const double v1 = t.Evaluate(lo + h, d1, curvature, integral);
      const Hermite p{v0, v1, d0 * h, d1 * h};
      for (int k = 0; k <= 64; ++k) {
        const double u = k / 64.0;
        worst = std::max(worst, std::fabs(t(lo + h * u) - p(u)) / HermiteError(fourth, h));
        EXPECT_LE(std::fabs(p(u) - (v0 + (v1 - v0) * u)), p.Bow() + 1e-15);
      }
      if ((v0 > 0) != (v1 > 0)) {
        const double root = p.Root();
        EXPECT_TRUE(root > 0 && root < 1);
      }
    }
    EXPECT_LE(worst, 1) << "degree " << degree;
    EXPECT_GT(worst, 1e-3) << "degree " << degree << ": the bound is far from tight";
  }
}

// A circle measured: its roots, and F = integral of max(T, 0) over phi. Circles measures any
// polynomial of its degree; the basis's coefficients only matter for MeasureAt.
class CircleTest : public ::testing::Test {
 protected:
  Circle Measure(const Trig& t, double zero = 1e-15) { return circles.Measure(1.0, t, zero); }

  std::vector<double> coeffs = std::vector<double>(static_cast<size_t>(BasisCount(6)), 0.0);
  Circles circles{Domain::kSphere, 6, coeffs};
};

// For T = cos(phi - alpha) - c: roots alpha +- acos(c), F = 2 (sqrt(1 - c^2) - c acos(c)).
TEST_F(CircleTest, ShiftedCosineHasItsClosedFormPositivePart) {
  for (double c : {-0.9, -0.3, 0.0, 0.5, 0.999999}) {
    const double alpha = 0.4, r = HalfWidth(c);
    const Circle circle = Measure(ShiftedCosine(6, alpha, c));
    ASSERT_EQ(circle.count, 2u) << "c = " << c;
    std::vector<double> want = {Wrap(alpha - r), Wrap(alpha + r)};
    std::sort(want.begin(), want.end());
    const std::span<const double> roots = circles.Roots(circle);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(roots[i], want[i], 1e-12) << "c = " << c;
    EXPECT_NEAR(circle.positive, CosinePositivePart(c), 1e-13) << "c = " << c;
  }
  // No roots: all positive or all negative.
  EXPECT_EQ(Measure(ShiftedCosine(6, 0.4, -1.5)).sign, 1);
  EXPECT_NEAR(Measure(ShiftedCosine(6, 0.4, -1.5)).positive, kTwoPi * 1.5, 1e-13);
  EXPECT_EQ(Measure(ShiftedCosine(6, 0.4, 1.5)).sign, -1);
  EXPECT_EQ(Measure(ShiftedCosine(6, 0.4, 1.5)).positive, 0);
}

// Random polynomials against a dense periodic trapezoid rule and a fine scan for sign changes.
TEST_F(CircleTest, RandomPolynomialsMatchADenseRule) {
  for (uint64_t seed = 0; seed < 8; ++seed) {
    const Trig t = RandomTrig(6, 100 + seed);
    const Circle circle = Measure(t);
    const int n = 1 << 18;
    double dense = 0;
    uint32_t changes = 0;
    for (int j = 0; j < n; ++j) {
      const double v = t(kTwoPi * j / n);
      dense += std::max(v, 0.0) * kTwoPi / n;
      changes += (v > 0) != (t(kTwoPi * (j + 1) / n) > 0);
    }
    EXPECT_EQ(circle.count, changes) << "seed " << seed;
    EXPECT_NEAR(circle.positive, dense, 1e-9) << "seed " << seed;
    for (double root : circles.Roots(circle)) EXPECT_NEAR(t(root), 0, 1e-12);
  }
}

// A root pair 2e-3 apart falls between two grid points (2 pi / 56 apart): the Hermite bound
// must find it.
TEST_F(CircleTest, FindsAPairBetweenGridPoints) {
  const double c = 1 - 5e-7, r = HalfWidth(c);
  const Circle circle = Measure(ShiftedCosine(6, 0.05, c));
  ASSERT_EQ(circle.count, 2u);
  EXPECT_NEAR(circles.Roots(circle)[0], 0.05 - r, 1e-12);
  EXPECT_NEAR(circles.Roots(circle)[1], 0.05 + r, 1e-12);
  // F ~ 7e-10, a difference of antiderivatives ~0.05 that round at 1e-17.
  EXPECT_NEAR(circle.positive, CosinePositivePart(c), 1e-16);
}

// (1 - cos(phi - alpha))^2 = 3/2 - 2 cos(phi - alpha) + 1/2 cos(2 (phi - alpha)) touches zero
// at alpha: no roots, whatever rounding makes of it (on a grid point of 2 pi / 56 it makes a
// pair, merged away), and F = 3 pi.
TEST_F(CircleTest, TouchingZeroMakesNoRoots) {
  for (double alpha : {0.3, 0.0, kTwoPi * 3 / 56}) {
    for (double shift : {0.0, -1e-15}) {
      Trig t = ShiftedCosine(6, alpha, -1.5 - shift);
      t.a[1] *= -2;
      t.b[1] *= -2;
      t.a[2] = 0.5 * std::cos(2 * alpha);
      t.b[2] = 0.5 * std::sin(2 * alpha);
      const Circle circle = Measure(t, 1e-14 * 4);
      EXPECT_EQ(circle.count, 0u) << "alpha " << alpha << " shift " << shift;
      EXPECT_EQ(circle.sign, 1) << "alpha " << alpha << " shift " << shift;
      EXPECT_NEAR(circle.positive, 3 * kPi, 1e-13) << "alpha " << alpha << " shift " << shift;
    }
  }
}

// f = Y_1^1 on circle u is Y_1^1(1, 0, 0) sin(u) cos(phi): roots pi/2 and 3 pi/2, F = 2 of that.
// Circles whose roots only move are the same; the pole, where f vanishes, is not.
TEST(Circles, MeasureTheCirclesOfABasisFunction) {
  std::vector<double> coeffs(static_cast<size_t>(BasisCount(2)), 0.0);
  coeffs[BasisIndex(1, 1)] = 1;
  Circles circles(Domain::kSphere, 2, coeffs);
  const double k = BasisAt(1, 1, {1, 0, 0});
  for (double u : {0.3, 1.5, 2.9}) {
    const Circle c = circles.MeasureAt(u);
    ASSERT_EQ(c.count, 2u);
    EXPECT_NEAR(circles.Roots(c)[0], kPi / 2, 1e-12);
    EXPECT_NEAR(circles.Roots(c)[1], 3 * kPi / 2, 1e-12);
    EXPECT_NEAR(c.positive, 2 * std::fabs(k) * std::sin(u), 1e-14);
  }
  EXPECT_TRUE(circles.Same(circles.MeasureAt(0.3), circles.MeasureAt(2.9)));
  const Circle pole = circles.MeasureAt(0);
  EXPECT_FALSE(pole.varies);
  EXPECT_FALSE(circles.Same(circles.MeasureAt(0.3), pole));
}

// f = A + B cos(theta) (Y_0^0 and Y_1^0) is positive above z* = -A / B: F has a kink at
// theta* = acos(z*), and Z+ = pi B (1 - z*)^2.
struct Zonal {
  double theta = 1.0;  // the kink, no panel bound (multiples of pi / 16)
  double a = BasisAt(0, 0, {0, 0, 1}), b = BasisAt(1, 0, {0, 0, 1});
  std::vector<double> coeffs = {-std::cos(theta) * b / a, 0, 1, 0};
  double Exact() const { return kPi * b * (1 - std::cos(theta)) * (1 - std::cos(theta)); }
};

TEST(Panels, CutAtAKinkTheRuleIsExact) {
  const Zonal f;
  Circles circles(Domain::kSphere, 1, f.coeffs);
  Panels panels(1);
  const std::vector<double> kinks = {f.theta};
  ASSERT_TRUE(panels.Layout(kinks, circles));
  int at_kink = 0;
  for (const Stretch& s : panels.stretches()) {
    at_kink += (s.hi == f.theta && s.kink_hi) + (s.lo == f.theta && s.kink_lo);
    // The bound 5 pi / 16, within a quarter panel of the kink, gives way to it.
    EXPECT_NE(s.lo, 5 * kPi / 16);
  }
  EXPECT_EQ(at_kink, 2);
  EXPECT_NEAR(panels.Total(), f.Exact(), 1e-14 * f.Exact());
}

// f = b (sin(theta) cos(phi) - s) (Y_0^0 and Y_1^1) is positive on a cap about x, Z+ =
// pi b (1 - s)^2; a root pair is born at sin(theta) = s, where F ~ |theta - theta*|^(3/2).
// Mapped towards the kinks, the first layout's rule is good to 1e-10 already, and refined to
// rounding.
TEST(Panels, MappedTowardsWhereARootPairIsBornTheRuleConverges) {
  const double a = BasisAt(0, 0, {0, 0, 1}), b = BasisAt(1, 1, {1, 0, 0}), s = 0.6;
  const std::vector<double> coeffs = {-s * b / a, 0, 0, 1};
  const double exact = kPi * b * (1 - s) * (1 - s);
  Circles circles(Domain::kSphere, 1, coeffs);
  Panels panels(1);
  const std::vector<double> kinks = {std::asin(s), kPi - std::asin(s)};
  ASSERT_TRUE(panels.Layout(kinks, circles));
  EXPECT_NEAR(panels.Total(), exact, 1e-10 * exact);
  for (int round = 0; round < 8 && panels.Refine(); ++round) {
    ASSERT_TRUE(panels.Layout(kinks, circles));
  }
  EXPECT_NEAR(panels.Total(), exact, 1e-14 * exact);
}

// Without the kink the panel across it converges slowly: its Legendre coefficients say so,
// and each round halves the stretch that holds the kink, until no node falls beyond it (then
// the kink is Kinks' to find).
TEST(Panels, RefineHalvesTheStretchAcrossAnUnknownKink) {
  const Zonal f;
  Circles circles(Domain::kSphere, 1, f.coeffs);
  Panels panels(1);
  ASSERT_TRUE(panels.Layout({}, circles));
  const double first = std::fabs(panels.Total() - f.Exact());
  EXPECT_GT(first, 1e-9 * f.Exact());
  double width = kPi / 16;
  for (int round = 0; round < 5; ++round) {
    ASSERT_TRUE(panels.Refine());
    ASSERT_TRUE(panels.Layout({}, circles));
    width *= 0.5;
    for (const Stretch& s : panels.stretches()) {
      if (s.lo < f.theta && f.theta < s.hi) {
        EXPECT_LE(s.hi - s.lo, width * (1 + 1e-12)) << round;
      }
    }
  }
  EXPECT_LT(std::fabs(panels.Total() - f.Exact()), 1e-2 * first);
}

// Two close kinks: the cuts beside them are graded delta, 3 delta, 9 delta, ... away.
TEST(Panels, GradesCutsAwayFromCloseKinks) {
  const Zonal f;
  Circles circles(Domain::kSphere, 1, f.coeffs);
  Panels panels(1);
  const double delta = 1e-4;
  const std::vector<double> kinks = {f.theta, f.theta + delta};
  ASSERT_TRUE(panels.Layout(kinks, circles));
  std::vector<double> below;
  for (const Stretch& s : panels.stretches()) {
    if (s.hi <= f.theta && s.hi > f.theta - 0.1) below.push_back(f.theta - s.lo);
  }
  ASSERT_GE(below.size(), 6u);
  std::sort(below.begin(), below.end());
  for (size_t k = 0; k + 1 < below.size() && below[k + 1] < 0.05; ++k) {
    EXPECT_NEAR(below[k], delta * std::pow(3.0, k), 1e-14) << k;
  }
}

// The integrator's own walk over the first layout's circles.
std::vector<double> FindKinks(Domain domain, int degree, const std::vector<double>& coeffs) {
  Circles circles(domain, degree, coeffs);
  Panels panels(degree);
  Kinks kinks(circles);
  const Circle ends[2] = {circles.MeasureAt(0), circles.MeasureAt(kPi)};
  EXPECT_TRUE(panels.Layout(kinks.sorted(), circles));
  circles.set_budget(16 * panels.nodes().size());
  std::vector<Visit> walk = {{&ends[0], true}};
  for (const Stretch& s : panels.stretches()) {
    for (uint32_t k = s.first; k < s.first + s.count; ++k) {
      walk.push_back({&panels.nodes()[k], true});
    }
  }
  walk.push_back({&ends[1], true});
  EXPECT_TRUE(kinks.Find(walk));
  return kinks.sorted();
}

// The whole circle changes sign at theta*.
TEST(Kinks, LocatesWhereAZonalFunctionChangesSign) {
  const Zonal f;
  const std::vector<double> kinks = FindKinks(Domain::kSphere, 1, f.coeffs);
  ASSERT_EQ(kinks.size(), 1u);
  EXPECT_NEAR(kinks[0], f.theta, 1e-13);
}

// f = A + B sin(theta) cos(phi), A < 0 (Y_0^0 and Y_1^1): a root pair is born where
// sin(theta) = -A / B and dies at pi minus that.
TEST(Kinks, LocatesWhereARootPairIsBornAndDies) {
  const double a = BasisAt(0, 0, {0, 0, 1}), b = BasisAt(1, 1, {1, 0, 0}), s = 0.6;
  const std::vector<double> coeffs = {-s * b / a, 0, 0, 1};
  const std::vector<double> kinks = FindKinks(Domain::kSphere, 1, coeffs);
  ASSERT_EQ(kinks.size(), 2u);
  EXPECT_NEAR(kinks[0], std::asin(s), 1e-12);
  EXPECT_NEAR(kinks[1], kPi - std::asin(s), 1e-12);
}

// n points integrate x^k exactly for k <= 2n - 1, and miss x^(2n) by the rule's error term
// 2^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^2).
TEST(GaussLegendre, IsExactToDegreeTwoNMinusOne) {
  for (int n = 1; n <= 20; ++n) {
    const detail::GaussLegendreRule rule = detail::GaussLegendre(n);
    double binomial = 1;  // (2n choose n), exact in double to n = 20
    for (int k = 1; k <= n; ++k) binomial = binomial * (n + k) / k;
    const double miss = std::ldexp(1.0, 2 * n + 1) / (2 * n + 1) / (binomial * binomial);
    ASSERT_EQ(rule.nodes.size(), static_cast<size_t>(n));
    for (int k = 0; k <= 2 * n; ++k) {
      double sum = 0;
      for (int q = 0; q < n; ++q) sum += rule.weights[q] * std::pow(rule.nodes[q], k);
      const double exact = k % 2 == 0 ? 2.0 / (k + 1) : 0;
      if (k < 2 * n) {
        EXPECT_NEAR(sum, exact, 1e-14) << n << " points, x^" << k;
      } else {
        EXPECT_NEAR(exact - sum, miss, 1e-14 + 1e-10 * miss) << n << " points, x^" << k;
      }
    }
    for (int q = 1; q < n; ++q) EXPECT_LT(rule.nodes[q - 1], rule.nodes[q]);
  }
}

}  // namespace
}  // namespace shs::numerics
