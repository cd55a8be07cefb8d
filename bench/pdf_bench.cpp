// Density::PDF at one direction against ProposalPDF / TargetPDF over a batch, per direction:
// what a renderer pays for one MIS weight, and what the batch entry saves. Modes: the signed
// lobes in mixture (g / W) and exact (f+ / Z+) mode, the tent (mixture) and the bound (exact).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "shs/density.h"
#include "shs/sequence.h"

namespace shs {
namespace {

constexpr size_t kCount = 1024;

struct Case {
  explicit Case(int degree, int kind) {
    BakeOptions o;
    o.domain = Domain::kSphere;
    o.degree = degree;
    o.candidates = 256;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.3, 0.3), v(0, 1);
    std::vector<double> c(static_cast<size_t>(BasisCount(degree)));
    for (double& x : c) x = u(rng);
    c[0] = 1;
    DensityOptions d;
    d.mode = kind == 0 || kind == 2 ? SampleMode::kMixture : SampleMode::kExact;
    d.proposal = kind == 2 ? Proposal::kTent : kind == 3 ? Proposal::kBound : Proposal::kLobes;
    density = std::make_unique<Density>(SequenceSet::Bake(o), c, d);
    for (size_t k = 0; k < kCount; ++k) {
      const double z = 1 - 2 * v(rng), phi = 2 * M_PI * v(rng), r = std::sqrt(1 - z * z);
      x.push_back(r * std::cos(phi));
      y.push_back(r * std::sin(phi));
      w.push_back(z);
    }
    out.resize(kCount);
    (void)density->PDF({x[0], y[0], w[0]});  // Z+ computed outside the timing
  }
  std::unique_ptr<Density> density;
  std::vector<double> x, y, w, out;
};

void BM_DensityPDFOne(benchmark::State& state) {
  const Case c(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  state.SetLabel(ProposalName(c.density->proposal()));
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.density->PDF({c.x[k], c.y[k], c.w[k]}));
    k = (k + 1) % kCount;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_DensityPDFBatch(benchmark::State& state) {
  Case c(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  state.SetLabel(ProposalName(c.density->proposal()));
  const bool exact = c.density->mode() == SampleMode::kExact;
  for (auto _ : state) {
    if (exact) {
      c.density->TargetPDF(c.x, c.y, c.w, c.out);
    } else {
      c.density->ProposalPDF(c.x, c.y, c.w, c.out);
    }
    benchmark::DoNotOptimize(c.out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kCount));
}

// Degrees, and the kind: 0 mixture (g / W), 1 exact (f+ / Z+), 2 the tent, 3 the bound.
void Args(benchmark::internal::Benchmark* b) {
  for (int degree : {0, 1, 2, 3, 4, 6, 8, 16, 24, 32}) {
    for (int kind : {0, 1}) b->Args({degree, kind});
  }
  for (int degree : {2, 4, 6, 8, 16}) {
    for (int kind : {2, 3}) b->Args({degree, kind});
  }
}

BENCHMARK(BM_DensityPDFOne)->Apply(Args);
BENCHMARK(BM_DensityPDFBatch)->Apply(Args);

}  // namespace
}  // namespace shs

BENCHMARK_MAIN();
