// The kernel-mixture proposal in the engine (Proposal::kKernels): the per-degree
// tables reproduce every density (A a = c), a set stores the kernel lobe (format version 2),
// and the sampler's exact and mixture modes draw f+ / Z+ and g / W by chi-square (engine/DESIGN.md
// section 6) at L = 4, 8, 16, 24 on a sharp oblique lobe and on densities negative somewhere,
// with pdfs equal to the independently computed densities.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

#include "peers/densities.h"
#include "proposal/kernel_grid.h"
#include "proposal/proposal.h"
#include "sampling.h"
#include "sequence_format.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/sampler.h"
#include "shs/sequence.h"
#include "support.h"

namespace shs {
namespace {

constexpr int kDegrees[] = {4, 8, 16, 24};
// Bonferroni over this suite's chi-square tests: 4 degrees x 2 densities x 2 modes.
constexpr double kAlpha = 0.01 / 16;
constexpr size_t kSamples = size_t{1} << 15;

Vector3d Oblique() {
  const double n = std::sqrt(0.3 * 0.3 + 0.5 * 0.5 + 0.81 * 0.81);
  return {0.3 / n, -0.5 / n, 0.81 / n};
}

// The heat-kernel lobe about `axis`: coefficients exp(-l (l+1) / (2 kappa))
// Y_l^m(axis), kappa = 2.5 L; sharp, and slightly negative in places once truncated.
std::vector<double> HeatLobe(int degree, const Vector3d& axis) {
  const double kappa = 2.5 * degree;
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)));
  EvalBasisReference<double>(Domain::kSphere, degree, axis, c);
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) c[BasisIndex(l, m)] *= std::exp(-l * (l + 1) / (2 * kappa));
  }
  return c;
}

std::vector<std::vector<double>> Densities(int degree) {
  return {HeatLobe(degree, Oblique()), peers::RandomCoefficients(degree, 11 + degree, 0.6)};
}

// A set of every lobe (few candidates each) and the kernel lobe, sized for kSamples draws
// of exact mode at 10% acceptance without a wrap; baked once per degree.
std::shared_ptr<const SequenceSet> KernelSet(int degree) {
  static std::map<int, std::shared_ptr<const SequenceSet>> sets;
  auto& set = sets[degree];
  if (!set) {
    BakeOptions o;
    o.degree = degree;
    o.candidates = uint64_t{1} << 12;
    const uint64_t n = detail::KernelRootDegree(degree);
    o.kernel_candidates = (n + 1) * (n + 1) * 10 * kSamples;
    o.seed = 8;
    set = SequenceSet::Bake(o);
  }
  return set;
}

TEST(KernelTable, ReproducesDensities) {
  for (int degree : kDegrees) {
    const detail::KernelTable& table = detail::GetKernelTable(degree);
    EXPECT_EQ(&table, &detail::GetKernelTable(degree)) << "cached";
    const detail::KernelGrid& grid = table.grid;
    const int top = grid.kernel().degree();
    EXPECT_GE(top, degree);
    EXPECT_LE(top, degree + 1);
    EXPECT_LE(grid.centre_count(), 2 * BasisCount(degree + 1));
    const auto directions = test::TestDirections(Domain::kSphere, 16, 40 + degree);
    for (const auto& c : Densities(degree)) {
      std::vector<double> a(static_cast<size_t>(grid.centre_count()));
      double estimate = 0;
      grid.Weights(c, a, &estimate);
      // A a = c (padded with zeros), to 1e-10 of the largest coefficient...
      std::vector<double> fitted(static_cast<size_t>(BasisCount(top)));
      grid.Coefficients(a, fitted);
      double worst = 0, scale = 0;
      for (size_t i = 0; i < fitted.size(); ++i) {
        worst = std::max(worst, std::fabs(fitted[i] - (i < c.size() ? c[i] : 0.0)));
        if (i < c.size()) scale = std::max(scale, std::fabs(c[i]));
      }
      EXPECT_LT(worst, 1e-10 * scale) << "L " << degree;
      // ... and sum_j a_j K(w . mu_j), summed from the kernel itself, is f.
      std::vector<double> y(c.size());
      for (const Vector3d& w : directions) {
        EvalBasisReference<double>(Domain::kSphere, degree, w, y);
        double f = 0, bound = 0;
        for (size_t i = 0; i < c.size(); ++i) f += c[i] * y[i], bound += std::fabs(c[i] * y[i]);
        EXPECT_NEAR(grid.Evaluate(a, w), f, 1e-10 * bound) << "L " << degree;
      }
      // The grid's estimate of Z+ that kAuto uses: within a few per cent.
      const double z = IntegratePositivePart(Domain::kSphere, degree, c);
      EXPECT_NEAR(estimate, z, 0.05 * z) << "L " << degree;
      // kAuto's forecast on the coarse grid: W and Z+ near the full grid's.
      std::vector<double> coarse(static_cast<size_t>(table.coarse.centre_count()));
      double coarse_estimate = 0;
      table.coarse.Weights(c, coarse, &coarse_estimate);
      const double w = grid.ProposalMass(a), forecast = table.coarse.ProposalMass(coarse);
      std::printf("L %d: W %.4g forecast %.4g, Z+ %.4g forecast %.4g\n", degree, w, forecast, z,
                  coarse_estimate);
      EXPECT_NEAR(forecast, w, 0.15 * w) << "L " << degree;
      EXPECT_NEAR(coarse_estimate, z, 0.15 * z) << "L " << degree;
    }
    for (const detail::KernelFrame& f : table.frames) {
      const auto dot = [](const Vector3d& p, const Vector3d& q) {
        return p.x * q.x + p.y * q.y + p.z * q.z;
      };
      EXPECT_NEAR(dot(f.t, f.t), 1, 1e-12);
      EXPECT_NEAR(dot(f.b, f.b), 1, 1e-12);
      EXPECT_NEAR(dot(f.t, f.b), 0, 1e-12);
      EXPECT_NEAR(dot(f.t, f.n), 0, 1e-12);
      EXPECT_NEAR(dot(f.b, f.n), 0, 1e-12);
      // Right-handed: t x b = n.
      EXPECT_NEAR(f.t.y * f.b.z - f.t.z * f.b.y, f.n.x, 1e-12);
    }
  }
  EXPECT_THROW(detail::GetKernelTable(detail::kMaxKernelDegree + 1), Error);
}

TEST(KernelSet, StoresTheKernelLobe) {
  BakeOptions o;
  o.degree = 4;
  o.candidates = 1 << 10;
  o.kernel_candidates = 1 << 16;
  const auto set = SequenceSet::Bake(o);
  ASSERT_GE(set->FindKernel(), 0);
  const StoredLobe lobe = set->lobe(static_cast<size_t>(set->FindKernel()));
  EXPECT_EQ(lobe.kind, LobeKind::kKernel);
  EXPECT_EQ(static_cast<size_t>(set->FindKernel()) + 1, set->lobe_count());
  // Acceptance int K / (4 pi K(1)) = 1 / (n + 1)^2.
  const double n = detail::KernelRootDegree(4);
  EXPECT_NEAR(double(lobe.samples) / lobe.candidates, 1 / ((n + 1) * (n + 1)), 0.01);
  detail::FileHeader h;
  std::memcpy(&h, set->bytes().data(), sizeof h);
  EXPECT_EQ(h.version, 2u);
  const auto copy = SequenceSet::FromBytes({set->bytes().begin(), set->bytes().end()});
  EXPECT_EQ(copy->FindKernel(), set->FindKernel());
  // Without a kernel, version 1 (older builds read it).
  o.kernel_candidates = 0;
  const auto plain = SequenceSet::Bake(o);
  std::memcpy(&h, plain->bytes().data(), sizeof h);
  EXPECT_EQ(h.version, 1u);
  EXPECT_EQ(plain->FindKernel(), -1);
  // Hemisphere sets keep signed lobes.
  o.kernel_candidates = 1 << 10;
  o.domain = Domain::kHemisphere;
  EXPECT_THROW(SequenceSet::Bake(o), Error);
}

TEST(KernelSampler, ExactDrawsTheTarget) {
  for (int degree : kDegrees) {
    for (const auto& c : Densities(degree)) {
      const Density density(KernelSet(degree), c, SampleMode::kExact, 0, Proposal::kKernels);
      ASSERT_EQ(density.proposal(), Proposal::kKernels);
      const auto samples = test::Draw<double>(density, kSamples, 3);
      EXPECT_GT(test::PValue(density, samples, false), kAlpha)
          << "L " << degree << " acceptance " << density.Acceptance();
    }
  }
}

TEST(KernelSampler, MixtureDrawsTheProposal) {
  for (int degree : kDegrees) {
    for (const auto& c : Densities(degree)) {
      const Density density(KernelSet(degree), c, SampleMode::kMixture, 0, Proposal::kKernels);
      const auto samples = test::Draw<float>(density, kSamples, 5);
      EXPECT_GT(test::PValue(density, samples, true), kAlpha) << "L " << degree;
    }
  }
}

// The point of the proposal: at high degree it accepts far more than the signed lobes (the
// measured 17% and 32% against 4.2% and 2.7% at L = 16 and 24, bench/results/
// proposal_acceptance.md), and the sampler spends what it predicts.
TEST(KernelSampler, AcceptsMoreThanSignedLobes) {
  for (int degree : {16, 24}) {
    const auto c = HeatLobe(degree, Oblique());
    const Density kernels(KernelSet(degree), c, SampleMode::kExact, 0, Proposal::kKernels);
    const Density lobes(KernelSet(degree), c, SampleMode::kExact, 0, Proposal::kLobes);
    EXPECT_GT(kernels.Acceptance(), 3 * lobes.Acceptance()) << "L " << degree;
    Sampler sampler(kernels.set_ptr(), 1);
    std::vector<DirectionSample<float>> out(kSamples);
    sampler.Sample<float>(kernels, out);
    const SamplerCounters& n = sampler.counters();
    EXPECT_EQ(n.wraps, 0u);
    EXPECT_NEAR(double(n.samples) / double(n.draws), kernels.Acceptance(), 0.02) << "L " << degree;
  }
}

// The test has power: the proposal's samples claimed as the target's fail it.
TEST(KernelSampler, MixtureSamplesAreNotTheTarget) {
  const auto c = HeatLobe(8, Oblique());
  const Density density(KernelSet(8), c, SampleMode::kMixture, 0, Proposal::kKernels);
  const auto samples = test::Draw<double>(density, kSamples, 5);
  EXPECT_LT(test::PValue(density, samples, false), 1e-6);
}

// Each returned pdf against the density computed independently: g from the kernel itself
// (sum_j |a_j| K(w . mu_j) / W, not A |a|), f+ from the reference basis.
TEST(KernelSampler, PdfIsTheIndependentDensity) {
  for (int degree : {4, 16}) {
    const auto c = Densities(degree)[1];
    const auto set = KernelSet(degree);
    const Density mixture(set, c, SampleMode::kMixture, 0, Proposal::kKernels);
    const Density exact(set, c, SampleMode::kExact, 0, Proposal::kKernels);
    const auto& kernels = dynamic_cast<const detail::KernelProposal&>(mixture.proposal_density());
    const detail::KernelGrid& km = kernels.table().grid;
    std::vector<double> abs_a(kernels.weights().begin(), kernels.weights().end());
    for (double& v : abs_a) v = std::fabs(v);
    const double w = km.ProposalMass(abs_a);
    EXPECT_NEAR(mixture.NormalizedProposalMass(), w, 1e-12 * w);
    for (const auto& s : test::Draw<double>(mixture, 256, 9)) {
      const double g = km.Evaluate(abs_a, {s.x, s.y, s.z}) / w;
      EXPECT_NEAR(s.pdf, g, 1e-9 * g);
      EXPECT_NEAR(mixture.PDF({s.x, s.y, s.z}), g, 1e-9 * g);
    }
    std::vector<double> y(c.size());
    for (const auto& s : test::Draw<double>(exact, 256, 9)) {
      EvalBasisReference<double>(Domain::kSphere, degree, {s.x, s.y, s.z}, y);
      double f = 0;
      for (size_t i = 0; i < c.size(); ++i) f += c[i] * y[i];
      const double p = std::max(f, 0.0) / exact.PositiveMass();
      EXPECT_GT(p, 0);
      EXPECT_NEAR(s.pdf, p, 1e-9 * p);
    }
  }
}

TEST(KernelSampler, AutoPicksByCost) {
  const auto set = KernelSet(24);
  const auto sharp = HeatLobe(24, Oblique());
  // Exact mode at L = 24: the signed lobes' acceptance is ~3%, the kernels' ~30%.
  EXPECT_EQ(Density(set, sharp, SampleMode::kExact, 0, Proposal::kAuto, 4096).proposal(),
            Proposal::kKernels);
  // Mixture mode draws once per sample either way: for one sample the lobes, which need no
  // setup (for many the tent, tent_test.cpp).
  EXPECT_EQ(Density(set, sharp, SampleMode::kMixture, 0, Proposal::kAuto, 1).proposal(),
            Proposal::kLobes);
  EXPECT_EQ(Density(set, sharp, SampleMode::kExact, 0, Proposal::kLobes).proposal(),
            Proposal::kLobes);
  // Few samples at L = 16: exact mode's draws cost more than mixture mode's, and its first round
  // evaluates a margin past the expected draws, both weighing on the lobes' 400 draws more than
  // on the kernels' 100 and their setup (proposal_bench: 21.6 against 15.9 us at 16 samples);
  // for one sample the lobes.
  const auto set16 = KernelSet(16);
  const auto sharp16 = HeatLobe(16, Oblique());
  EXPECT_EQ(Density(set16, sharp16, SampleMode::kExact, 0, Proposal::kAuto, 16).proposal(),
            Proposal::kKernels);
  EXPECT_EQ(Density(set16, sharp16, SampleMode::kExact, 0, Proposal::kAuto, 1).proposal(),
            Proposal::kLobes);
  // No kernel lobe, or the hemisphere: lobes, or kUnsupported when kernels are forced.
  BakeOptions o;
  o.degree = 2;
  o.candidates = 1 << 10;
  const auto plain = SequenceSet::Bake(o);
  const std::vector<double> c = {1, 0.2, 0.3, -0.1, 0, 0, 0, 0, 0};
  EXPECT_EQ(Density(plain, c, SampleMode::kExact, 0, Proposal::kAuto).proposal(), Proposal::kLobes);
  o.domain = Domain::kHemisphere;
  const auto hemisphere = SequenceSet::Bake(o);
  EXPECT_EQ(Density(hemisphere, c, SampleMode::kExact, 0, Proposal::kAuto).proposal(),
            Proposal::kLobes);
  try {
    [[maybe_unused]] const Density d(hemisphere, c, SampleMode::kExact, 0, Proposal::kKernels);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnsupported);
  }
  EXPECT_THROW(Density(KernelSet(4), Densities(4)[0], SampleMode::kPaper, 0, Proposal::kKernels),
               Error);
}

}  // namespace
}  // namespace shs
