// The streams through the path users run: the README's workflow (project a real map, scene,
// plan, bake --plan) and `shs sample` into f32 files. 2^20 samples per run with pools holding
// about 20 times the draws: not one direction twice, a fit to the density they claim, the
// same bytes for --threads 1 and 2, and those of one Sampler's stream; 64 --partition runs
// that never share a sample.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "sampling.h"
#include "shs/coefficients.h"
#include "shs/plan.h"
#include "shs/sampler.h"
#include "support.h"

namespace shs {
namespace {

constexpr const char* kWorld = "/usr/share/blender/datafiles/studiolights/world/";

// Runs `shs ARGS`, stderr to `log`; fails the test on a non-zero exit.
void Shs(const std::string& args, const std::string& log = "/dev/null") {
  const std::string command = std::string(SHS_BINARY) + " " + args + " 2>" + log + " >/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

std::vector<DirectionSample<float>> ReadF32(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  std::vector<DirectionSample<float>> s(bytes.size() / sizeof(DirectionSample<float>));
  std::memcpy(s.data(), bytes.data(), s.size() * sizeof(DirectionSample<float>));
  return s;
}

// The samples that are not `serial`'s written as float.
size_t DifferFromFloat(const std::vector<DirectionSample<float>>& samples,
                       const std::vector<DirectionSample<double>>& serial) {
  size_t different = 0;
  for (size_t k = 0; k < samples.size(); ++k) {
    different += samples[k].x != static_cast<float>(serial[k].x) ||
                 samples[k].y != static_cast<float>(serial[k].y) ||
                 samples[k].z != static_cast<float>(serial[k].z) ||
                 samples[k].pdf != static_cast<float>(serial[k].pdf);
  }
  return different;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A map projected by `shs project`, a one-vector scene, and a set planned with its pools
// holding `factor` times the draws of `samples` samples (by `shs plan`'s rule, for `proposal`).
struct Workflow {
  Workflow(const char* map, const char* domain, int degree, const char* mode, double samples,
           double factor, uint64_t min_samples = 64, Proposal proposal = Proposal::kAuto)
      : coeffs(test::TempPath("c.txt")), set(test::TempPath("set.shseq")) {
    const std::string scene = test::TempPath("v.shscene"), plan = test::TempPath("p.plan");
    Shs(std::string("project ") + kWorld + map + " --domain " + domain + " --degree " +
        std::to_string(degree) + " --out " + coeffs);
    Shs("scene " + coeffs + " --out " + scene);
    PlanOptions o;
    o.samples_per_vector = samples;
    o.mode = std::string(mode) == "exact" ? SampleMode::kExact : SampleMode::kMixture;
    o.min_samples = min_samples;
    o.proposal = proposal;
    const double draws = MakePlan(scene, o).total_draws();
    Shs("plan --scene " + scene + " --samples-per-vector " + std::to_string(samples) + " --mode " +
        mode + " --proposal " + ProposalName(proposal) + " --min-samples " +
        std::to_string(min_samples) + " --budget-bytes " +
        std::to_string(static_cast<uint64_t>(factor * draws * 1.01) + 4096) + " --out " + plan);
    Shs("bake --plan " + plan + " --out " + set);
    std::remove(scene.c_str());
    std::remove(plan.c_str());
  }
  ~Workflow() {
    std::remove(coeffs.c_str());
    std::remove(set.c_str());
  }
  std::string Sample(const std::string& args, const std::string& name) const {
    std::string out = test::TempPath(name);
    Shs("sample --sequences " + set + " --coeffs " + coeffs + " --format f32 " + args + " --out " +
        out);
    return out;
  }
  std::string coeffs, set;
};

TEST(CliStreams, SamplesNeverRepeatFitAndIgnoreThreads) {
  struct Case {
    const char* map;
    const char* domain;
    int degree;
  };
  for (const Case c : {Case{"forest.exr", "sphere", 2}, Case{"courtyard.exr", "hemisphere", 6}}) {
    // The CLI's default proposal (auto: the tent in mixture mode for this many samples) and
    // the lobes.
    for (const auto& [mode, proposal] :
         {std::pair{"mixture", Proposal::kAuto}, std::pair{"mixture", Proposal::kLobes},
          std::pair{"exact", Proposal::kAuto}}) {
      SCOPED_TRACE(std::string(c.map) + " " + mode + " " + ProposalName(proposal));
      const size_t n = size_t{1} << 20;
      const Workflow w(c.map, c.domain, c.degree, mode, n, 20, 64, proposal);
      const std::string args = "--count " + std::to_string(n) + " --mode " + mode + " --proposal " +
                               ProposalName(proposal) + " --stream 3";
      const std::string one = w.Sample(args + " --threads 1", "one.f32");
      const std::string two = w.Sample(args + " --threads 2", "two.f32");
      EXPECT_EQ(Slurp(one), Slurp(two));
      const auto samples = ReadF32(one);
      ASSERT_EQ(samples.size(), n);
      EXPECT_EQ(test::Repeats(samples), 0u);
      // One Sampler's first n samples of the same stream, in double, written as float.
      const auto set = SequenceSet::Load(w.set);
      const Density density(
          set, ReadCoefficients(w.coeffs),
          DensityOptions{std::string(mode) == "exact" ? SampleMode::kExact : SampleMode::kMixture,
                         0, proposal, static_cast<double>(n)});
      if (std::string(mode) == "mixture" && proposal == Proposal::kAuto) {
        EXPECT_EQ(density.proposal(), Proposal::kTent);
      }
      const auto serial = test::Draw<double>(density, n, 3);
      EXPECT_EQ(DifferFromFloat(samples, serial), 0u);
      EXPECT_GT(test::PValue(density, samples, std::string(mode) == "mixture"),
                test::kChiSquareAlpha);
      std::remove(one.c_str());
      std::remove(two.c_str());
    }
  }
}

TEST(CliStreams, PartitionsNeverShareASample) {
  constexpr int kParts = 64;
  const size_t each = size_t{1} << 14;
  const Workflow w("forest.exr", "sphere", 2, "exact", double(kParts) * each, 4, 16 * kParts);
  std::vector<DirectionSample<float>> all;
  for (int i = 0; i < kParts; ++i) {
    const std::string part = w.Sample("--count " + std::to_string(each) + " --partition " +
                                          std::to_string(i) + "/" + std::to_string(kParts),
                                      "part.f32");
    const auto s = ReadF32(part);
    ASSERT_EQ(s.size(), each);
    all.insert(all.end(), s.begin(), s.end());
    std::remove(part.c_str());
  }
  EXPECT_EQ(test::Repeats(all), 0u);
  const Density density(SequenceSet::Load(w.set), ReadCoefficients(w.coeffs), SampleMode::kExact);
  EXPECT_GT(test::PValue(density, all, false), test::kChiSquareAlpha);
}

// A set too small for the count: the run says so, with a remedy.
TEST(CliStreams, RepeatsAreReported) {
  const Workflow w("forest.exr", "sphere", 2, "mixture", 1 << 16, 0.25);
  const std::string log = test::TempPath("log.txt");
  const std::string out = test::TempPath("s.f32");
  Shs("sample --sequences " + w.set + " --coeffs " + w.coeffs + " --count 65536 --mode mixture " +
          "--format f32 --out " + out,
      log);
  const std::string err = Slurp(log);
  EXPECT_NE(err.find("sample: warning: "), std::string::npos) << err;
  EXPECT_NE(err.find("reused stored samples"), std::string::npos) << err;
  EXPECT_NE(err.find("bake with --candidates >= "), std::string::npos) << err;
  EXPECT_GT(test::Repeats(ReadF32(out)), 0u);
  std::remove(out.c_str());
  std::remove(log.c_str());
}

// A grid proposal (the tent, the bound) through the CLI: a real map projected at `degree`, a
// set of lobe Y_0^0+ alone (the grid's uniforms), 2^20 samples in `mode`: the same bytes on 1
// and 2 threads and as one Sampler's stream, no repeats, a fit to the mode's pdf (the tent's
// own, or f+ / Z+); the other mode refused; `rings_flag` at `rings` is the grid of that R, and
// at `bad_rings` an error naming it, `says`.
struct GridCase {
  const char* map;
  const char* domain;
  int degree;
  SampleMode mode;
  Proposal proposal;
  uint64_t candidates;
  const char* rings_flag;
  int rings, bad_rings;
  const char* says;
};

void CheckGridProposal(const GridCase& c) {
  const std::string name = ProposalName(c.proposal);
  const std::string coeffs = test::TempPath(name + "_c.txt"), set = test::TempPath(name + ".shseq");
  Shs(std::string("project ") + kWorld + c.map + " --domain " + c.domain + " --degree " +
      std::to_string(c.degree) + " --out " + coeffs);
  Shs(std::string("bake --domain ") + c.domain + " --degree " + std::to_string(c.degree) +
      " --lobes 0:0+ --candidates " + std::to_string(c.candidates) + " --out " + set);
  const size_t n = size_t{1} << 20;
  const bool exact = c.mode == SampleMode::kExact;
  const std::string args = "sample --sequences " + set + " --coeffs " + coeffs +
                           " --format f32 --mode " + SampleModeName(c.mode) + " --proposal " +
                           name + " --stream 5 --count " + std::to_string(n);
  const std::string one = test::TempPath(name + "1.f32"), two = test::TempPath(name + "2.f32");
  Shs(args + " --threads 1 --out " + one);
  Shs(args + " --threads 2 --out " + two);
  EXPECT_EQ(Slurp(one), Slurp(two));
  const auto samples = ReadF32(one);
  ASSERT_EQ(samples.size(), n);
  EXPECT_EQ(test::Repeats(samples), 0u);
  const auto loaded = SequenceSet::Load(set);
  const std::vector<double> v = ReadCoefficients(coeffs);
  const Density density(loaded, v, c.mode, 0, c.proposal);
  // One Sampler's stream, in double, written as float (as `shs sample` writes f32).
  EXPECT_EQ(DifferFromFloat(samples, test::Draw<double>(density, n, 5)), 0u);
  EXPECT_GT(test::PValue(density, samples, !exact), test::kChiSquareAlpha);
  const std::string log = test::TempPath(name + "_log.txt");
  const auto fails = [&](const std::string& extra, const std::string& says) {
    const std::string command = std::string(SHS_BINARY) + " " + args + extra + " --out " + one +
                                " 2>" + log + " >/dev/null";
    EXPECT_NE(std::system(command.c_str()), 0) << extra;
    EXPECT_NE(Slurp(log).find("shs: error: " + says), std::string::npos) << Slurp(log);
  };
  fails(exact ? " --mode mixture" : " --mode exact", "");
  // The rings' flag: the grid of that R (a different stream of samples), and a bad R named.
  const std::string rings = test::TempPath(name + "_rings.f32");
  Shs(args + " " + c.rings_flag + " " + std::to_string(c.rings) + " --out " + rings);
  DensityOptions o;
  o.mode = c.mode;
  o.proposal = c.proposal;
  (exact ? o.bound_rings : o.tent_rings) = c.rings;
  EXPECT_EQ(DifferFromFloat(ReadF32(rings), test::Draw<double>(Density(loaded, v, o), n, 5)), 0u);
  fails(std::string(" ") + c.rings_flag + " " + std::to_string(c.bad_rings),
        std::string("sample: Density: ") + c.says);
  for (const std::string& path : {coeffs, set, one, two, log, rings}) std::remove(path.c_str());
}

TEST(CliStreams, TentSamplesFitTheirPdf) {
  CheckGridProposal({"courtyard.exr", "hemisphere", 6, SampleMode::kMixture, Proposal::kTent,
                     1200000, "--tent-rings", 18, 1, "tent_rings 1 is outside"});
}

TEST(CliStreams, BoundSamplesFitTheTarget) {
  CheckGridProposal({"forest.exr", "sphere", 8, SampleMode::kExact, Proposal::kBound, 2000000,
                     "--bound-rings", 40, 20, "bound_rings 20 is outside [26, 1448]"});
}

}  // namespace
}  // namespace shs
