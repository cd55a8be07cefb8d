// Sampling throughput against the paper's algorithm, baking throughput and the cost of a
// fresh density. items_per_second counts samples (candidates for BM_Bake, densities for
// BM_DensitySetup).
#include <benchmark/benchmark.h>

#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "peers/method.h"
#include "peers/naive.h"
#include "replay/pipeline.h"
#include "replay/sample_parallel.h"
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

// SampleParallel's first pass, per draw: the pick word, the alias pick and the per-lobe count
// (with signed lobes, an alias entry is its own lobe). Compare with BM_SampleStream's ns per
// sample in the same run.
void BM_FirstPass(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Density density(Set(degree, GeneratorKind::kCounter), Coefficients(degree),
                        SampleMode::kMixture);
  const detail::Stream stream(std::make_shared<const detail::Replay>(density.set_ptr()), 1, {});
  std::vector<uint32_t> lobe_of_entry(density.proposal_density().alias().size()),
      counts(lobe_of_entry.size());
  std::iota(lobe_of_entry.begin(), lobe_of_entry.end(), 0u);
  std::vector<uint32_t> picks(detail::kBatch);
  std::vector<uint64_t> words(detail::kBatch);
  uint64_t first = 0;
  for (auto _ : state) {
    detail::PickAndCount(stream, density, first, detail::kBatch, lobe_of_entry.data(), picks.data(),
                         counts.data(), words.data());
    first += detail::kBatch;
    benchmark::DoNotOptimize(counts.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * detail::kBatch));
}

// 2^20 float samples with pdfs of one stream: Sample in one call (`serial`) or SampleParallel
// on `threads` threads, the same samples. items_per_second counts samples.
void SampleStream(benchmark::State& state, int degree, SampleMode mode, int threads) {
  const Density density(Set(degree, GeneratorKind::kCounter), Coefficients(degree), mode);
  std::vector<DirectionSample<float>> samples(size_t{1} << 20);
  for (auto _ : state) {
    Sampler sampler(density.set_ptr(), 1);
    if (threads == 0) {
      sampler.Sample<float>(density, samples);
    } else {
      sampler.SampleParallel<float>(density, samples, threads);
    }
    benchmark::DoNotOptimize(samples.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * samples.size()));
}

BENCHMARK(BM_SampleNaive)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_Bake)->ArgsProduct({{8}, {1, 2}})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DensitySetup)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_FirstPass)->Arg(2)->Arg(8)->Arg(16);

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
  // BM_SampleStream/<L>/<mode>/<serial|threads>: one stream of 2^20 samples.
  for (int degree : {2, 8}) {
    for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
      for (int threads : {0, 1, 2}) {
        const std::string label = "BM_SampleStream/" + std::to_string(degree) + "/" +
                                  SampleModeName(mode) + "/" +
                                  (threads == 0 ? std::string("serial") : std::to_string(threads));
        benchmark::RegisterBenchmark(label.c_str(), SampleStream, degree, mode, threads)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace shs

BENCHMARK_MAIN();
