// `shs demo`, the default job: bake a small set, sample a density that is negative in places
// in every mode, and test each mode's samples against the density it claims.
#include <tbb/info.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "command.h"
#include "common.h"
#include "shs/sampler.h"
#include "shs/stats.h"

namespace shs::cli {
namespace {

struct DemoOptions {
  Domain domain = Domain::kHemisphere;
  int degree = 4;
  int candidates_log2 = 21;
  int samples_log2 = 20;
};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// A peak at mu (coefficients Y_i(mu), damped by exp(-l(l+1)/16)) truncated to the set's
// degree: it rings negative away from the peak, as low-degree light probes do.
std::vector<double> DemoCoefficients(Domain domain, int degree) {
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)));
  EvalBasisReference<double>(domain, degree, Vector3d{0.48, 0.36, 0.8}, c);
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) c[BasisIndex(l, m)] *= std::exp(-l * (l + 1) / 16.0);
  }
  return c;
}

// Fraction of the domain where f < 0, on a fine equal-area grid.
double NegativeFraction(const Density& density) {
  const DirectionGrid grid{density.domain(), 200, 400};
  const auto volume = ExpectedCounts(
      grid,
      [&](size_t n, const double* x, const double* y, const double* z, double* out) {
        for (size_t k = 0; k < n; ++k) out[k] = density.Evaluate({x[k], y[k], z[k]}) < 0 ? 1 : 0;
      },
      1.0 / DomainArea(density.domain()), 1);
  double total = 0;
  for (double v : volume) total += v;
  return total;
}

int RunDemo(const DemoOptions& o) {
  std::printf("shs demo: bake, sample and test on built-in defaults (SIMD %s, %d threads)\n\n",
              SimdTargetName(), tbb::info::default_concurrency());
  BakeOptions bake;
  bake.domain = o.domain;
  bake.degree = o.degree;
  bake.candidates = uint64_t{1} << o.candidates_log2;
  auto start = std::chrono::steady_clock::now();
  const auto set = SequenceSet::Bake(bake);
  const double bake_seconds = Seconds(start);
  const double candidates = static_cast<double>(bake.candidates) * set->lobe_count();
  std::printf(
      "baked %s degree %d: %zu lobes x %llu candidates in %.2f s (%.0f M candidates/s), "
      "%llu samples in %.1f MB\n",
      DomainName(o.domain), o.degree, set->lobe_count(),
      static_cast<unsigned long long>(bake.candidates), bake_seconds,
      candidates / bake_seconds * 1e-6, static_cast<unsigned long long>(set->total_samples()),
      set->memory_bytes() * 1e-6);
  const std::vector<double> coeffs = DemoCoefficients(o.domain, o.degree);
  const Density probe(set, coeffs, SampleMode::kExact);
  std::printf(
      "density: a peak truncated to degree %d, negative over %.1f%% of the %s; "
      "exact acceptance Z+/W = %.3f\n\n",
      o.degree, 100 * NegativeFraction(probe), DomainName(o.domain), probe.Acceptance());

  const DirectionGrid grid{o.domain, 16, 32};
  const size_t n = size_t{1} << o.samples_log2;
  std::printf("%-8s %12s %8s %8s %10s  %s\n", "mode", "samples/s", "draws", "wraps", "chi2 p",
              "against");
  bool all_as_expected = true;
  for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact, SampleMode::kPaper}) {
    const Density density(set, coeffs, mode);
    Sampler sampler(set, 1);
    std::vector<DirectionSample<double>> samples(n);
    start = std::chrono::steady_clock::now();
    sampler.Sample<double>(density, samples);
    const double seconds = Seconds(start);
    std::vector<Vector3d> w(n);
    for (size_t k = 0; k < n; ++k) w[k] = {samples[k].x, samples[k].y, samples[k].z};
    // Mixture samples g / W; exact and paper claim to sample the target f+ / Z+.
    const bool proposal = mode == SampleMode::kMixture;
    const auto expected = ExpectedCounts(
        grid,
        [&](size_t m, const double* x, const double* y, const double* z, double* out) {
          const std::span<const double> sx(x, m), sy(y, m), sz(z, m);
          if (proposal) {
            density.ProposalPDF(sx, sy, sz, {out, m});
          } else {
            probe.TargetPDF(sx, sy, sz, {out, m});
          }
        },
        static_cast<double>(n));
    const ChiSquareResult chi = PearsonChiSquare(Histogram(grid, w), expected);
    const bool consistent = chi.p_value > 0.01;
    const bool as_expected = consistent == (mode != SampleMode::kPaper);
    all_as_expected = all_as_expected && as_expected;
    std::printf("%-8s %10.3g M %8.2f %8llu %10.3g  %s: %s\n", SampleModeName(mode),
                n / seconds * 1e-6, double(sampler.counters().draws) / n,
                static_cast<unsigned long long>(sampler.counters().wraps), chi.p_value,
                proposal ? "g/W" : "f+/Z+",
                consistent ? "consistent"
                           : (mode == SampleMode::kPaper ? "rejected, as the paper's sampler is "
                                                           "not distributed as it claims"
                                                         : "REJECTED"));
  }
  std::printf("\n%s\n", all_as_expected
                            ? "All as expected: mixture and exact are exact, paper is not."
                            : "UNEXPECTED: a mode did not behave as documented.");
  return all_as_expected ? 0 : 1;
}

}  // namespace

Command AddDemoCommand(CLI::App& parent) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* app = parent.add_subcommand(
      "demo", "Bake, sample in every mode and chi-square test (the default job)");
  AddChoice(app, "--domain", o->domain, DomainNames(), "Domain");
  app->add_option("--degree", o->degree, "Degree")
      ->check(Integer())
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  app->add_option("--candidates-log2", o->candidates_log2, "log2 of candidates per lobe")
      ->check(Integer())
      ->check(CLI::Range(10, 30))
      ->capture_default_str();
  app->add_option("--samples-log2", o->samples_log2, "log2 of samples per mode")
      ->check(Integer())
      ->check(CLI::Range(10, 26))
      ->capture_default_str();
  return {app, [o] { return RunDemo(*o); }};
}

}  // namespace shs::cli
