// Sampling throughput against the paper's algorithm, baking throughput and the cost of a
// fresh density. items_per_second counts samples (candidates for BM_Bake, densities for
// BM_DensitySetup).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "peers/method.h"
#include "peers/naive.h"
#include "shs/density.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs {
namespace {

std::shared_ptr<const SequenceSet> Set(int degree, GeneratorKind generator) {
  return peers::BakedSet(Domain::kHemisphere, degree, generator, 1 << 16);
}

std::vector<double> Coefficients(int degree) { return peers::RandomCoefficients(degree, 5); }

void BM_SampleNaive(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Density density(Set(degree, GeneratorKind::kXorshiftStep), Coefficients(degree),
                        SampleMode::kPaper);
  peers::NaiveSampler sampler(density);
  for (auto _ : state) benchmark::DoNotOptimize(sampler.Sample());
  state.SetItemsProcessed(state.iterations());
}

enum class Path { kDirections, kMixture, kExact };

void SampleEngine(benchmark::State& state, int degree, Path path, GeneratorKind generator) {
  const SampleMode mode = path == Path::kExact ? SampleMode::kExact : SampleMode::kMixture;
  const Density density(Set(degree, generator), Coefficients(degree), mode);
  Sampler sampler(density.set_ptr(), 1);
  constexpr size_t kBatch = 4096;
  std::vector<DirectionSample<float>> samples(kBatch);
  std::vector<Vector3<float>> directions(kBatch);
  for (auto _ : state) {
    if (path == Path::kDirections) {
      sampler.SampleDirections<float>(density, directions);
      benchmark::DoNotOptimize(directions.data());
    } else {
      sampler.Sample<float>(density, samples);
      benchmark::DoNotOptimize(samples.data());
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBatch));
  state.counters["acceptance"] = density.Acceptance();
}

void BM_Bake(benchmark::State& state) {
  BakeOptions o;
  o.domain = Domain::kHemisphere;
  o.degree = static_cast<int>(state.range(0));
  o.threads = static_cast<int>(state.range(1));
  o.candidates = 1 << 17;
  const size_t lobes = AllLobes(o.degree).size();
  for (auto _ : state) benchmark::DoNotOptimize(SequenceSet::Bake(o));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * o.candidates * lobes));
}

void BM_DensitySetup(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const auto set = Set(degree, GeneratorKind::kCounter);
  const std::vector<double> c = Coefficients(degree);
  for (auto _ : state) {
    Density density(set, c, SampleMode::kMixture);
    benchmark::DoNotOptimize(density.NormalizedProposalMass());
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_SampleNaive)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_Bake)->ArgsProduct({{8}, {1, 2}})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DensitySetup)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16);

// BM_SampleEngine/<L>/<path>[/<generator>]: the engine, one thread, float, batches of 4096.
const bool kRegistered = [] {
  const std::pair<const char*, Path> paths[] = {
      {"directions", Path::kDirections}, {"mixture", Path::kMixture}, {"exact", Path::kExact}};
  for (int degree : {1, 2, 4, 8, 16}) {
    for (const auto& [name, path] : paths) {
      for (GeneratorKind generator : {GeneratorKind::kCounter, GeneratorKind::kXorshiftJump}) {
        std::string label = "BM_SampleEngine/" + std::to_string(degree) + "/" + name;
        if (generator != GeneratorKind::kCounter) {
          label += std::string("/") + GeneratorKindName(generator);
        }
        benchmark::RegisterBenchmark(label.c_str(), SampleEngine, degree, path, generator);
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace shs

BENCHMARK_MAIN();
