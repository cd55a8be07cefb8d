// The tent proposal (Proposal::kTent, mixture mode): its samples follow its own pdf
// (chi-square, through Sample and through SampleParallel in many blocks, which must agree bit
// for bit and repeat no sample), each sample's pdf is what PDF reports there, the pdf
// integrates to 1 and passes through f+ at the nodes; and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sampling.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/lobe_id.h"
#include "shs/sampler.h"
#include "shs/sequence.h"
#include "shs/stats.h"
#include "support.h"

namespace shs {
namespace {

// Only lobe Y_0^0+, whose candidates the tent's draws take as uniforms: enough for 2^20
// samples without reuse.
std::shared_ptr<const SequenceSet> UniformSet(Domain domain, int degree) {
  BakeOptions o;
  o.domain = domain;
  o.degree = degree;
  o.candidates = (1 << 20) + (1 << 16);
  o.lobes = {LobeId{0, Sign::kPositive}};
  o.seed = 11;
  return SequenceSet::Bake(o);
}

// A mostly positive random vector, negative in places.
std::vector<double> Coefficients(int degree, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)));
  for (size_t i = 0; i < c.size(); ++i) {
    const int l = BasisDegree(static_cast<int>(i));
    c[i] = 0.6 * normal(rng) / (1 + l);
  }
  c[0] = 1;
  return c;
}

class TentTest : public ::testing::TestWithParam<std::tuple<Domain, int>> {};

TEST_P(TentTest, SamplesFollowTheTentsPdf) {
  const auto [domain, degree] = GetParam();
  const auto set = UniformSet(domain, degree);
  const Density density(set, Coefficients(degree, 40 + degree), SampleMode::kMixture, 0,
                        Proposal::kTent);
  ASSERT_EQ(density.proposal(), Proposal::kTent);
  const auto samples = test::Draw<double>(density, size_t{1} << 20, 3);
  EXPECT_GT(test::PValue(density, samples, true), 1e-4);
  EXPECT_EQ(test::Repeats(samples), 0u);
  for (size_t k = 0; k < samples.size(); k += 997) {
    const auto& s = samples[k];
    const double pdf = density.PDF({s.x, s.y, s.z});
    ASSERT_NEAR(s.pdf, pdf, 1e-12 * pdf) << "sample " << k;
    if (domain == Domain::kHemisphere) {
      ASSERT_GE(s.z, 0) << "sample " << k;
    }
  }
}

// SampleParallel in blocks of 4096 draws on 2 threads: the samples of Sample, bit for bit,
// in float, and those fit the pdf too.
TEST_P(TentTest, ParallelBlocksGiveTheSameSamples) {
  const auto [domain, degree] = GetParam();
  const auto set = UniformSet(domain, degree);
  const Density density(set, Coefficients(degree, 50 + degree), SampleMode::kMixture, 0,
                        Proposal::kTent);
  constexpr size_t kCount = size_t{1} << 18;
  const auto serial = test::Draw<float>(density, kCount, 8);
  std::vector<DirectionSample<float>> parallel(kCount);
  SampleParallelOptions o;
  o.stream = 8;
  o.threads = 2;
  o.block = 4096;
  SampleParallel<float>(density, parallel, o);
  EXPECT_TRUE(test::Same(serial, parallel));
  EXPECT_EQ(test::Repeats(parallel), 0u);
  EXPECT_GT(test::PValue(density, parallel, true), 1e-4);
}

// Partitions of one stream, as a renderer's tiles take them: three consumers whose samples,
// together, never repeat and fit the tent's pdf.
TEST_P(TentTest, PartitionsNeverShareASample) {
  const auto [domain, degree] = GetParam();
  const auto set = UniformSet(domain, degree);
  const Density density(set, Coefficients(degree, 80 + degree), SampleMode::kMixture, 0,
                        Proposal::kTent);
  const auto all = test::DrawPartitions<double>(density, 3, size_t{1} << 17, 9);
  EXPECT_EQ(test::Repeats(all), 0u);
  EXPECT_GT(test::PValue(density, all, true), 1e-4);
}

// The pdf integrates to 1 (midpoint rule in (z, phi), where solid angle is dz dphi), and
// g = f+ at every node (z on R + 1 rings, phi at 2R azimuths).
TEST_P(TentTest, PdfIntegratesToOneAndInterpolatesTheNodes) {
  const auto [domain, degree] = GetParam();
  const auto set = UniformSet(domain, degree);
  const Density density(set, Coefficients(degree, 60 + degree), SampleMode::kMixture, 0,
                        Proposal::kTent);
  const bool hemisphere = domain == Domain::kHemisphere;
  const double z0 = hemisphere ? 0 : -1;
  constexpr int kSteps = 1200;
  double integral = 0;
  for (int a = 0; a < kSteps; ++a) {
    const double z = z0 + (1 - z0) * (a + 0.5) / kSteps, r = std::sqrt(1 - z * z);
    for (int b = 0; b < kSteps; ++b) {
      const double phi = 2 * M_PI * (b + 0.5) / kSteps;
      integral += density.PDF({r * std::cos(phi), r * std::sin(phi), z});
    }
  }
  integral *= (1 - z0) * 2 * M_PI / (double(kSteps) * kSteps);
  EXPECT_NEAR(integral, 1, 2e-4);
  const int rings = std::max(10, static_cast<int>(std::ceil(1.25 * (degree + 1))));
  for (int i = 0; i <= rings; ++i) {
    const double z = 1 - (1 - z0) * i / rings, r = std::sqrt(std::max(0.0, 1 - z * z));
    for (int j = 0; j < 2 * rings; j += 3) {
      const double phi = M_PI * j / rings;
      const Vector3d w{r * std::cos(phi), r * std::sin(phi), z};
      const double f = std::max(density.Evaluate(w), 0.0);
      ASSERT_NEAR(density.EvaluateProposal(w), f, 1e-9 * (1 + f)) << "node " << i << ", " << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DomainsAndDegrees, TentTest,
                         ::testing::Combine(::testing::Values(Domain::kSphere, Domain::kHemisphere),
                                            ::testing::Values(1, 4, 8, 16)));

// The ring count R as a knob: the grid it builds (f+ at its nodes, its pdf a density), the
// samples following it, and the default where none is given.
TEST(Tent, RingCountIsAKnob) {
  const auto set = UniformSet(Domain::kSphere, 8);
  const auto c = Coefficients(8, 70);
  EXPECT_EQ(Density(set, c, SampleMode::kMixture, 0, Proposal::kTent).tent_rings(), 12);
  BakeOptions all;
  all.degree = 8;
  all.candidates = 64;
  EXPECT_EQ(Density(SequenceSet::Bake(all), c).tent_rings(), 0);
  for (int rings : {3, 9, 36}) {
    DensityOptions o;
    o.proposal = Proposal::kTent;
    o.tent_rings = rings;
    const Density density(set, c, o);
    EXPECT_EQ(density.tent_rings(), rings);
    // g = f+ at the nodes of this R, and (for R > 3) not at the default grid's off-nodes.
    for (int i = 0; i <= rings; i += 2) {
      const double z = 1 - 2.0 * i / rings, r = std::sqrt(std::max(0.0, 1 - z * z));
      for (int j = 0; j < 2 * rings; j += 5) {
        const double phi = M_PI * j / rings;
        const Vector3d w{r * std::cos(phi), r * std::sin(phi), z};
        const double f = std::max(density.Evaluate(w), 0.0);
        ASSERT_NEAR(density.EvaluateProposal(w), f, 1e-9 * (1 + f)) << rings << ": " << i;
      }
    }
    const auto samples = test::Draw<double>(density, size_t{1} << 18, 4);
    EXPECT_GT(test::PValue(density, samples, true), 1e-4) << "R = " << rings;
    EXPECT_EQ(test::Repeats(samples), 0u);
  }
}

// kAuto in mixture mode takes the tent where its setup is paid back, in variance and in its
// cheaper pdf: many samples of a vector whose lobes carry more mass than f+ (W > Z+); the lobes
// for one sample, for a few samples of a constant (W = Z+: no variance to win), when the set
// lacks Y_0^0+, or when the cost model prices the tent's setup out; never in exact mode.
TEST(Tent, AutoPicksItWhereItPays) {
  BakeOptions o;
  o.degree = 8;
  o.candidates = 1 << 10;
  const auto set = SequenceSet::Bake(o);
  const std::vector<double> c = Coefficients(8, 5);
  const auto chosen = [&](const std::vector<double>& v, SampleMode mode, double samples,
                          const std::shared_ptr<const SequenceSet>& s) {
    return Density(s, v, DensityOptions{mode, 0, Proposal::kAuto, samples}).proposal();
  };
  const double excess = 1 / Density(set, c).EstimatedAcceptance();  // W / int f: 3.3
  ASSERT_GT(excess, 2.5);
  EXPECT_EQ(chosen(c, SampleMode::kMixture, 65536, set), Proposal::kTent);
  EXPECT_EQ(chosen(c, SampleMode::kMixture, 1, set), Proposal::kLobes);
  // Exact mode has its own grid proposal, the bound (bound_test.cpp).
  EXPECT_EQ(chosen(c, SampleMode::kExact, 65536, set), Proposal::kBound);
  std::vector<double> constant(c.size(), 0.0);
  constant[0] = 1;
  EXPECT_EQ(chosen(constant, SampleMode::kMixture, 16, set), Proposal::kLobes);
  // At 128 samples the lobes' excess mass decides: not so for the constant.
  EXPECT_EQ(chosen(c, SampleMode::kMixture, 128, set), Proposal::kTent);
  EXPECT_EQ(chosen(constant, SampleMode::kMixture, 128, set), Proposal::kLobes);
  // A caller whose vector and samples cost 1 ms (a renderer tracing them) wants the lower
  // variance even for one sample, where there is variance to win.
  const auto with_caller = [&](const std::vector<double>& v, double samples, double caller_ns) {
    return Density(set, v,
                   DensityOptions{SampleMode::kMixture, 0, Proposal::kAuto, samples, 0, caller_ns})
        .proposal();
  };
  EXPECT_EQ(with_caller(c, 1, 1e6), Proposal::kTent);
  EXPECT_EQ(with_caller(constant, 1, 1e6), Proposal::kLobes);
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      with_caller(c, 1, bad);
      ADD_FAILURE() << "accepted caller_ns " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("caller cost"), std::string::npos) << e.what();
    }
  }
  // A set without Y_0^0+, and a vector that needs no Y_0^0+ (c_0 < 0).
  o.lobes = AllLobes(8);
  o.lobes.erase(o.lobes.begin());  // Y_0^0+
  const auto no_uniform = SequenceSet::Bake(o);
  std::vector<double> negative_mean = c;
  negative_mean[0] = -0.1;
  negative_mean[2] = 1;  // Y_1^0: positive around +z
  EXPECT_EQ(chosen(negative_mean, SampleMode::kMixture, 65536, set), Proposal::kTent);
  EXPECT_EQ(chosen(negative_mean, SampleMode::kMixture, 65536, no_uniform), Proposal::kLobes);
  // The tent priced out by the cost model (a calibration's JSON could say so).
  const ProposalCosts saved = GetProposalCosts();
  ProposalCosts costly = saved;
  costly.tent_setup_ns = 1e9;
  SetProposalCosts(costly);
  EXPECT_EQ(chosen(c, SampleMode::kMixture, 65536, set), Proposal::kLobes);
  SetProposalCosts(saved);
}

TEST(Tent, ErrorsNameWhatIsWrong) {
  const auto set = UniformSet(Domain::kSphere, 4);
  const auto c = Coefficients(4, 1);
  for (SampleMode mode : {SampleMode::kExact, SampleMode::kPaper}) {
    test::ExpectError(ErrorCode::kUnsupported, "mixture-mode",
                      [&] { (void)Density(set, c, mode, 0, Proposal::kTent); });
  }
  BakeOptions o;
  o.degree = 2;
  o.candidates = 64;
  o.lobes = {LobeId{1, Sign::kPositive}};
  test::ExpectError(ErrorCode::kInvalidArgument, "Y_0^0+", [&] {
    (void)Density(SequenceSet::Bake(o), Coefficients(2, 2), SampleMode::kMixture, 0,
                  Proposal::kTent);
  });
  // A ring count out of range, or given to another proposal.
  for (const auto& [proposal, rings, says] :
       {std::tuple{Proposal::kTent, 1, "tent_rings 1 is outside"},
        std::tuple{Proposal::kTent, 1025, "tent_rings 1025 is outside"},
        std::tuple{Proposal::kTent, -3, "tent_rings -3 is outside"},
        std::tuple{Proposal::kLobes, 12, "tent_rings 12 given for the lobes proposal"}}) {
    DensityOptions opts;
    opts.proposal = proposal;
    opts.tent_rings = rings;
    test::ExpectError(ErrorCode::kInvalidArgument, says, [&] { (void)Density(set, c, opts); });
  }
}

}  // namespace
}  // namespace shs
