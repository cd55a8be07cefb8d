// Densities and samplers: chi-square goodness of fit in every domain, degree and mode
// (DESIGN.md section 6), true pdfs, reproducible streams, exhaustion policies, bad input.
#include "shs/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "peers/sets.h"
#include "quadrature.h"
#include "sampling.h"
#include "shs/error.h"
#include "shs/stats.h"
#include "support.h"

namespace shs {
namespace {

// Pools large enough that the fit tests' samples (times W / Z+ draws in exact mode) never
// wrap: a reused pool repeats samples, which a chi-square test rightly sees.
uint64_t Candidates(int degree) { return degree <= 4 ? 1 << 19 : 1 << 17; }

// Baked sets shared by the tests of one process.
std::shared_ptr<const SequenceSet> Set(Domain domain, int degree,
                                       GeneratorKind generator = GeneratorKind::kCounter,
                                       uint64_t candidates = 0) {
  return peers::BakedSet(domain, degree, generator, candidates ? candidates : Candidates(degree),
                         7);
}

using peers::RandomCoefficients;  // mostly positive, negative in part from degree 1 on
using test::Draw;
using test::PValue;
using test::Same;

struct FitCase {
  Domain domain;
  int degree;
  SampleMode mode;
};

class SamplerFit : public ::testing::TestWithParam<FitCase> {};

TEST_P(SamplerFit, SamplesFollowTheirModesDensity) {
  const FitCase c = GetParam();
  const Density density(Set(c.domain, c.degree), RandomCoefficients(c.degree, 10 + c.degree),
                        c.mode);
  Sampler sampler(density.set_ptr(), 3);
  std::vector<DirectionSample<double>> samples(c.degree < 16 ? 1 << 17 : 1 << 16);
  sampler.Sample<double>(density, samples);
  EXPECT_EQ(sampler.counters().wraps, 0u);
  EXPECT_GT(PValue(density, samples, c.mode == SampleMode::kMixture), test::kChiSquareAlpha)
      << "acceptance " << density.Acceptance();
}

std::vector<FitCase> FitCases() {
  std::vector<FitCase> cases;
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree : {0, 1, 2, 4, 8, 16}) {
      for (SampleMode mode : {SampleMode::kExact, SampleMode::kMixture}) {
        cases.push_back({domain, degree, mode});
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllModes, SamplerFit, ::testing::ValuesIn(FitCases()),
                         [](const ::testing::TestParamInfo<FitCase>& info) {
                           return std::string(DomainName(info.param.domain)) + "_L" +
                                  std::to_string(info.param.degree) + "_" +
                                  SampleModeName(info.param.mode);
                         });

// The same tests must reject wrong samplers: the paper's, and mixture samples (which follow
// g / W) claimed as samples of f+ / Z+.
TEST(SamplerFit, RejectsSamplersThatAreWrong) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto c = RandomCoefficients(4, 14);
    const Density paper(Set(domain, 4), c, SampleMode::kPaper);
    EXPECT_LT(PValue(paper, Draw<double>(paper, 1 << 17, 3), false), test::kChiSquareAlpha);
    const Density mixture(Set(domain, 4), c, SampleMode::kMixture);
    EXPECT_LT(PValue(mixture, Draw<double>(mixture, 1 << 17, 3), false), test::kChiSquareAlpha);
  }
}

// The returned pdf against one computed from the polar reference basis.
template <typename T>
void CheckPDFs(SampleMode mode, double tolerance) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const int degree = 6;
    const Density density(Set(domain, degree), RandomCoefficients(degree, 20), mode);
    const auto c = density.normalized_coefficients();
    std::vector<double> y(static_cast<size_t>(BasisCount(degree)));
    for (const auto& s : Draw<T>(density, 2000, 9)) {
      EvalBasisReference<double>(domain, degree, Vector3d{s.x, s.y, s.z}, y);
      double f = 0, g = 0;
      for (size_t i = 0; i < y.size(); ++i) {
        f += c[i] * y[i];
        g += std::max(0.0, c[i] * y[i]);
      }
      const double expected = mode == SampleMode::kMixture
                                  ? g / density.NormalizedProposalMass()
                                  : std::max(f, 0.0) / density.NormalizedPositiveMass();
      ASSERT_GT(s.pdf, 0);
      ASSERT_NEAR(s.pdf, expected, tolerance * expected) << DomainName(domain);
    }
  }
}

TEST(SamplerPDF, IsTheDensityAtTheReturnedDirection) {
  CheckPDFs<double>(SampleMode::kMixture, 1e-5);
  CheckPDFs<double>(SampleMode::kExact, 1e-5);
  CheckPDFs<float>(SampleMode::kMixture, 1e-3);
  CheckPDFs<float>(SampleMode::kExact, 1e-3);
}

TEST(SamplerStreams, AreReproducibleAndDistinct) {
  const Density density(Set(Domain::kSphere, 4), RandomCoefficients(4, 1), SampleMode::kExact);
  EXPECT_TRUE(Same(Draw<double>(density, 5000, 11), Draw<double>(density, 5000, 11)));
  EXPECT_FALSE(Same(Draw<double>(density, 5000, 11), Draw<double>(density, 5000, 12)));
  // Beyond 2^32, where a 32-bit stream id would wrap.
  EXPECT_FALSE(
      Same(Draw<double>(density, 5000, 11), Draw<double>(density, 5000, 11 + (1ull << 32))));
}

// The direction-only path maps draws straight into interleaved output: the same directions
// as Sample's, on every generator.
template <typename T>
void CheckDirectionsOnly(GeneratorKind generator) {
  const Density density(Set(Domain::kSphere, 4, generator), RandomCoefficients(4, 3));
  std::vector<Vector3<T>> only(3001);
  Sampler a(density.set_ptr(), 5), b(density.set_ptr(), 5);
  a.SampleDirections<T>(density, only);
  std::vector<DirectionSample<T>> full(only.size());
  b.Sample<T>(density, full);
  for (size_t k = 0; k < only.size(); ++k) {
    ASSERT_EQ(only[k].x, full[k].x) << k;
    ASSERT_EQ(only[k].y, full[k].y) << k;
    ASSERT_EQ(only[k].z, full[k].z) << k;
  }
}

TEST(SamplerStreams, DirectionsOnlyMatchFullSamples) {
  for (GeneratorKind generator : {GeneratorKind::kCounter, GeneratorKind::kXorshiftJump}) {
    CheckDirectionsOnly<float>(generator);
    CheckDirectionsOnly<double>(generator);
  }
}

TEST(SamplerStreams, XorshiftStepAndJumpGiveIdenticalSamples) {
  const auto c = RandomCoefficients(4, 2);
  const Density step(Set(Domain::kHemisphere, 4, GeneratorKind::kXorshiftStep), c,
                     SampleMode::kExact);
  const Density jump(Set(Domain::kHemisphere, 4, GeneratorKind::kXorshiftJump), c,
                     SampleMode::kExact);
  EXPECT_TRUE(Same(Draw<double>(step, 20000, 4), Draw<double>(jump, 20000, 4)));
}

TEST(SamplerCounters, CountDrawsRejectionsAndCandidates) {
  const Density density(Set(Domain::kSphere, 4), RandomCoefficients(4, 4), SampleMode::kExact);
  Sampler sampler(density.set_ptr(), 1);
  std::vector<DirectionSample<double>> out(10000);
  sampler.Sample<double>(density, out);
  const SamplerCounters& c = sampler.counters();
  EXPECT_EQ(c.samples, 10000u);
  EXPECT_EQ(c.draws, c.samples + c.rejections);
  EXPECT_LT(c.discarded, c.samples / 10);  // evaluated past the last sample, given back
  EXPECT_GE(c.candidates, c.draws);
  // Draws per sample near W / Z+.
  EXPECT_NEAR(double(c.draws) / c.samples, 1 / density.Acceptance(), 0.1 / density.Acceptance());
}

TEST(SamplerExhaustion, WrapsFailsOrExtends) {
  const auto set = Set(Domain::kSphere, 2, GeneratorKind::kCounter, 512);
  const Density density(set, RandomCoefficients(2, 5), SampleMode::kMixture);
  Sampler wrap(set, 1);
  std::vector<DirectionSample<double>> out(20000);
  wrap.Sample<double>(density, out);
  EXPECT_GT(wrap.counters().wraps, 0u);

  SamplerOptions fail;
  fail.exhaustion = Exhaustion::kFail;
  Sampler failing(set, 1, fail);
  try {
    failing.Sample<double>(density, out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kExhausted);
    EXPECT_NE(std::string(e.what()).find("ran out"), std::string::npos) << e.what();
  }
}

// Exhausting every pool with `extend` leaves the samples exact.
TEST(SamplerExhaustion, ExtendStaysExact) {
  const auto set = Set(Domain::kHemisphere, 2, GeneratorKind::kCounter, 1024);
  SamplerOptions extend;
  extend.exhaustion = Exhaustion::kExtend;
  for (SampleMode mode : {SampleMode::kExact, SampleMode::kMixture}) {
    const Density density(set, RandomCoefficients(2, 6), mode);
    Sampler sampler(set, 1, extend);
    std::vector<DirectionSample<double>> out(1 << 16);
    sampler.Sample<double>(density, out);
    // Every draw is a stored sample or an extended one: at most the pools' samples (each
    // walked once) came from the pools, the rest were filtered on the fly.
    const SamplerCounters& n = sampler.counters();
    EXPECT_EQ(n.draws, n.samples + n.rejections);
    EXPECT_LE(n.extended, n.draws);
    EXPECT_GE(n.extended, n.draws - set->total_samples());
    EXPECT_GT(n.extended, out.size() / 2);
    EXPECT_EQ(n.wraps, 0u);
    EXPECT_GT(PValue(density, out, mode == SampleMode::kMixture), test::kChiSquareAlpha)
        << SampleModeName(mode);
  }
}

TEST(SamplerExhaustion, AnEmptyLobeCannotWrap) {
  const auto set = Set(Domain::kSphere, 3, GeneratorKind::kCounter, 1);
  bool empty = false;
  for (size_t k = 0; k < set->lobe_count(); ++k) empty = empty || set->lobe(k).samples == 0;
  ASSERT_TRUE(empty);
  const Density density(set, RandomCoefficients(3, 7), SampleMode::kMixture);
  Sampler wrap(set, 1);
  std::vector<DirectionSample<double>> out(1000);
  try {
    wrap.Sample<double>(density, out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kExhausted);
    EXPECT_NE(std::string(e.what()).find("no stored samples"), std::string::npos) << e.what();
  }
  SamplerOptions extend;
  extend.exhaustion = Exhaustion::kExtend;
  Sampler extended(set, 1, extend);
  extended.Sample<double>(density, out);
  EXPECT_GT(extended.counters().extended, 0u);
}

TEST(SamplerExhaustion, ExactModeStopsAtTheDrawLimit) {
  const Density density(Set(Domain::kSphere, 4), RandomCoefficients(4, 8), SampleMode::kExact);
  SamplerOptions options;
  options.max_draws_per_sample = 1;
  Sampler sampler(density.set_ptr(), 1, options);
  std::vector<DirectionSample<double>> out(1000);
  try {
    sampler.Sample<double>(density, out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kExhausted);
    EXPECT_NE(std::string(e.what()).find("acceptance"), std::string::npos) << e.what();
  }
}

template <class F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    return e.what();
  }
  ADD_FAILURE() << "no shs::Error";
  return "";
}

// Pruning drops small lobes from the density itself: the samples follow the pruned target
// and proposal (chi-square), the pdfs are of the pruned density, the dropped share is what
// the weights say, and a set without the dropped lobes serves it.
TEST(DensityPruning, SamplesThePrunedDensityExactly) {
  const int degree = 4;
  std::vector<double> c = RandomCoefficients(degree, 44);
  for (int i = BasisIndex(3, -3); i < BasisCount(degree); ++i) c[i] *= 0.02;  // faint bands 3, 4
  const auto full = Set(Domain::kSphere, degree);
  const std::vector<LobeMoments> moments = GetLobeMoments(Domain::kSphere, degree);
  double total = 0, dropped = 0;
  std::vector<double> pruned = c;
  std::vector<double> weight(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    weight[i] = i == 0 && c[i] < 0 ? 0
                                   : std::fabs(c[i]) * moments[i].Mass(c[i] > 0 ? Sign::kPositive
                                                                                : Sign::kNegative);
    total += weight[i];
  }
  const double prune = 0.002;
  size_t count = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    if (weight[i] > 0 && weight[i] < prune * total) {
      dropped += weight[i];
      pruned[i] = 0;
      ++count;
    }
  }
  ASSERT_GT(count, 10u);
  for (SampleMode mode : {SampleMode::kExact, SampleMode::kMixture}) {
    const Density density(full, c, mode, prune);
    EXPECT_EQ(density.pruned_lobes(), count);
    EXPECT_NEAR(density.pruned_fraction(), dropped / total, 1e-12);
    const Density reference(full, pruned, mode);
    const auto samples = Draw<double>(density, 1 << 17, 21);
    EXPECT_GT(PValue(reference, samples, mode == SampleMode::kMixture), test::kChiSquareAlpha)
        << SampleModeName(mode);
    for (size_t k = 0; k < 500; ++k) {
      const Vector3d w{samples[k].x, samples[k].y, samples[k].z};
      ASSERT_NEAR(samples[k].pdf, reference.PDF(w), 1e-9 * reference.PDF(w));
    }
  }
  // Baked without the lobes pruning drops: refused unpruned, served pruned.
  BakeOptions o;
  o.domain = Domain::kSphere;
  o.degree = degree;
  o.candidates = 1 << 12;
  for (size_t i = 0; i < c.size(); ++i) {
    if (weight[i] >= prune * total && weight[i] > 0) {
      o.lobes.push_back({static_cast<int>(i), c[i] > 0 ? Sign::kPositive : Sign::kNegative});
    }
  }
  const auto partial = SequenceSet::Bake(o);
  EXPECT_NE(MessageOf([&] { Density(partial, c); }).find("which the set did not bake"),
            std::string::npos);
  EXPECT_NO_THROW(Density(partial, c, SampleMode::kExact, prune));
  EXPECT_NE(
      MessageOf([&] { Density(full, c, SampleMode::kMixture, 1.0); }).find("prune threshold 1"),
      std::string::npos);
  EXPECT_NE(MessageOf([&] {
              Density(full, c, SampleMode::kMixture, std::nan(""));
            }).find("prune threshold nan"),
            std::string::npos);
}

TEST(DensityErrors, NameTheProblem) {
  const auto set = Set(Domain::kSphere, 2);
  std::vector<double> c(9, 0.0);
  c[0] = 1;
  EXPECT_NE(MessageOf([&] {
              Density(set, std::vector<double>(4, 1.0));
            }).find("4 coefficients given, the set's degree 2 needs 9"),
            std::string::npos);
  std::vector<double> nan = c;
  nan[5] = std::nan("");
  EXPECT_NE(MessageOf([&] { Density(set, nan); }).find("coefficient 5 is nan"), std::string::npos);
  EXPECT_NE(MessageOf([&] {
              Density(set, std::vector<double>(9, 0.0));
            }).find("all coefficients are zero"),
            std::string::npos);
  std::vector<double> negative(9, 0.0);
  negative[0] = -1;
  negative[3] = 0.1;  // f = -Y_0 + 0.1 Y_1^1 < 0 everywhere
  EXPECT_NE(MessageOf([&] { Density(set, negative); }).find("nowhere positive"), std::string::npos);
  EXPECT_NE(MessageOf([&] { Density(set, negative, SampleMode::kExact); }).find("nowhere positive"),
            std::string::npos);
  BakeOptions partial;
  partial.degree = 2;
  partial.candidates = 1000;
  partial.lobes = ParseLobeSpec("0-1", 2);
  const auto some = SequenceSet::Bake(partial);
  std::vector<double> needs = c;
  needs[BasisIndex(2, 1)] = -0.5;
  EXPECT_NE(MessageOf([&] { Density(some, needs); }).find("needs lobe Y_2^1-"), std::string::npos);
  const Density other(Set(Domain::kSphere, 2, GeneratorKind::kXorshiftJump), c);
  Sampler sampler(set, 0);
  std::vector<DirectionSample<double>> out(1);
  EXPECT_NE(MessageOf([&] { sampler.Sample<double>(other, out); }).find("another sequence set"),
            std::string::npos);
}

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
    // g = root^2 in Legendre polynomials, by a rule exact for degree 2 L.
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
    const double peak = g(1);
    for (double shift : {0.0, -1e-9, 1e-9}) {
      ZonalProfile shifted = g;
      shifted.b[0] += shift * peak;
      std::vector<double> roots;
      if (shift < 0) {
        for (double side : {-1.0, 1.0}) {
          ZonalProfile level = root;
          level.b[0] += side * std::sqrt(-shift * peak);
          for (double t : level.Roots()) roots.push_back(t);
        }
      }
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
