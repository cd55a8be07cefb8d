// Modelling only what a scene requires, measured on a scene built from Debian's blender-data
// environment maps (CC0): each map projected to SH at L = 8, prefiltered by 6 glossy lobes
// (band l scaled by exp(-l (l+1) / (2 kappa))) and turned to 8 azimuths, 384 vectors.
//
//   BM_SceneBake/plan     bake what `shs plan` asks for this scene (pools sized by draws)
//   BM_SceneBake/uniform  bake every lobe with the smallest common pool that serves the scene
//                         with as few wraps as the plan does (found by bisection)
//   counters: bytes (the set), wraps (drawing 4096 samples per vector, one stream), and
//   items_per_second: candidates baked per second
//   BM_Exhaustion/<policy>  mixture sampling at L = 8 from 1024-candidate pools that run out:
//                           wrap reuses them, extend filters fresh candidates on the fly
//   BM_MappedPool/<cache>   directions from a memory-mapped L = 8 set of 2^20 candidates per
//                           lobe (30 MB, written to the working directory): warm, or with
//                           its pages given back (SequenceSet::ReleaseResident) before every
//                           batch of 2^20 samples, so that replay reads the disk
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "shs/image.h"
#include "shs/plan.h"
#include "shs/project.h"
#include "shs/sampler.h"
#include "shs/scene.h"

namespace shs {
namespace {

constexpr int kDegree = 8;
constexpr size_t kSamplesPerVector = 4096;
const char* const kWorld = "/usr/share/blender/datafiles/studiolights/world";

std::vector<std::vector<double>> BlenderScene() {
  std::vector<std::vector<double>> scene;
  for (const char* map :
       {"city", "courtyard", "forest", "interior", "night", "studio", "sunrise", "sunset"}) {
    const Image image = LoadImage(std::string(kWorld) + "/" + map + ".exr");
    const std::vector<double> c =
        ProjectEquirect(Domain::kSphere, kDegree, image.width, image.height,
                        ImageChannel(image, Channel::kLuminance));
    for (double kappa : {2.0, 5.0, 10.0, 20.0, 50.0, 1e9}) {
      for (int turn = 0; turn < 8; ++turn) {
        const double alpha = 2 * 3.14159265358979 * turn / 8;
        std::vector<double> v(c.size());
        for (int l = 0; l <= kDegree; ++l) {
          const double g = std::exp(-l * (l + 1) / (2 * kappa));
          v[BasisIndex(l, 0)] = g * c[BasisIndex(l, 0)];
          for (int m = 1; m <= l; ++m) {  // f(phi - alpha): rotate each (cos, sin) pair
            const double a = c[BasisIndex(l, m)], b = c[BasisIndex(l, -m)];
            v[BasisIndex(l, m)] = g * (a * std::cos(m * alpha) - b * std::sin(m * alpha));
            v[BasisIndex(l, -m)] = g * (a * std::sin(m * alpha) + b * std::cos(m * alpha));
          }
        }
        scene.push_back(v);
      }
    }
  }
  return scene;
}

uint64_t Wraps(const std::shared_ptr<const SequenceSet>& set,
               const std::vector<std::vector<double>>& scene) {
  Sampler sampler(set, 1);
  std::vector<Vector3f> out(kSamplesPerVector);
  for (const auto& c : scene) sampler.SampleDirections<float>(Density(set, c), out);
  return sampler.counters().wraps;
}

struct Setup {
  std::vector<std::vector<double>> scene;
  BakeOptions plan, uniform;
  uint64_t plan_wraps = 0, uniform_wraps = 0;
};

const Setup& SceneSetup() {
  static const Setup setup = [] {
    Setup s;
    s.scene = BlenderScene();
    const std::string path =
        (std::filesystem::temp_directory_path() / "shs_scene_bench.shscene").string();
    SceneWriter writer(path, Domain::kSphere, kDegree);
    for (const auto& c : s.scene) writer.Add(c);
    writer.Commit();
    PlanOptions o;
    o.samples_per_vector = kSamplesPerVector;
    o.budget_bytes = 2'000'000;  // about 0.8 turns of the scene's 1.6 M draws
    s.plan = PlanBakeOptions(MakePlan(path, o));
    std::filesystem::remove(path);
    s.plan_wraps = Wraps(SequenceSet::Bake(s.plan), s.scene);
    // The smallest common pool with no more wraps than the plan: bisection in log2.
    s.uniform.domain = Domain::kSphere;
    s.uniform.degree = kDegree;
    double lo = 8, hi = 26;
    while (hi - lo > 0.05) {
      const double mid = 0.5 * (lo + hi);
      s.uniform.candidates = static_cast<uint64_t>(std::exp2(mid));
      (Wraps(SequenceSet::Bake(s.uniform), s.scene) <= s.plan_wraps ? hi : lo) = mid;
    }
    s.uniform.candidates = static_cast<uint64_t>(std::exp2(hi));
    s.uniform_wraps = Wraps(SequenceSet::Bake(s.uniform), s.scene);
    return s;
  }();
  return setup;
}

void BM_SceneBake(benchmark::State& state, bool plan) {
  const Setup& s = SceneSetup();
  const BakeOptions& o = plan ? s.plan : s.uniform;
  uint64_t candidates = 0, bytes = 0;
  for (auto _ : state) {
    const auto set = SequenceSet::Bake(o);
    bytes = set->memory_bytes();
    candidates = 0;
    for (size_t k = 0; k < set->lobe_count(); ++k) candidates += set->lobe(k).candidates;
    benchmark::DoNotOptimize(set);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * candidates));
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["lobes"] = static_cast<double>(plan ? o.lobes.size() : AllLobes(kDegree).size());
  state.counters["wraps"] = static_cast<double>(plan ? s.plan_wraps : s.uniform_wraps);
  state.counters["vectors"] = static_cast<double>(s.scene.size());
}

void BM_Exhaustion(benchmark::State& state, Exhaustion policy) {
  BakeOptions o;
  o.domain = Domain::kSphere;
  o.degree = kDegree;
  o.candidates = 1024;
  const auto set = SequenceSet::Bake(o);
  const Density density(set, peers::RandomCoefficients(kDegree, 5));
  SamplerOptions options;
  options.exhaustion = policy;
  Sampler sampler(set, 1, options);
  std::vector<DirectionSample<float>> out(4096);
  for (auto _ : state) {
    sampler.Sample<float>(density, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.size()));
  state.counters["extended_share"] = static_cast<double>(sampler.counters().extended) /
                                     static_cast<double>(sampler.counters().draws);
}

void BM_MappedPool(benchmark::State& state, bool cold) {
  const std::string path = "shs_mapped_pool_bench.shseq";
  BakeOptions o;
  o.domain = Domain::kSphere;
  o.degree = kDegree;
  o.candidates = 1 << 20;
  SequenceSet::Bake(o)->Save(path);
  const auto set = SequenceSet::Load(path);
  const Density density(set, peers::RandomCoefficients(kDegree, 5));
  Sampler sampler(set, 1);
  std::vector<Vector3f> out(1 << 20);
  for (auto _ : state) {
    if (cold) {
      state.PauseTiming();
      set->ReleaseResident();
      state.ResumeTiming();
    }
    sampler.SampleDirections<float>(density, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.size()));
  state.counters["file_bytes"] = static_cast<double>(set->memory_bytes());
  std::filesystem::remove(path);
}

BENCHMARK_CAPTURE(BM_SceneBake, plan, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_SceneBake, uniform, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Exhaustion, wrap, Exhaustion::kWrap);
BENCHMARK_CAPTURE(BM_Exhaustion, extend, Exhaustion::kExtend);
BENCHMARK_CAPTURE(BM_MappedPool, warm, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_MappedPool, cold, true)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace shs

BENCHMARK_MAIN();
