// The peers of the trade benchmarks (bench/peers/): each must sample the density its pdf
// claims (chi-square, engine/DESIGN.md section 6), return that pdf with its samples, and reject bad
// input; the hierarchical tables must integrate the basis exactly, and tabulation's bias must
// shrink with its resolution.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "numerics/quadrature.h"
#include "peers/densities.h"
#include "peers/method.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/stats.h"
#include "support.h"

namespace shs::peers {
namespace {

std::shared_ptr<const SequenceSet> Set(Domain domain, int degree) {
  return BakedSet(domain, degree, GeneratorKind::kXorshiftJump, 1 << 19, 3);
}

std::unique_ptr<Method> Make(const std::string& name, Domain domain, int degree, int depth = 0) {
  MethodOptions o;
  o.domain = domain;
  o.degree = degree;
  o.set = Set(domain, degree);
  o.stream = 5;
  o.depth = depth;
  return MakeMethod(name, o);
}

// f+ / Z+ integrated over the cells of `grid`, times total.
std::vector<double> TargetCounts(Domain domain, int degree, std::span<const double> c,
                                 const DirectionGrid& grid, double total) {
  const Density density(Set(domain, degree), c, SampleMode::kExact);
  return ExpectedCounts(
      grid,
      [&](size_t n, const double* x, const double* y, const double* z, double* out) {
        density.TargetPDF({x, n}, {y, n}, {z, n}, {out, n});
      },
      total);
}

double TotalVariation(std::span<const double> a, std::span<const double> b, double total) {
  double tv = 0;
  for (size_t k = 0; k < a.size(); ++k) tv += std::fabs(a[k] - b[k]);
  return tv / (2 * total);
}

struct PeerCase {
  const char* method;
  Domain domain;
};

void PrintTo(const PeerCase& c, std::ostream* os) {
  *os << c.method << " on the " << DomainName(c.domain);
}

class PeerFit : public testing::TestWithParam<PeerCase> {};

// Samples follow the method's own pdf, and come back with it.
TEST_P(PeerFit, SamplesFollowTheirPdf) {
  const auto [name, domain] = GetParam();
  constexpr int kDegree = 4;
  const auto method = Make(name, domain, kDegree);
  method->SetCoefficients(RandomCoefficients(kDegree, 17));
  std::vector<DirectionSample<float>> samples(1 << 17);
  method->Sample(samples);
  const DirectionGrid grid{domain, 16, 32};
  std::vector<Vector3d> w;
  size_t mismatched = 0;
  for (const auto& s : samples) {
    const double norm = std::sqrt(double(s.x) * s.x + double(s.y) * s.y + double(s.z) * s.z);
    w.push_back({s.x / norm, s.y / norm, s.z / norm});  // a float direction is unit to 1e-7
    const double pdf = method->PDF(w.back());
    ASSERT_TRUE(std::isfinite(s.pdf) && s.pdf > 0) << s.pdf;
    // Piecewise-constant pdfs may differ where a float direction rounds across a cell edge.
    if (std::fabs(s.pdf - pdf) > 1e-5 * pdf) ++mismatched;
  }
  EXPECT_LE(mismatched, samples.size() / 1000);
  const double total = static_cast<double>(w.size());
  const std::vector<double> expected = method->Expected(grid, total);
  double sum = 0;
  for (double e : expected) sum += e;
  EXPECT_NEAR(sum, total, 1e-4 * total);  // quadrature across f's zero set, for some
  EXPECT_GT(PearsonChiSquare(Histogram(grid, w), expected).p_value, test::kChiSquareAlpha);
  EXPECT_EQ(method->anomalies(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Peers, PeerFit, testing::ValuesIn([] {
                           std::vector<PeerCase> cases;
                           for (const char* name :
                                {"engine_mixture", "engine_exact", "engine_tent", "tabulated",
                                 "alias", "bilinear", "hierarchical", "rejection"}) {
                             for (Domain domain : {Domain::kSphere, Domain::kHemisphere})
                               cases.push_back({name, domain});
                           }
                           return cases;
                         }()),
                         [](const testing::TestParamInfo<PeerCase>& info) {
                           return std::string(info.param.method) + "_" +
                                  DomainName(info.param.domain);
                         });

// Probability of each cell of `grid` under f / integral of f, for f > 0, by a 12 x 12
// Gauss-Legendre rule per cell in (a, phi), cos a = z (SH) or 2z - 1 (HSH): smooth there even
// at the poles and the rim, where ExpectedCounts' rule in z meets the square roots of the
// odd-m terms.
std::vector<double> CellProbabilities(Domain domain, int degree, std::span<const double> c,
                                      const DirectionGrid& grid) {
  const auto rule = detail::GaussLegendre(12);
  const std::vector<double>&t = rule.nodes, &w = rule.weights;
  const bool hemisphere = domain == Domain::kHemisphere;
  const auto angle = [&](double z) {
    return std::acos(std::clamp(hemisphere ? 2 * z - 1 : z, -1.0, 1.0));
  };
  std::vector<double> y(c.size()), p(grid.cells(), 0.0);
  const double dz = (hemisphere ? 1.0 : 2.0) / grid.rows;
  const double dphi = 2 * std::numbers::pi / grid.columns;
  double total = 0;
  for (int r = 0; r < grid.rows; ++r) {
    const double a0 = angle(1 - r * dz), a1 = angle(1 - (r + 1) * dz);
    for (int col = 0; col < grid.columns; ++col) {
      double sum = 0;
      for (size_t i = 0; i < t.size(); ++i) {
        const double a = a0 + (a1 - a0) * (t[i] + 1) / 2;
        const double z = hemisphere ? (1 + std::cos(a)) / 2 : std::cos(a);
        for (size_t j = 0; j < t.size(); ++j) {
          const double phi = dphi * (col + (t[j] + 1) / 2), s = std::sqrt(1 - z * z);
          EvalBasisReference<double>(domain, degree, {s * std::cos(phi), s * std::sin(phi), z}, y);
          double f = 0;
          for (size_t k = 0; k < c.size(); ++k) f += c[k] * y[k];
          sum += w[i] * w[j] * f * std::sin(a);
        }
      }
      sum *= (a1 - a0) / 2 * dphi / 2;  // dz/da is a constant factor: it cancels
      p[static_cast<size_t>(r) * grid.columns + col] = sum;
      total += sum;
    }
  }
  for (double& v : p) v /= total;
  return p;
}

// Where f > 0 everywhere nothing is clamped, so the quadtree's leaf probabilities are the
// integrals of f over the leaves: its basis tables must reproduce the cells' integrals.
TEST(Hierarchical, IntegratesTheBasisExactly) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    constexpr int kDegree = 6;
    const std::vector<double> c = RandomCoefficients(kDegree, 4, 20.0);
    const auto method = Make("hierarchical", domain, kDegree, 5);  // 32 x 32 leaves
    method->SetCoefficients(c);
    const DirectionGrid grid{domain, 16, 32};
    const std::vector<double> got = method->Expected(grid, 1.0);
    const std::vector<double> want = CellProbabilities(domain, kDegree, c, grid);
    for (size_t k = 0; k < got.size(); ++k) {
      ASSERT_NEAR(got[k], want[k], 1e-13) << DomainName(domain) << " cell " << k;
    }
  }
}

// The grid peers approximate f+ by steps: their distance to the target falls as the grid
// refines (and is far from zero when it is coarse).
TEST(Tabulated, BiasShrinksWithResolution) {
  constexpr int kDegree = 4;
  const std::vector<double> c = RandomCoefficients(kDegree, 8);
  const DirectionGrid grid{Domain::kSphere, 16, 32};
  const std::vector<double> target = TargetCounts(Domain::kSphere, kDegree, c, grid, 1.0);
  double previous = 1;
  for (int resolution : {1, 4, 16}) {
    MethodOptions o;
    o.degree = kDegree;
    o.resolution = resolution;
    const auto method = MakeMethod("tabulated", o);
    method->SetCoefficients(c);
    const double tv = TotalVariation(method->Expected(grid, 1.0), target, 1.0);
    EXPECT_LT(tv, previous * 0.5) << "resolution " << resolution;
    if (resolution == 1) {
      EXPECT_GT(tv, 0.01);
    }
    previous = tv;
  }
}

// The bilinear peer inverts the density the tent proposal draws from its alias table: on the
// same nodes, the same pdf everywhere (up to the mass's rounding).
TEST(Bilinear, HasTheTentsDensity) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree : {1, 4, 8}) {
      const auto bilinear = Make("bilinear", domain, degree);
      const auto tent = Make("engine_tent", domain, degree);
      const std::vector<double> c = RandomCoefficients(degree, 40 + degree);
      bilinear->SetCoefficients(c);
      tent->SetCoefficients(c);
      double largest = 0, worst = 0;
      for (const Vector3d& w : test::TestDirections(domain, 2000, 3)) {
        const double a = bilinear->PDF(w), b = tent->PDF(w);
        largest = std::max(largest, b);
        worst = std::max(worst, std::fabs(a - b));
      }
      EXPECT_GT(largest, 0);
      EXPECT_LE(worst, 1e-12 * largest) << DomainName(domain) << " L = " << degree;
    }
  }
}

TEST(Peers, RejectBadInput) {
  for (const char* name : MethodNames()) {
    const auto method = Make(name, Domain::kSphere, 2);
    EXPECT_THROW(method->SetCoefficients(std::vector<double>(4, 1.0)), Error) << name;
    std::vector<double> c = RandomCoefficients(2, 1);
    c[3] = std::nan("");
    EXPECT_THROW(method->SetCoefficients(c), Error) << name;
  }
  EXPECT_THROW(Make("best", Domain::kSphere, 2), Error);
  MethodOptions o;
  o.degree = 2;
  EXPECT_THROW(MakeMethod("engine_mixture", o), Error);  // no set
  o.set = Set(Domain::kSphere, 4);
  EXPECT_THROW(MakeMethod("naive", o), Error);  // the set's degree differs
  o.resolution = 0;
  EXPECT_THROW(MakeMethod("tabulated", o), Error);
}

}  // namespace
}  // namespace shs::peers
