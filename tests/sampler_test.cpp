// Samplers: chi-square goodness of fit in every domain, degree and mode (engine/DESIGN.md
// section 6), true pdfs, reproducible streams, counters, exhaustion policies.
#include "shs/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "sampler_sets.h"
#include "sampling.h"
#include "shs/error.h"
#include "shs/stats.h"
#include "support.h"

namespace shs {
namespace {

using peers::RandomCoefficients;  // mostly positive, negative in part from degree 1 on
using test::Draw;
using test::PValue;
using test::Same;
using test::Set;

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

// Directions and pdfs in arrays of their own: the record overload's samples, in every mode
// and proposal family, float and double, and a length mismatch is an error naming both.
template <typename T>
void CheckSplitOutput(SampleMode mode, Proposal proposal) {
  DensityOptions options;
  options.mode = mode;
  options.proposal = proposal;
  const Density density(Set(Domain::kSphere, 4), RandomCoefficients(4, 3), options);
  std::vector<Vector3<T>> directions(3001);
  std::vector<T> pdfs(directions.size());
  std::vector<DirectionSample<T>> full(directions.size());
  Sampler a(density.set_ptr(), 5), b(density.set_ptr(), 5);
  a.Sample<T>(density, std::span(directions).first(1000), std::span(pdfs).first(1000));
  a.Sample<T>(density, std::span(directions).subspan(1000), std::span(pdfs).subspan(1000));
  b.Sample<T>(density, full);
  for (size_t k = 0; k < full.size(); ++k) {
    ASSERT_EQ(directions[k].x, full[k].x) << k;
    ASSERT_EQ(directions[k].y, full[k].y) << k;
    ASSERT_EQ(directions[k].z, full[k].z) << k;
    ASSERT_EQ(pdfs[k], full[k].pdf) << k;
  }
  EXPECT_EQ(a.counters().samples, b.counters().samples);
  EXPECT_EQ(a.counters().draws, b.counters().draws);
}

TEST(SamplerStreams, SplitOutputMatchesRecords) {
  for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact, SampleMode::kPaper}) {
    CheckSplitOutput<float>(mode, Proposal::kLobes);
    CheckSplitOutput<double>(mode, Proposal::kLobes);
  }
  CheckSplitOutput<float>(SampleMode::kMixture, Proposal::kTent);
  CheckSplitOutput<float>(SampleMode::kExact, Proposal::kBound);
  const Density density(Set(Domain::kSphere, 4), RandomCoefficients(4, 3));
  std::vector<Vector3f> directions(10);
  std::vector<float> pdfs(9);
  Sampler sampler(density.set_ptr(), 5);
  test::ExpectError(ErrorCode::kInvalidArgument, "10 directions but 9 pdfs",
                    [&] { sampler.Sample<float>(density, directions, pdfs); });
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

}  // namespace
}  // namespace shs
