// The trade, in speed: every method of peers/method.h on the same coefficient vectors, in
// one run (items_per_second counts samples).
//
//   BM_Throughput/<method>/<L>/{pdf,directions}  steady state: one vector, batches of 4096
//   BM_FreshVector/<method>/<L>/<S>              a new vector per iteration, then S samples:
//                                                setup included, as at a shading point
//   BM_Scaling/{sample,bake}/<threads>           the engine on 1..N threads (real time)
//
// The vectors are the sharp oblique lobe of peers/densities.h (KernelLobe), rotated to 64
// fixed random axes for BM_FreshVector. Thread counts: --threads=1,2,4,... (default: powers
// of two up to the hardware's, and the hardware's).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "peers/densities.h"
#include "peers/method.h"
#include "shs/density.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs::peers {
namespace {

constexpr size_t kBatch = 4096;

// The engine replays a counter-generator set; naive, the paper's, an xorshift one.
std::shared_ptr<const SequenceSet> Set(int degree, GeneratorKind generator) {
  return BakedSet(Domain::kSphere, degree, generator, 1 << 16);
}

std::unique_ptr<Method> Make(const std::string& name, int degree) {
  MethodOptions o;
  o.degree = degree;
  if (name == "naive") o.set = Set(degree, GeneratorKind::kXorshiftStep);
  if (name.starts_with("engine_")) o.set = Set(degree, GeneratorKind::kCounter);
  if (name == "engine_kernels") {
    o.set = BakedSet(Domain::kSphere, degree, GeneratorKind::kCounter, 1 << 16, 1,
                     KernelCandidates(degree, 1 << 16));
  }
  return MakeMethod(name, o);
}

void Throughput(benchmark::State& state, const std::string& name, int degree, bool pdf) {
  const auto method = Make(name, degree);
  method->SetCoefficients(KernelLobe(degree, ObliqueAxis()));
  std::vector<DirectionSample<float>> samples(kBatch);
  std::vector<Vector3f> directions(kBatch);
  for (auto _ : state) {
    if (pdf) {
      method->Sample(samples);
      benchmark::DoNotOptimize(samples.data());
    } else {
      method->SampleDirections(directions);
      benchmark::DoNotOptimize(directions.data());
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBatch));
}

void FreshVector(benchmark::State& state, const std::string& name, int degree, size_t count) {
  const auto method = Make(name, degree);
  std::vector<std::vector<double>> vectors;
  for (const Vector3d& axis : RandomAxes(64, 9)) vectors.push_back(KernelLobe(degree, axis));
  std::vector<DirectionSample<float>> samples(count);
  size_t next = 0;
  for (auto _ : state) {
    method->SetCoefficients(vectors[next++ % vectors.size()]);
    method->Sample(samples);
    benchmark::DoNotOptimize(samples.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * count));
  state.counters["vectors_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void ScalingSample(benchmark::State& state, int threads) {
  constexpr int kDegree = 8;
  const Density density(Set(kDegree, GeneratorKind::kCounter), KernelLobe(kDegree, ObliqueAxis()),
                        SampleMode::kMixture);
  std::vector<DirectionSample<float>> out(size_t{1} << 22);
  SampleParallelOptions options;
  options.threads = threads;
  for (auto _ : state) {
    SampleParallel<float>(density, out, options);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.size()));
}

void ScalingBake(benchmark::State& state, int threads) {
  BakeOptions o;
  o.domain = Domain::kSphere;
  o.degree = 8;
  o.threads = threads;
  o.candidates = 1 << 17;
  const size_t lobes = AllLobes(o.degree).size();
  for (auto _ : state) benchmark::DoNotOptimize(SequenceSet::Bake(o));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * o.candidates * lobes));
}

std::vector<int> ThreadCounts(int& argc, char** argv) {
  std::vector<int> counts;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--threads=", 10) != 0) continue;
    for (const char* p = argv[i] + 10; *p;) {
      char* end;
      const long t = std::strtol(p, &end, 10);
      if (end == p || t < 1 || t > 1024) {
        std::fprintf(stderr, "trade_bench: error: bad --threads list '%s'\n", argv[i] + 10);
        std::exit(2);
      }
      counts.push_back(static_cast<int>(t));
      p = *end == ',' ? end + 1 : end;
    }
    std::copy(argv + i + 1, argv + argc, argv + i);  // hide it from Google Benchmark
    --argc;
    --i;
  }
  if (counts.empty()) {
    const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    for (int t = 1; t < hardware; t *= 2) counts.push_back(t);
    counts.push_back(hardware);
  }
  return counts;
}

void Register(const std::vector<int>& threads) {
  for (const char* name : MethodNames()) {
    for (int degree : {1, 2, 4, 8, 16, 32}) {
      for (bool pdf : {true, false}) {
        const std::string label = std::string("BM_Throughput/") + name + "/" +
                                  std::to_string(degree) + (pdf ? "/pdf" : "/directions");
        benchmark::RegisterBenchmark(label.c_str(), Throughput, std::string(name), degree, pdf);
      }
    }
  }
  for (const char* name : MethodNames()) {
    for (int degree : {4, 8, 16}) {
      for (size_t count : {1, 4, 16, 256, 65536}) {
        const std::string label = std::string("BM_FreshVector/") + name + "/" +
                                  std::to_string(degree) + "/" + std::to_string(count);
        benchmark::RegisterBenchmark(label.c_str(), FreshVector, std::string(name), degree, count);
      }
    }
  }
  for (int t : threads) {
    for (const char* work : {"sample", "bake"}) {
      const std::string label = std::string("BM_Scaling/") + work + "/" + std::to_string(t);
      benchmark::internal::Benchmark* b =
          work[0] == 's' ? benchmark::RegisterBenchmark(label.c_str(), ScalingSample, t)
                         : benchmark::RegisterBenchmark(label.c_str(), ScalingBake, t);
      b->UseRealTime();
      b->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace
}  // namespace shs::peers

int main(int argc, char** argv) {
  shs::peers::Register(shs::peers::ThreadCounts(argc, argv));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
