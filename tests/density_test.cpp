// Densities: pruning (the samples and pdfs of the pruned density, the sets that serve it) and
// the errors that name a bad coefficient vector or set.
#include "shs/density.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "peers/densities.h"
#include "sampler_sets.h"
#include "sampling.h"
#include "shs/basis.h"
#include "shs/error.h"
#include "shs/sampler.h"
#include "support.h"

namespace shs {
namespace {

using peers::RandomCoefficients;  // mostly positive, negative in part from degree 1 on
using test::Draw;
using test::PValue;
using test::Set;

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

}  // namespace
}  // namespace shs

namespace shs {
namespace {

// The batch entry of this mode's pdf.
std::vector<double> BatchPDF(const Density& density, const test::SoA<double>& w) {
  std::vector<double> pdf(w.x.size());
  if (density.mode() == SampleMode::kExact) {
    density.TargetPDF(w.x, w.y, w.z, pdf);
  } else {
    density.ProposalPDF(w.x, w.y, w.z, pdf);
  }
  return pdf;
}

// One density's per-direction entries against its batch pdf and against the basis.
void CheckOneDirection(Domain domain, int degree, SampleMode mode, Proposal proposal) {
  const auto set = Set(domain, degree, GeneratorKind::kCounter, 1 << 10);
  const std::vector<double> c = RandomCoefficients(degree, 60 + degree);
  double magnitude = 0;
  for (double v : c) magnitude += std::fabs(v);
  const auto w = test::TestDirections(domain, 40, 61);
  const test::SoA<double> soa(w);
  DensityOptions options;
  options.mode = mode;
  options.proposal = proposal;
  const Density density(set, c, options);
  const std::vector<double> pdf = BatchPDF(density, soa);
  const double scale =
      1 / std::min(density.NormalizedPositiveMass(), density.NormalizedProposalMass());
  std::vector<double> y(c.size());
  for (size_t k = 0; k < w.size(); ++k) {
    ASSERT_NEAR(density.PDF(w[k]), pdf[k], 1e-13 * magnitude * scale) << "direction " << k;
    // f (the order series) and the lobes' g (their table) against the basis.
    EvalBasis<double>(domain, degree, w[k], y);
    double f = 0, g = 0;
    for (size_t i = 0; i < c.size(); ++i) {
      f += c[i] * y[i];
      g += std::max(c[i] * y[i], 0.0);
    }
    ASSERT_NEAR(density.Evaluate(w[k]), f, 1e-13 * magnitude) << "direction " << k;
    if (proposal == Proposal::kLobes) {
      ASSERT_NEAR(density.EvaluateProposal(w[k]), g, 1e-13 * magnitude) << "direction " << k;
    }
  }
}

// The per-direction entries against the batch ones, before and after the density builds its
// one-direction tables (on the eighth call; simd/series.h),
// for every proposal whose f or g they serve, in both domains and past the tables' largest
// degree: within 1e-13 of the magnitudes involved.
TEST(DensityOneDirection, MatchesTheBatchBeforeAndAfterItsTables) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree : {0, 1, 2, 3, 5, 8, 16, 17}) {
      for (SampleMode mode : {SampleMode::kExact, SampleMode::kMixture}) {
        SCOPED_TRACE(std::string(DomainName(domain)) + " degree " + std::to_string(degree) + " " +
                     SampleModeName(mode));
        CheckOneDirection(domain, degree, mode, Proposal::kLobes);
        if (mode == SampleMode::kMixture) CheckOneDirection(domain, degree, mode, Proposal::kTent);
      }
    }
  }
}

// Threads that meet a fresh density together build its tables once, and every one of them
// reads the values the batch gives.
TEST(DensityOneDirection, ThreadsShareOneTable) {
  const int degree = 6;
  const auto set = Set(Domain::kSphere, degree, GeneratorKind::kCounter, 1 << 10);
  const std::vector<double> c = RandomCoefficients(degree, 70);
  const auto w = test::TestDirections(Domain::kSphere, 64, 71);
  const test::SoA<double> soa(w);
  for (SampleMode mode : {SampleMode::kExact, SampleMode::kMixture}) {
    const Density density(set, c, mode);
    const std::vector<double> pdf = BatchPDF(density, soa);
    const Density shared(set, c, mode);
    std::vector<double> worst(4, 0.0);
    std::vector<std::thread> threads;
    for (size_t t = 0; t < worst.size(); ++t) {
      threads.emplace_back([&, t] {
        for (int round = 0; round < 20; ++round) {
          for (size_t k = 0; k < w.size(); ++k) {
            worst[t] = std::max(worst[t], std::fabs(shared.PDF(w[k]) - pdf[k]) / pdf[k]);
          }
        }
      });
    }
    for (auto& thread : threads) thread.join();
    for (double e : worst) EXPECT_LE(e, 1e-12) << SampleModeName(mode);
  }
}

}  // namespace
}  // namespace shs
