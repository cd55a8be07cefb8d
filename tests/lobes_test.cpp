// Masses and bounds of the signed lobes: closed forms, identities, convergence of the
// quadrature, a 2-D brute-force integral, and bounds checked against dense evaluation.
#include "shs/lobes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "lobes_detail.h"
#include "shs/basis.h"
#include "shs/error.h"
#include "support.h"

namespace shs {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr Sign kPos = Sign::kPositive, kNeg = Sign::kNegative;

void ExpectRelative(double actual, double expected, double tol, const char* what) {
  EXPECT_NEAR(actual, expected, tol * std::fabs(expected)) << what;
}

TEST(LobeMoments, SphereClosedForms) {
  const auto y00 = GetLobeMoments(Domain::kSphere, 0, 0);
  ExpectRelative(y00.Mass(kPos), std::sqrt(4 * kPi), 1e-14, "Y00 mass");
  EXPECT_EQ(y00.Mass(kNeg), 0);
  EXPECT_EQ(y00.Bound(kNeg), 0);
  ExpectRelative(y00.Bound(kPos), 0.5 / std::sqrt(kPi), 2e-9, "Y00 bound");
  // Y_1^m = c (y, z, x): each lobe is c times a clamped cosine, mass c pi, peak c.
  const double c1 = std::sqrt(3 / (4 * kPi));
  for (int m = -1; m <= 1; ++m) {
    const auto lobe = GetLobeMoments(Domain::kSphere, 1, m);
    for (Sign s : {kPos, kNeg}) {
      ExpectRelative(lobe.Mass(s), c1 * kPi, 1e-13, "Y1 mass");
      ExpectRelative(lobe.Bound(s), c1, 2e-9, "Y1 bound");
      EXPECT_GE(lobe.Bound(s), c1);
    }
  }
  // Y_2^0 = k (3z^2 - 1): positive for |z| > 1/sqrt(3), peak 2k at the poles, -k at z = 0.
  const double k = 0.25 * std::sqrt(5 / kPi);
  const auto y20 = GetLobeMoments(Domain::kSphere, 2, 0);
  const double mass = 4 * kPi * k * 2 / (3 * std::sqrt(3.0));
  ExpectRelative(y20.Mass(kPos), mass, 1e-13, "Y20 mass+");
  ExpectRelative(y20.Mass(kNeg), mass, 1e-13, "Y20 mass-");
  ExpectRelative(y20.Bound(kPos), 2 * k, 2e-9, "Y20 bound+");
  ExpectRelative(y20.Bound(kNeg), k, 2e-9, "Y20 bound-");
}

TEST(LobeMoments, HemisphereClosedForms) {
  const auto h00 = GetLobeMoments(Domain::kHemisphere, 0, 0);
  ExpectRelative(h00.Mass(kPos), std::sqrt(2 * kPi), 1e-14, "H00 mass");
  ExpectRelative(h00.Bound(kPos), 1 / std::sqrt(2 * kPi), 2e-9, "H00 bound");
  // H_1^0 = sqrt(3/2pi) (2z - 1).
  const double c10 = std::sqrt(3 / (2 * kPi));
  const auto h10 = GetLobeMoments(Domain::kHemisphere, 1, 0);
  ExpectRelative(h10.Mass(kPos), kPi / 2 * c10, 1e-13, "H10 mass+");
  ExpectRelative(h10.Mass(kNeg), kPi / 2 * c10, 1e-13, "H10 mass-");
  ExpectRelative(h10.Bound(kPos), c10, 2e-9, "H10 bound");
  // H_1^1 = sqrt(6/pi) sqrt(z(1-z)) cos(phi): integral of sqrt(z(1-z)) is pi/8, peak 1/2.
  const double c11 = std::sqrt(6 / kPi);
  const auto h11 = GetLobeMoments(Domain::kHemisphere, 1, 1);
  ExpectRelative(h11.Mass(kPos), c11 * 2 * kPi / 8, 1e-13, "H11 mass");
  ExpectRelative(h11.Bound(kPos), c11 / 2, 2e-9, "H11 bound");
}

TEST(LobeMoments, MassesObeyIntegralIdentities) {
  constexpr int kDegree = 48;
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto lobes = GetLobeMoments(domain, kDegree);
    const double root_area = std::sqrt(DomainArea(domain));
    for (int i = 0; i < BasisCount(kDegree); ++i) {
      const double pos = lobes[i].Mass(kPos), neg = lobes[i].Mass(kNeg);
      // The integral of Y_i is sqrt(area) for i = 0 and 0 otherwise (orthogonal to Y_0).
      EXPECT_NEAR(pos - neg, i == 0 ? root_area : 0, 1e-12 * (pos + neg)) << "basis " << i;
      // Cauchy-Schwarz: the integral of |Y| is at most sqrt(area) since that of Y^2 is 1.
      EXPECT_LE(pos + neg, root_area) << "basis " << i;
      EXPECT_GT(pos, 0) << "basis " << i;
    }
  }
}

TEST(LobeMoments, QuadratureHasConverged) {
  for (int l : {1, 2, 7, 16, 33, 64}) {
    for (int m : {0, 1, l / 2, l}) {
      const auto a = detail::ComputeLegendreMoments(l, m, 24);
      const auto b = detail::ComputeLegendreMoments(l, m, 48);
      EXPECT_EQ(a.roots, l - m);
      const double scale = a.positive_integral + a.negative_integral;
      EXPECT_NEAR(a.positive_integral, b.positive_integral, kLobeMassTolerance * scale);
      EXPECT_NEAR(a.negative_integral, b.negative_integral, kLobeMassTolerance * scale);
    }
  }
}

// Midpoint rule on a fine (cos theta, phi) grid: independent of the 1-D reduction, accurate
// to a few 1e-5 relative (the integrands have kinks on the lobe boundaries).
TEST(LobeMoments, AgreeWithBruteForceIntegration) {
  constexpr int kDegree = 4, kNz = 1200, kNphi = 1200;
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const double z_lo = domain == Domain::kSphere ? -1 : 0, dz = (1 - z_lo) / kNz;
    std::vector<double> x, y, z;
    for (int a = 0; a < kNz; ++a) {
      const double zc = z_lo + (a + 0.5) * dz, s = std::sqrt(1 - zc * zc);
      for (int b = 0; b < kNphi; ++b) {
        const double phi = 2 * kPi * (b + 0.5) / kNphi;
        x.push_back(s * std::cos(phi));
        y.push_back(s * std::sin(phi));
        z.push_back(zc);
      }
    }
    const size_t n = x.size(), count = static_cast<size_t>(BasisCount(kDegree));
    std::vector<double> values(count * n);
    EvalBasisBatch<double>(domain, kDegree, {x, y, z}, values);
    const double cell = dz * 2 * kPi / kNphi;
    const auto lobes = GetLobeMoments(domain, kDegree);
    for (size_t i = 0; i < count; ++i) {
      double pos = 0, neg = 0;
      for (size_t k = 0; k < n; ++k) {
        const double v = values[i * n + k];
        (v > 0 ? pos : neg) += std::fabs(v) * cell;
      }
      const double tol = 1e-4 * (pos + neg);
      EXPECT_NEAR(lobes[i].Mass(kPos), pos, tol) << DomainName(domain) << " basis " << i;
      EXPECT_NEAR(lobes[i].Mass(kNeg), neg, tol) << DomainName(domain) << " basis " << i;
    }
  }
}

// The largest value of each basis function's positive and negative lobe seen so far.
struct SeenPeaks {
  std::vector<double> pos, neg;
};

// Updates `seen` with every basis function's values at the directions (x, y, z).
void Observe(Domain domain, int degree, const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<double>& z, SeenPeaks& seen) {
  const size_t n = x.size(), count = seen.pos.size();
  std::vector<double> v(count * n);
  EvalBasisBatch<double>(domain, degree, {x, y, z}, v);
  for (size_t i = 0; i < count; ++i) {
    for (size_t k = 0; k < n; ++k) {
      seen.pos[i] = std::max(seen.pos[i], v[i * n + k]);
      seen.neg[i] = std::max(seen.neg[i], -v[i * n + k]);
    }
  }
}

// Observes `steps` + 1 equal steps in theta over the domain through each order's peak
// azimuths, `chunk` directions at a time.
void ScanPeakAzimuths(Domain domain, int degree, int steps, size_t chunk, SeenPeaks& seen) {
  const double theta_max = domain == Domain::kSphere ? kPi : kPi / 2;
  for (int m = 0; m <= degree; ++m) {
    // cos(m phi) = +-1 at phi = 0, pi/m and sin(m phi) = +-1 at phi = pi/2m, 3pi/2m.
    for (int quarter = 0; quarter < (m > 0 ? 4 : 1); ++quarter) {
      const double phi = m > 0 ? quarter * kPi / (2 * m) : 0.0;
      std::vector<double> x, y, z;
      for (int j = 0; j <= steps; ++j) {
        const double theta = theta_max * j / steps;
        x.push_back(std::sin(theta) * std::cos(phi));
        y.push_back(std::sin(theta) * std::sin(phi));
        z.push_back(std::cos(theta));
        if (x.size() == chunk || j == steps) {
          Observe(domain, degree, x, y, z, seen);
          x.clear();
          y.clear();
          z.clear();
        }
      }
    }
  }
}

// Bounds: above every value seen on a dense scan in theta through each order's peak azimuths
// and at random directions, and within 1e-7 of the scan's maximum (the scan's resolution:
// a step of 2.6e-5 rad misses a peak of band 12 by at most 6e-8).
TEST(LobeMoments, BoundsAreTightUpperBounds) {
  constexpr int kDegree = 12, kScan = 60000, kChunk = 4096;
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto lobes = GetLobeMoments(domain, kDegree);
    const size_t count = static_cast<size_t>(BasisCount(kDegree));
    SeenPeaks seen{std::vector<double>(count, 0), std::vector<double>(count, 0)};
    ScanPeakAzimuths(domain, kDegree, kScan, kChunk, seen);
    const test::SoA<double> random(test::TestDirections(domain, 20000, 11));
    Observe(domain, kDegree, random.x, random.y, random.z, seen);
    for (size_t i = 0; i < count; ++i) {
      ASSERT_GE(lobes[i].Bound(kPos), seen.pos[i]) << DomainName(domain) << " basis " << i;
      ASSERT_GE(lobes[i].Bound(kNeg), seen.neg[i]) << DomainName(domain) << " basis " << i;
      EXPECT_LE(lobes[i].Bound(kPos), seen.pos[i] * (1 + 1e-7)) << DomainName(domain) << " " << i;
      EXPECT_LE(lobes[i].Bound(kNeg), seen.neg[i] * (1 + 1e-7)) << DomainName(domain) << " " << i;
    }
  }
}

TEST(LobeMoments, TableMatchesSingleLookupsAndIsThreadSafe) {
  constexpr int kDegree = 40;
  std::vector<std::vector<LobeMoments>> results(4);
  std::vector<std::thread> threads;
  threads.reserve(results.size());
  for (auto& r : results) {
    threads.emplace_back([&r] { r = GetLobeMoments(Domain::kHemisphere, kDegree); });
  }
  for (auto& t : threads) t.join();
  for (const auto& r : results) {
    ASSERT_EQ(r.size(), static_cast<size_t>(BasisCount(kDegree)));
    for (size_t i = 0; i < r.size(); ++i) {
      EXPECT_EQ(r[i].mass[0], results[0][i].mass[0]);
      EXPECT_EQ(r[i].bound[1], results[0][i].bound[1]);
    }
  }
  const auto one = GetLobeMoments(Domain::kHemisphere, 17, -5);
  EXPECT_EQ(one.mass[1], results[0][BasisIndex(17, -5)].mass[1]);
  EXPECT_EQ(one.bound[0], results[0][BasisIndex(17, -5)].bound[0]);
}

TEST(LobeMoments, RejectsDegreesAndOrdersOutOfRange) {
  EXPECT_THROW(GetLobeMoments(Domain::kSphere, kMaxLobeDegree + 1), Error);
  EXPECT_THROW(GetLobeMoments(Domain::kSphere, -1), Error);
  EXPECT_THROW(GetLobeMoments(Domain::kSphere, 3, 4), Error);
  try {
    GetLobeMoments(Domain::kSphere, 3, -7);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m = -7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shs
