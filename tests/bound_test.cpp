// The bound proposal (Proposal::kBound, exact mode): its cells' bounds hold at random directions
// for lobes, random vectors, a real probe and a renderer's product, L = 1 .. 64, and a halved
// margin breaks them; the second polar derivatives its margin needs are right; its samples fit
// f+ / Z+ through Sample and SampleParallel in many blocks (bit for bit alike, no repeats), in
// float and double, on both domains, and through partitions of a stream; and its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "proposal/bound_grid.h"
#include "proposal/ring_synthesis.h"
#include "sampling.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/image.h"
#include "shs/lobe_id.h"
#include "shs/project.h"
#include "shs/sampler.h"
#include "shs/sequence.h"
#include "simd/basis.h"
#include "support.h"

namespace shs {
namespace {

using detail::BoundCells;

// Only lobe Y_0^0+, whose candidates the bound's draws take as uniforms.
std::shared_ptr<const SequenceSet> UniformSet(Domain domain, int degree, uint64_t candidates) {
  BakeOptions o;
  o.domain = domain;
  o.degree = degree;
  o.candidates = candidates;
  o.lobes = {LobeId{0, Sign::kPositive}};
  o.seed = 13;
  return SequenceSet::Bake(o);
}

// Luminance of a real map, projected at `degree`; with `lobe`, times a glossy lobe
// max(0, n . w)^8 about an oblique normal first: the product a renderer samples.
std::vector<double> Probe(Domain domain, int degree, bool lobe) {
  static const Image image =
      LoadImage("/usr/share/blender/datafiles/studiolights/world/forest.exr");
  constexpr int kWidth = 256, kHeight = 128;
  const std::vector<float> luminance = ImageChannel(image, Channel::kLuminance);
  std::vector<float> map(static_cast<size_t>(kWidth) * kHeight);
  const Vector3d n = peers::ObliqueAxis();
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int sx = x * image.width / kWidth, sy = y * image.height / kHeight;
      double value = luminance[static_cast<size_t>(sy) * image.width + sx];
      if (lobe) {
        const double t = std::numbers::pi * (y + 0.5) / kHeight;
        const double p = 2 * std::numbers::pi * (x + 0.5) / kWidth;
        const double c =
            n.x * std::sin(t) * std::cos(p) + n.y * std::sin(t) * std::sin(p) + n.z * std::cos(t);
        value *= std::pow(std::max(c, 0.0), 8);
      }
      map[static_cast<size_t>(y) * kWidth + x] = static_cast<float>(value);
    }
  }
  return ProjectEquirect(domain, degree, kWidth, kHeight, map);
}

struct Family {
  const char* name;
  std::vector<double> coeffs;
};

std::vector<Family> Families(Domain domain, int degree) {
  const Vector3d axis = peers::ObliqueAxis();
  return {{"kernel lobe", peers::KernelLobe(degree, axis)},
          {"heat lobe", peers::HeatLobe(degree, 2.5 * std::max(degree, 1), axis)},
          {"random vector", peers::RandomCoefficients(degree, 17 + degree)},
          {"forest probe", Probe(domain, degree, false)},
          {"forest x glossy lobe", Probe(domain, degree, true)}};
}

// The rings of cells at the degrees tested: the default up to L = 16, then twice the fewest the
// margin allows (the default's 2.7 M cells at L = 64 would only slow the test).
int Rings(int degree) {
  return degree <= 16 ? detail::DefaultBoundRings(degree) : 2 * detail::MinBoundRings(degree);
}

struct Violations {
  size_t above = 0, below = 0;  // f > B, f < S
};

// f at n random directions of the domain (fixed seed), against the bounds of the cell each lies
// in, found as the sampler places draws: the ring by the rings' uniforms, the azimuth by phi.
Violations Check(Domain domain, int degree, const std::vector<double>& c, const BoundCells& cells,
                 size_t n, uint64_t seed) {
  const bool hemisphere = domain == Domain::kHemisphere;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  constexpr size_t kChunk = 4096;
  std::vector<double> x(kChunk), y(kChunk), z(kChunk), f(kChunk), g(kChunk);
  std::vector<size_t> cell(kChunk);
  const auto p = static_cast<size_t>(cells.azimuths);
  Violations v;
  for (size_t done = 0; done < n; done += kChunk) {
    const size_t m = std::min(kChunk, n - done);
    for (size_t k = 0; k < m; ++k) {
      const double u = uniform(rng), a = uniform(rng);
      const auto ring = static_cast<size_t>(
          std::upper_bound(cells.u.begin() + 1, cells.u.end() - 1, u) - (cells.u.begin() + 1));
      const auto j = std::min(static_cast<size_t>(a * static_cast<double>(p)), p - 1);
      z[k] = hemisphere ? 1 - u : 1 - 2 * u;
      const double r = std::sqrt(std::max(0.0, 1 - z[k] * z[k])), phi = 2 * std::numbers::pi * a;
      x[k] = r * std::cos(phi);
      y[k] = r * std::sin(phi);
      cell[k] = ring * p + j;
    }
    simd::EvalDensityProposal<double>(hemisphere, degree, c.data(), m, x.data(), y.data(), z.data(),
                                      f.data(), g.data());
    for (size_t k = 0; k < m; ++k) {
      v.above += f[k] > cells.upper[cell[k]];
      v.below += f[k] < cells.lower[cell[k]];
    }
  }
  return v;
}

// 10^7 directions per density up to L = 16, 10^6 at 32 and 64 (where one f costs 0.3-1 us).
size_t Directions(int degree) { return degree <= 16 ? 10'000'000 : 1'000'000; }

class BoundTest : public ::testing::TestWithParam<std::tuple<Domain, int>> {};

TEST_P(BoundTest, NoDirectionLeavesItsCellsBounds) {
  const auto [domain, degree] = GetParam();
  for (const Family& family : Families(domain, degree)) {
    const BoundCells cells = detail::MakeBoundCells(domain, degree, Rings(degree), family.coeffs);
    const Violations v = Check(domain, degree, family.coeffs, cells, Directions(degree), 5);
    EXPECT_EQ(v.above, 0u) << family.name;
    EXPECT_EQ(v.below, 0u) << family.name;
  }
}

INSTANTIATE_TEST_SUITE_P(DomainsAndDegrees, BoundTest,
                         ::testing::Combine(::testing::Values(Domain::kSphere, Domain::kHemisphere),
                                            ::testing::Values(1, 2, 4, 8, 16, 32, 64)));

// The margin is not slack: halved, the bounds break at some of these directions for the sharp
// lobes (whose peaks between nodes the second-derivative term covers), at every degree from 4.
TEST(Bound, HalvedMarginFails) {
  for (int degree : {4, 8, 16}) {
    for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
      size_t broken = 0;
      for (const Family& family : Families(domain, degree)) {
        const BoundCells cells =
            detail::MakeBoundCells(domain, degree, Rings(degree), family.coeffs, 0.5);
        const Violations v = Check(domain, degree, family.coeffs, cells, 2'000'000, 5);
        broken += v.above + v.below;
      }
      EXPECT_GT(broken, 0u) << DomainName(domain) << ", L = " << degree;
    }
  }
}

// The ring table of d^2/dt^2 against central differences of the basis along a meridian, both
// domains (the hemisphere's t is that of cos t = 2z - 1).
TEST(Bound, PolarSecondDerivativesMatchDifferences) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const bool hemisphere = domain == Domain::kHemisphere;
    for (int degree : {1, 5, 12}) {
      std::vector<double> u, phi = {0.3, 1.9, 4.4};
      for (double t : {0.2, 0.9, 1.6, 2.5, 3.0}) u.push_back(0.5 * (1 - std::cos(t)));
      const detail::RingSynthesis table(domain, degree, u, phi,
                                        detail::RingRows::kPolarSecondDerivative);
      const std::vector<double> c = peers::RandomCoefficients(degree, 3 + degree);
      std::vector<double> out(u.size() * phi.size());
      table.Evaluate(c, out);
      const auto f = [&](double t, double p) {
        const double z = hemisphere ? 0.5 * (1 + std::cos(t)) : std::cos(t);
        const double r = std::sqrt(1 - z * z);
        double value, g;
        simd::EvalDensityProposalScalar<double>(hemisphere, degree, c.data(), r * std::cos(p),
                                                r * std::sin(p), z, &value, &g);
        return value;
      };
      constexpr double kStep = 1e-4;
      for (size_t i = 0; i < u.size(); ++i) {
        const double t = std::acos(1 - 2 * u[i]);
        for (size_t j = 0; j < phi.size(); ++j) {
          const double d2 =
              (f(t + kStep, phi[j]) - 2 * f(t, phi[j]) + f(t - kStep, phi[j])) / (kStep * kStep);
          EXPECT_NEAR(out[i * phi.size() + j], d2, 2e-5 * (1 + std::fabs(d2)))
              << DomainName(domain) << " L = " << degree << " t = " << t;
        }
      }
    }
  }
}

class BoundSamplerTest : public ::testing::TestWithParam<std::tuple<Domain, int>> {};

// Exact mode's samples through Sample (double and float), and SampleParallel in blocks of
// 4096 draws on 2 threads: f+ / Z+ by chi-square, each sample's pdf PDF's, no repeats, the
// parallel samples Sample's bit for bit, directions alone the same directions.
TEST_P(BoundSamplerTest, SamplesFollowTheTarget) {
  const auto [domain, degree] = GetParam();
  const auto set = UniformSet(domain, degree, (size_t{1} << 21) + (1 << 18));
  const std::vector<double> c = degree >= 8
                                    ? peers::HeatLobe(degree, 2.5 * degree, peers::ObliqueAxis())
                                    : peers::RandomCoefficients(degree, 40 + degree);
  const Density density(set, c, SampleMode::kExact, 0, Proposal::kBound);
  ASSERT_EQ(density.proposal(), Proposal::kBound);
  EXPECT_GT(density.Acceptance(), 0.5);
  constexpr size_t kCount = size_t{1} << 20;
  const auto samples = test::Draw<double>(density, kCount, 3);
  EXPECT_GT(test::PValue(density, samples, false), test::kChiSquareAlpha);
  EXPECT_EQ(test::Repeats(samples), 0u);
  for (size_t k = 0; k < samples.size(); k += 997) {
    const auto& s = samples[k];
    const double pdf = density.PDF({s.x, s.y, s.z});
    ASSERT_NEAR(s.pdf, pdf, 1e-12 * pdf) << "sample " << k;
    ASSERT_GT(s.pdf, 0) << "sample " << k;
    if (domain == Domain::kHemisphere) {
      ASSERT_GE(s.z, 0) << "sample " << k;
    }
  }
  const auto serial = test::Draw<float>(density, kCount, 8);
  EXPECT_GT(test::PValue(density, serial, false), test::kChiSquareAlpha);
  std::vector<DirectionSample<float>> parallel(kCount);
  SampleParallelOptions o;
  o.stream = 8;
  o.threads = 2;
  o.block = 4096;
  SampleParallel<float>(density, parallel, o);
  EXPECT_TRUE(test::Same(serial, parallel));
  EXPECT_EQ(test::Repeats(parallel), 0u);
  // Directions alone skip f where the squeeze accepts, and must accept the same draws.
  Sampler sampler(set, 8);
  std::vector<Vector3f> directions(kCount);
  sampler.SampleDirections<float>(density, directions);
  size_t differ = 0;
  for (size_t k = 0; k < kCount; ++k) {
    differ += directions[k].x != serial[k].x || directions[k].y != serial[k].y ||
              directions[k].z != serial[k].z;
  }
  EXPECT_EQ(differ, 0u);
}

// Partitions of one stream, as a renderer's tiles take them: three consumers whose samples,
// together, never repeat and fit f+ / Z+.
TEST_P(BoundSamplerTest, PartitionsNeverShareASample) {
  const auto [domain, degree] = GetParam();
  const auto set = UniformSet(domain, degree, (size_t{1} << 21) + (1 << 18));
  const Density density(set, peers::RandomCoefficients(degree, 60 + degree), SampleMode::kExact, 0,
                        Proposal::kBound);
  const auto all = test::DrawPartitions<double>(density, 3, size_t{1} << 17, 9);
  EXPECT_EQ(test::Repeats(all), 0u);
  EXPECT_GT(test::PValue(density, all, false), test::kChiSquareAlpha);
}

// L = 32: the default grid's 12 (L + 1) rings and f's two-vector kernel (from L = 24).
INSTANTIATE_TEST_SUITE_P(DomainsAndDegrees, BoundSamplerTest,
                         ::testing::Combine(::testing::Values(Domain::kSphere, Domain::kHemisphere),
                                            ::testing::Values(2, 8, 16, 32)));

// kAuto in exact mode takes the bound where its setup is paid back: many samples of a sharp lobe
// (the signed lobes accept 9% at L = 8); the lobes for a few samples, in mixture mode, without
// Y_0^0+ in the set, or when the cost model prices the bound's setup out.
TEST(Bound, AutoPicksItWhereItPays) {
  BakeOptions o;
  o.degree = 8;
  o.candidates = 1 << 10;
  const auto set = SequenceSet::Bake(o);
  const std::vector<double> lobe = peers::KernelLobe(8, peers::ObliqueAxis());
  const auto chosen = [&](SampleMode mode, double samples,
                          const std::shared_ptr<const SequenceSet>& s,
                          const std::vector<double>& v) {
    return Density(s, v, DensityOptions{mode, 0, Proposal::kAuto, samples}).proposal();
  };
  EXPECT_EQ(chosen(SampleMode::kExact, 65536, set, lobe), Proposal::kBound);
  EXPECT_EQ(chosen(SampleMode::kExact, 16, set, lobe), Proposal::kLobes);
  EXPECT_NE(chosen(SampleMode::kMixture, 65536, set, lobe), Proposal::kBound);
  // Without Y_0^0+ (and a vector that needs no Y_0^0+: c_0 = 0).
  std::vector<double> no_mean = lobe;
  no_mean[0] = 0;
  EXPECT_EQ(chosen(SampleMode::kExact, 65536, set, no_mean), Proposal::kBound);
  o.lobes = AllLobes(8);
  o.lobes.erase(o.lobes.begin());  // Y_0^0+
  EXPECT_EQ(chosen(SampleMode::kExact, 65536, SequenceSet::Bake(o), no_mean), Proposal::kLobes);
  const ProposalCosts saved = GetProposalCosts();
  ProposalCosts costly = saved;
  costly.bound_setup_ns = 1e9;
  SetProposalCosts(costly);
  EXPECT_EQ(chosen(SampleMode::kExact, 65536, set, lobe), Proposal::kLobes);
  SetProposalCosts(saved);
}

TEST(Bound, ErrorsNameWhatIsWrong) {
  const auto set = UniformSet(Domain::kSphere, 4, 64);
  const auto c = peers::RandomCoefficients(4, 1);
  for (SampleMode mode : {SampleMode::kMixture, SampleMode::kPaper}) {
    test::ExpectError(ErrorCode::kUnsupported, "exact-mode",
                      [&] { (void)Density(set, c, mode, 0, Proposal::kBound); });
  }
  BakeOptions o;
  o.degree = 2;
  o.candidates = 64;
  o.lobes = {LobeId{1, Sign::kPositive}};
  test::ExpectError(ErrorCode::kInvalidArgument, "Y_0^0+", [&] {
    (void)Density(SequenceSet::Bake(o), peers::RandomCoefficients(2, 2), SampleMode::kExact, 0,
                  Proposal::kBound);
  });
  for (const auto& [proposal, rings, says] :
       {std::tuple{Proposal::kBound, 12, "bound_rings 12 is outside [13, 1448] for degree 4"},
        std::tuple{Proposal::kBound, 1449, "bound_rings 1449 is outside"},
        std::tuple{Proposal::kBound, -2, "bound_rings -2 is outside"},
        std::tuple{Proposal::kLobes, 40, "bound_rings 40 given for the lobes proposal"}}) {
    DensityOptions opts;
    opts.mode = SampleMode::kExact;
    opts.proposal = proposal;
    opts.bound_rings = rings;
    test::ExpectError(ErrorCode::kInvalidArgument, says, [&] { (void)Density(set, c, opts); });
  }
  DensityOptions opts;
  opts.mode = SampleMode::kExact;
  opts.proposal = Proposal::kBound;
  opts.bound_rings = 40;
  EXPECT_EQ(Density(set, c, opts).bound_rings(), 40);
  // Above degree 64 the bound is refused by name, and auto never takes it.
  const auto high = UniformSet(Domain::kSphere, 65, 64);
  std::vector<double> constant(static_cast<size_t>(BasisCount(65)), 0.0);
  constant[0] = 1;
  test::ExpectError(ErrorCode::kUnsupported, "goes up to degree 64, not 65", [&] {
    (void)Density(high, constant, SampleMode::kExact, 0, Proposal::kBound);
  });
  EXPECT_NE(Density(high, constant, SampleMode::kExact, 0, Proposal::kAuto, 1e9).proposal(),
            Proposal::kBound);
}

}  // namespace
}  // namespace shs
