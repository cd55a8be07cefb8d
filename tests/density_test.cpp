// Densities: pruning (the samples and pdfs of the pruned density, the sets that serve it) and
// the errors that name a bad coefficient vector or set.
#include "shs/density.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "sampler_sets.h"
#include "sampling.h"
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
