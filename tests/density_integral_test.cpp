// Z+, the integral of f+ (IntegratePositivePart): exact for positive densities, against brute
// force, single basis functions' lobe masses, rotated zonal profiles, thin caps, squared
// densities that touch zero, and rotation invariance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "numerics/quadrature.h"
#include "peers/densities.h"
#include "shs/basis.h"
#include "shs/density.h"
#include "shs/lobes.h"
#include "shs/stats.h"

namespace shs {
namespace {

using peers::RandomCoefficients;  // mostly positive, negative in part from degree 1 on

TEST(DensityIntegral, PositivePartIsExactForPositiveDensities) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    // 1 + 0.3 Y_1^0 / Y_0-ish: positive everywhere, so Z+ = c_0 sqrt(area).
    std::vector<double> c(16, 0.0);
    c[0] = 1;
    c[2] = 0.3;
    c[7] = 0.2;
    EXPECT_NEAR(IntegratePositivePart(domain, 3, c), std::sqrt(DomainArea(domain)), 1e-12);
  }
}

// The brute force (cell-averaged midpoints) is itself good to about 3e-7 here; the tests
// below check Z+ to 1e-10 against exact values instead.
TEST(DensityIntegral, PositivePartMatchesBruteForce) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree : {2, 6}) {
      const auto c = RandomCoefficients(degree, 30 + degree);
      const DirectionGrid grid{domain, 400, 800};
      const auto cells = ExpectedCounts(
          grid,
          [&](size_t n, const double* x, const double* y, const double* z, double* out) {
            std::vector<double> f(n), g(n);
            EvalDensityProposal<double>(domain, degree, c, {{x, n}, {y, n}, {z, n}}, f, g);
            for (size_t k = 0; k < n; ++k) out[k] = std::max(f[k], 0.0);
          },
          1.0, 2);
      double brute = 0;
      for (double v : cells) brute += v;
      EXPECT_NEAR(IntegratePositivePart(domain, degree, c), brute, 5e-7 * brute)
          << DomainName(domain) << " degree " << degree;
    }
  }
}

// One coefficient c Y_l^m has Z+ = |c| times the mass of its lobe of sign c, which the lobe
// moments integrate between the Legendre roots: exactly where max(f, 0) has its kinks in theta
// (the whole circle changing sign there, and near the poles for odd m).
TEST(DensityIntegral, BasisFunctionsMatchTheirLobeMasses) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int l : {4, 16, 32, 64}) {
      for (int m : {0, l / 2, l - 1, -(l / 2)}) {
        for (double c : {2.5, -0.5}) {
          std::vector<double> coeffs(static_cast<size_t>(BasisCount(l)), 0.0);
          coeffs[BasisIndex(l, m)] = c;
          const Sign sign = c > 0 ? Sign::kPositive : Sign::kNegative;
          const double want = std::fabs(c) * GetLobeMoments(domain, l, m).Mass(sign);
          EXPECT_NEAR(IntegratePositivePart(domain, l, coeffs), want, 1e-10 * want)
              << DomainName(domain) << " Y_" << l << "^" << m << " times " << c;
        }
      }
    }
  }
}

// f(w) = g(w . a) for a Legendre series g(t) = sum_l b_l P_l(t), whose coefficients are
// b_l 4 pi / (2l+1) Y_l^m(a) (addition theorem), and Z+ = 2 pi times the integral of max(g, 0)
// over [-1, 1]: between the roots of g by a Gauss-Legendre rule exact for g (40 points, for
// degree up to 79), which unlike an antiderivative keeps small caps accurate.
struct ZonalProfile {
  std::vector<double> b;

  double operator()(double t) const {
    double p0 = 1, p1 = t, g = b[0];
    for (size_t l = 1; l < b.size(); ++l) {
      g += b[l] * p1;
      const double p2 = ((2 * l + 1) * t * p1 - l * p0) / static_cast<double>(l + 1);
      p0 = p1;
      p1 = p2;
    }
    return g;
  }
  // The sign changes of g on [-1, 1] that a fine scan brackets, refined by bisection.
  std::vector<double> Roots() const {
    std::vector<double> roots;
    const int steps = 20000;  // far finer than the roots of a degree-64 polynomial
    for (int j = 0; j < steps; ++j) {
      double lo = -1 + 2.0 * j / steps, hi = -1 + 2.0 * (j + 1) / steps;
      const bool rising = (*this)(lo) <= 0;
      if (rising == ((*this)(hi) <= 0)) continue;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((*this)(mid) <= 0) == rising ? lo = mid : hi = mid;
      }
      roots.push_back(0.5 * (lo + hi));
    }
    return roots;
  }
  // With cuts: more roots of g, too close together for the scan to bracket.
  double PositivePart(const std::vector<double>& more = {}) const {
    // Gauss-Legendre nodes and weights on [-1, 1]: Newton's method on P_n.
    const int n = 40;
    std::vector<double> nodes, weights;
    for (int i = 0; i < n; ++i) {
      double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), derivative = 1;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p0 = 1, p1 = x;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        derivative = n * (x * p1 - p0) / (x * x - 1);
        const double step = p1 / derivative;
        x -= step;
        if (std::fabs(step) < 1e-16) break;
      }
      nodes.push_back(x);
      weights.push_back(2 / ((1 - x * x) * derivative * derivative));
    }
    std::vector<double> cuts = Roots();
    cuts.insert(cuts.end(), more.begin(), more.end());
    cuts.push_back(-1);
    cuts.push_back(1);
    std::sort(cuts.begin(), cuts.end());
    double total = 0;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double mid = 0.5 * (cuts[i] + cuts[i + 1]), half = 0.5 * (cuts[i + 1] - cuts[i]);
      if ((*this)(mid) <= 0) continue;
      for (int q = 0; q < n; ++q) total += half * weights[q] * (*this)(mid + half * nodes[q]);
    }
    return 2 * std::numbers::pi * total;
  }
  std::vector<double> Coefficients(const Vector3d& axis) const {
    const int degree = static_cast<int>(b.size()) - 1;
    std::vector<double> y(static_cast<size_t>(BasisCount(degree))), c(y.size());
    EvalBasis<double>(Domain::kSphere, degree, axis, y);
    for (int l = 0; l <= degree; ++l) {
      for (int m = -l; m <= l; ++m) {
        const size_t i = static_cast<size_t>(BasisIndex(l, m));
        c[i] = b[l] * 4 * std::numbers::pi / (2 * l + 1) * y[i];
      }
    }
    return c;
  }
};

// About an oblique axis, the zero set's circles touch latitudes: root pairs are born and die
// there (F ~ |dtheta|^(3/2)); about z, whole circles change sign.
TEST(DensityIntegral, RotatedZonalDensitiesMatchTheirProfile) {
  const Vector3d axes[] = {{0, 0, 1}, {0.6, 0, 0.8}, {0.48, 0.64, -0.6}, {1, 0, 0}};
  for (int degree : {4, 8, 16, 32}) {
    std::mt19937_64 rng(degree);
    std::normal_distribution<double> normal;
    ZonalProfile g{std::vector<double>(static_cast<size_t>(degree) + 1)};
    for (int l = 0; l <= degree; ++l) g.b[l] = normal(rng) / (1 + l);
    g.b[0] = std::fabs(g.b[0]) + 0.3;
    const double want = g.PositivePart();
    for (const Vector3d& axis : axes) {
      EXPECT_NEAR(IntegratePositivePart(Domain::kSphere, degree, g.Coefficients(axis)), want,
                  1e-10 * want)
          << "degree " << degree << " axis " << axis.x << " " << axis.y << " " << axis.z;
    }
  }
}

// A lobe minus nearly its peak is positive on a cap 2e-2 to 2e-4 across, narrower than the
// spacing of the circles: at a pole, and (off the axis) as an island between circles. Z+ to
// 1e-9, or to 1e-16 of the peak for the thinnest (the antiderivatives round at that scale).
TEST(DensityIntegral, FindsCapsThinnerThanTheCircles) {
  const int degree = 8;
  ZonalProfile g{std::vector<double>(degree + 1)};
  for (int l = 0; l <= degree; ++l) g.b[l] = (2 * l + 1) / (4 * std::numbers::pi);
  const double peak = g(1);
  for (double below : {1e-2, 1e-4, 1e-6}) {
    ZonalProfile cap = g;
    cap.b[0] -= (1 - below) * peak;
    const double want = cap.PositivePart();
    ASSERT_GT(want, 0);
    for (const Vector3d& axis : {Vector3d{0, 0, 1}, Vector3d{0, 0, -1}, Vector3d{0.6, 0, 0.8}}) {
      EXPECT_NEAR(IntegratePositivePart(Domain::kSphere, degree, cap.Coefficients(axis)), want,
                  1e-9 * want + 1e-16 * peak)
          << "within " << below << " of the peak, axis " << axis.x << " " << axis.y << " "
          << axis.z;
    }
  }
}

// root^2 as a Legendre series of twice root's degree, by a rule exact for that degree.
ZonalProfile Squared(const ZonalProfile& root) {
  const int degree = 2 * (static_cast<int>(root.b.size()) - 1);
  ZonalProfile g{std::vector<double>(static_cast<size_t>(degree) + 1, 0.0)};
  const detail::GaussLegendreRule rule = detail::GaussLegendre(degree + 1);
  for (size_t q = 0; q < rule.nodes.size(); ++q) {
    const double t = rule.nodes[q], r = root(t);
    double p0 = 1, p1 = t;
    for (int l = 0; l <= degree; ++l) {
      g.b[l] += (2 * l + 1) / 2.0 * rule.weights[q] * r * r * (l == 0 ? 1 : p1);
      if (l > 0) {
        const double p2 = ((2 * l + 1) * t * p1 - l * p0) / (l + 1);
        p0 = p1;
        p1 = p2;
      }
    }
  }
  return g;
}

// The roots of root^2 - d, d = -shift peak > 0: those of root - sqrt(d) and root + sqrt(d).
std::vector<double> RootsOfShifted(const ZonalProfile& root, double shift, double peak) {
  std::vector<double> roots;
  for (double side : {-1.0, 1.0}) {
    ZonalProfile level = root;
    level.b[0] += side * std::sqrt(-shift * peak);
    for (double t : level.Roots()) roots.push_back(t);
  }
  return roots;
}

// A squared polynomial touches zero along whole circles (double roots), where rounding puts f on
// either side: every circle then showed a different handful of roots pairs, each pair a kink to
// locate, and bench/trade_accuracy --quick (its sharp lobe, KernelLobe(4, ObliqueAxis()) in
// bench/peers, the L = 4 case here) never finished. Z+ is then the integral of f, 4 pi b_0;
// shifted down a little (a thin negative band about each such circle) or up (minima just above
// zero), the profile's own integral: root^2 - d vanishes where root = +-sqrt(d), simple roots
// of root -+ sqrt(d) (two ~sqrt(d) apart, too close for the profile's scan).
TEST(DensityIntegral, SquaredDensitiesTouchZeroWithoutKinks) {
  for (int degree : {2, 4, 8, 16, 32}) {
    ZonalProfile root{std::vector<double>(static_cast<size_t>(degree / 2) + 1)};
    for (int l = 0; l <= degree / 2; ++l) root.b[l] = (2 * l + 1) / (4 * std::numbers::pi);
    const ZonalProfile g = Squared(root);
    const double peak = g(1);
    for (double shift : {0.0, -1e-9, 1e-9}) {
      ZonalProfile shifted = g;
      shifted.b[0] += shift * peak;
      const std::vector<double> roots =
          shift < 0 ? RootsOfShifted(root, shift, peak) : std::vector<double>();
      const double want = shift == 0 ? 4 * std::numbers::pi * g.b[0] : shifted.PositivePart(roots);
      for (const Vector3d& axis :
           {Vector3d{0.48, -0.36, 0.8}, Vector3d{0, 0, 1}, Vector3d{0.6, 0, 0.8}}) {
        EXPECT_NEAR(IntegratePositivePart(Domain::kSphere, degree, shifted.Coefficients(axis)),
                    want, 1e-12 * want)
            << "degree " << degree << " shifted by " << shift << " of the peak, axis " << axis.x
            << " " << axis.y << " " << axis.z;
      }
    }
  }
}

// Coefficients of f(R^T w): f at rotated directions projected on the basis by a rule exact
// for degree 2L (Fejer's first rule in z, 2L + 2 points; as many in phi).
std::vector<double> Rotated(int degree, const std::vector<double>& c, double alpha, double beta) {
  const int n = 2 * degree + 2, count = BasisCount(degree);
  std::vector<double> out(static_cast<size_t>(count), 0.0), y(out.size()), yr(out.size());
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  for (int k = 0; k < n; ++k) {
    const double theta = std::numbers::pi * (k + 0.5) / n;
    double weight = 1;
    for (int j = 1; j <= n / 2; ++j) weight -= 2 * std::cos(2 * j * theta) / (4.0 * j * j - 1);
    weight *= 2.0 / n * (2 * std::numbers::pi / n);
    for (int q = 0; q < n; ++q) {
      const double phi = 2 * std::numbers::pi * q / n;
      const Vector3d w{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                       std::cos(theta)};
      // R^T w, R = (rotation by beta about x) (rotation by alpha about z).
      const Vector3d v{w.x, cb * w.y + sb * w.z, -sb * w.y + cb * w.z};
      const Vector3d r{ca * v.x + sa * v.y, -sa * v.x + ca * v.y, v.z};
      EvalBasis<double>(Domain::kSphere, degree, w, y);
      EvalBasis<double>(Domain::kSphere, degree, r, yr);
      double f = 0;
      for (int i = 0; i < count; ++i) f += c[i] * yr[i];
      for (int i = 0; i < count; ++i) out[i] += weight * f * y[i];
    }
  }
  return out;
}

// Z+ does not depend on how f is turned, while its kinks in theta all move.
TEST(DensityIntegral, RandomDensitiesAreRotationInvariant) {
  for (int degree : {4, 8, 12}) {
    const auto c = RandomCoefficients(degree, 50 + degree);
    const double z = IntegratePositivePart(Domain::kSphere, degree, c);
    for (auto [alpha, beta] : {std::pair{0.3, 1.1}, {2.0, 0.5}, {-1.0, 2.7}}) {
      EXPECT_NEAR(IntegratePositivePart(Domain::kSphere, degree, Rotated(degree, c, alpha, beta)),
                  z, 1e-10 * z)
          << "degree " << degree << " rotated by " << alpha << ", " << beta;
    }
  }
}

}  // namespace
}  // namespace shs
