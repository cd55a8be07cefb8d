// Exact mode's three proposals (signed lobes, kernels, the bound), and the automatic choice
// between them, on sharp lobes (the heat lobe, kappa = 2.5 L, at 8 random axes) and on random
// smooth densities that are negative in places. One thread, float samples with their pdfs.
//
// BM_Proposal/<kind>/<family>/<L>: exact mode with a density made once. items_per_second counts
// accepted samples; counters: acceptance Z+ / W, setup_us (the proposal's setup alone: a
// Density that skips Z+, in mixture mode but for the bound), zplus_us (Z+, which exact mode
// computes whatever the proposal), kernels and bound (the shares of vectors for which kAuto chose
// each).
//
// BM_FreshVector/<kind>/<family>/<L>/<S>/<output>: what a renderer pays per shading point, a
// fresh vector for every S samples: each iteration builds the exact-mode Density of the next
// vector (kAuto told S) and draws S samples, with their pdfs (output "pdf": Z+ computed, the
// same for both proposals) or directions only ("directions": Z+ never needed).
// items_per_second counts samples; us_per_vector is the mean time of one vector.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "proposal/kernel_grid.h"
#include "proposal_calibrate.h"
#include "shs/density.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs {
namespace {

constexpr int kDegrees[] = {4, 8, 12, 16, 20, 24};
constexpr int kVectors = 8;

// Every lobe and the kernel lobe of one degree, baked once per process.
std::shared_ptr<const SequenceSet> KernelSet(int degree) {
  static std::mutex mutex;
  static std::map<int, std::shared_ptr<const SequenceSet>> sets;
  const std::lock_guard lock(mutex);
  auto& set = sets[degree];
  if (!set) {
    BakeOptions o;
    o.degree = degree;
    o.candidates = uint64_t{1} << 14;
    const uint64_t n = detail::KernelRootDegree(degree);
    o.kernel_candidates = (n + 1) * (n + 1) << 16;  // about 2^16 kernel samples
    o.seed = 8;
    set = SequenceSet::Bake(o);
  }
  return set;
}

enum class Family { kHeat, kRandom };

std::vector<std::vector<double>> Vectors(Family family, int degree) {
  std::vector<std::vector<double>> out;
  out.reserve(kVectors);
  const std::vector<Vector3d> axes = peers::RandomAxes(kVectors, 3);
  for (int v = 0; v < kVectors; ++v) {
    out.push_back(family == Family::kHeat
                      ? peers::HeatLobe(degree, 2.5 * degree, axes[static_cast<size_t>(v)])
                      : peers::RandomCoefficients(degree, 100 + static_cast<uint64_t>(v), 0.6));
  }
  return out;
}

double Seconds(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BM_Proposal(benchmark::State& state, Proposal proposal, Family family, int degree) {
  const auto set = KernelSet(degree);
  const auto vectors = Vectors(family, degree);
  // Setup and Z+ per vector, medians over the vectors (each timed over a few repeats).
  std::vector<double> setup, zplus;
  double acceptance = 0, kernels = 0, bound = 0;
  const SampleMode setup_mode =
      proposal == Proposal::kBound ? SampleMode::kExact : SampleMode::kMixture;
  for (const auto& c : vectors) {
    constexpr int kRepeats = 4;
    auto start = std::chrono::steady_clock::now();
    for (int r = 0; r < kRepeats; ++r) {
      const Density d(set, c, setup_mode, 0, proposal, 4096);
      benchmark::DoNotOptimize(d.NormalizedProposalMass());
    }
    setup.push_back(Seconds(start) / kRepeats);
    start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(IntegratePositivePart(Domain::kSphere, degree, c));
    zplus.push_back(Seconds(start));
    const Density d(set, c, SampleMode::kExact, 0, proposal, 4096);
    acceptance += d.Acceptance() / kVectors;
    kernels += (d.proposal() == Proposal::kKernels ? 1.0 : 0.0) / kVectors;
    bound += (d.proposal() == Proposal::kBound ? 1.0 : 0.0) / kVectors;
  }
  std::ranges::sort(setup);
  std::ranges::sort(zplus);
  const Density density(set, vectors[0], SampleMode::kExact, 0, proposal, 4096);
  Sampler sampler(set, 1);
  std::vector<DirectionSample<float>> samples(4096);
  for (auto _ : state) {
    sampler.Sample<float>(density, samples);
    benchmark::DoNotOptimize(samples.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * samples.size()));
  state.counters["acceptance"] = acceptance;
  state.counters["setup_us"] = 1e6 * setup[kVectors / 2];
  state.counters["zplus_us"] = 1e6 * zplus[kVectors / 2];
  state.counters["kernels"] = kernels;
  state.counters["bound"] = bound;
}

void BM_FreshVector(benchmark::State& state, Proposal proposal, Family family, int degree,
                    size_t count, bool pdf) {
  const auto set = KernelSet(degree);
  const auto vectors = Vectors(family, degree);
  Sampler sampler(set, 1);
  std::vector<DirectionSample<float>> samples(count);
  std::vector<Vector3f> directions(count);
  size_t next = 0;
  double kernels = 0, bound = 0;
  for (auto _ : state) {
    const Density density(set, vectors[next], SampleMode::kExact, 0, proposal,
                          static_cast<double>(count));
    next = (next + 1) % vectors.size();
    if (pdf) {
      sampler.Sample<float>(density, samples);
      benchmark::DoNotOptimize(samples.data());
    } else {
      sampler.SampleDirections<float>(density, directions);
      benchmark::DoNotOptimize(directions.data());
    }
    kernels += density.proposal() == Proposal::kKernels ? 1 : 0;
    bound += density.proposal() == Proposal::kBound ? 1 : 0;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * count));
  state.counters["us_per_vector"] =
      benchmark::Counter(1e-6 * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["kernels"] = kernels / static_cast<double>(state.iterations());
  state.counters["bound"] = bound / static_cast<double>(state.iterations());
}

const bool kRegistered = [] {
  const std::pair<const char*, Proposal> kinds[] = {{"lobes", Proposal::kLobes},
                                                    {"kernels", Proposal::kKernels},
                                                    {"bound", Proposal::kBound},
                                                    {"auto", Proposal::kAuto}};
  const std::pair<const char*, Family> families[] = {{"heat", Family::kHeat},
                                                     {"random", Family::kRandom}};
  for (const auto& [family_name, family] : families) {
    for (int degree : kDegrees) {
      for (const auto& [kind_name, kind] : kinds) {
        const std::string name =
            std::string(kind_name) + "/" + family_name + "/" + std::to_string(degree);
        benchmark::RegisterBenchmark(("BM_Proposal/" + name).c_str(), BM_Proposal, kind, family,
                                     degree);
        for (size_t count : {size_t{16}, size_t{256}, size_t{4096}}) {
          for (bool pdf : {true, false}) {
            const std::string label = "BM_FreshVector/" + name + "/" + std::to_string(count) +
                                      (pdf ? "/pdf" : "/directions");
            benchmark::RegisterBenchmark(label.c_str(), BM_FreshVector, kind, family, degree, count,
                                         pdf);
          }
        }
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace shs

// `--calibrate FILE` fits the cost model instead of benchmarking.
int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--calibrate") return shs::Calibrate(argv[i + 1], shs::KernelSet);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
