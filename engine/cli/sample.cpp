// `shs sample`: draw samples of a coefficient vector from a baked set.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "common.h"
#include "shs/coefficients.h"
#include "shs/error.h"
#include "shs/file.h"
#include "shs/sampler.h"

namespace shs::cli {
namespace {

struct SampleOptions {
  std::string sequences, coeffs, out, format = "csv";
  uint64_t count = 0, stream = 0;
  StreamPartition partition;
  SampleMode mode = SampleMode::kExact;
  Proposal proposal = Proposal::kAuto;
  Exhaustion exhaustion = Exhaustion::kWrap;
  int threads = 0;
  int tent_rings = 0;
  int bound_rings = 0;
  double caller_ns = 0;
  double prune = 0;
  std::string profile;
};

void WriteSamples(AtomicFile& file, const std::string& format,
                  std::span<const DirectionSample<double>> samples) {
  if (format == "csv") {
    for (const auto& s : samples) {
      std::fprintf(file.stream(), "%.9g,%.9g,%.9g,%.9g\n", s.x, s.y, s.z, s.pdf);
    }
    return;
  }
  std::vector<float> records(4 * samples.size());
  for (size_t k = 0; k < samples.size(); ++k) {
    records[4 * k] = static_cast<float>(samples[k].x);
    records[4 * k + 1] = static_cast<float>(samples[k].y);
    records[4 * k + 2] = static_cast<float>(samples[k].z);
    records[4 * k + 3] = static_cast<float>(samples[k].pdf);
  }
  file.Write(records.data(), records.size() * sizeof(float));
}

int RunSample(SampleOptions o, const CLI::App& app) {
  if (!o.profile.empty()) {  // the profile's knobs, where no option set them
    const Profile profile = FindProfile(o.profile);
    if (app.count("--mode") == 0 && profile.mode) o.mode = *profile.mode;
    if (app.count("--prune") == 0 && profile.prune) o.prune = *profile.prune;
    if (app.count("--exhaustion") == 0 && profile.exhaustion) o.exhaustion = *profile.exhaustion;
  }
  const auto set = SequenceSet::Load(o.sequences);
  const std::vector<double> coeffs = ReadCoefficients(o.coeffs);
  // One vector serves all --count samples: kAuto weighs the kernels' setup against them.
  const Density density(set, coeffs,
                        DensityOptions{o.mode, o.prune, o.proposal, static_cast<double>(o.count),
                                       o.tent_rings, o.caller_ns, o.bound_rings});
  if (density.pruned_lobes() > 0) {
    std::fprintf(stderr, "sample: pruning dropped %zu lobes, %.3g%% of the proposal mass\n",
                 density.pruned_lobes(), 100 * density.pruned_fraction());
  }
  InstallInterruptHandler();
  AtomicFile file(o.out);
  if (o.format == "csv") std::fprintf(file.stream(), "x,y,z,pdf\n");
  SamplerOptions options;
  options.exhaustion = o.exhaustion;
  options.partition = o.partition;
  // One stream, continued chunk after chunk: the file is its first --count samples whatever
  // the chunk size and --threads.
  Sampler sampler(set, o.stream, options);
  constexpr uint64_t kChunk = uint64_t{1} << 20;
  std::vector<DirectionSample<double>> samples;
  Progress progress("sample", static_cast<double>(o.count));
  const auto start = std::chrono::steady_clock::now();
  for (uint64_t done = 0; done < o.count; done += kChunk) {
    if (interrupted) {
      progress.Finish();
      std::fprintf(stderr, "shs: error: sample: interrupted; nothing was written\n");
      return kInterruptedExit;
    }
    samples.resize(static_cast<size_t>(std::min(kChunk, o.count - done)));
    sampler.SampleParallel<double>(density, samples, o.threads);
    WriteSamples(file, o.format, samples);
    progress.Update(double(done + samples.size()) / o.count);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Finish();
  file.Commit();
  const SamplerCounters counters = sampler.counters();
  std::fprintf(stderr,
               "sample: %llu samples in %.3f s (%.3g M/s), mode %s, proposal %s, acceptance "
               "%.4f, rejections %llu, wraps %llu, extended %llu\n",
               static_cast<unsigned long long>(counters.samples), seconds,
               counters.samples / std::max(seconds, 1e-9) * 1e-6, SampleModeName(o.mode),
               ProposalName(density.proposal()), density.Acceptance(),
               static_cast<unsigned long long>(counters.rejections),
               static_cast<unsigned long long>(counters.wraps),
               static_cast<unsigned long long>(counters.extended));
  WarnRepeats("sample", counters, sampler.BusiestPool(), *set, o.count);
  return 0;
}

}  // namespace

Command AddSampleCommand(CLI::App& parent) {
  auto o = std::make_shared<SampleOptions>();
  CLI::App* app = parent.add_subcommand("sample", "Draw samples of a coefficient vector");
  app->add_option("--sequences", o->sequences, "Baked .shseq file")->required();
  app->add_option("--coeffs", o->coeffs,
                  "Coefficient file: (L+1)^2 numbers, i = l(l+1)+m, # comments")
      ->required();
  app->add_option("--count", o->count, "Number of samples")
      ->check(Integer())
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40))
      ->required();
  AddChoice(app, "--mode", o->mode, ModeNames(), "Sampling mode");
  AddChoice(app, "--proposal", o->proposal, ProposalNames(),
            "Proposal: signed lobes, the kernel mixture (sphere, degree <= 32, a set baked with "
            "--kernel-candidates; mixture and exact modes), the tent (mixture mode), the "
            "certified bound with its squeeze (exact mode), or auto: "
            "in mixture mode the tent where it is predicted more accurate per second, else "
            "whichever is predicted cheaper for --count samples");
  AddCallerNs(app, o->caller_ns,
              "What the consumer spends on the vector and its --count samples, in ns: auto "
              "weighs the proposals' variance against it");
  app->add_option("--tent-rings", o->tent_rings,
                  "The tent proposal's ring count R (0: max(10, ceil(1.25 (L + 1))))")
      ->check(Integer())
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app->add_option(
         "--bound-rings", o->bound_rings,
         "The bound proposal's ring count R (0: max(ceil(pi L), k (L + 1)), k = 10 up to L = 16, "
         "12 above)")
      ->check(Integer())
      ->check(CLI::Range(0, 1448))
      ->capture_default_str();
  app->add_option("--stream", o->stream,
                  "Stream id: the output is this stream's first --count samples, for any "
                  "--threads")
      ->check(Integer())
      ->capture_default_str();
  AddPartition(app, o->partition);
  app->add_option("--threads", o->threads, "Threads (0: all)")
      ->check(Integer())
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app->add_option(
      "--profile", o->profile,
      "A profile (fast, balanced, exact, or a .json path) for --mode, --prune and --exhaustion; "
      "options given win");
  app->add_option("--prune", o->prune,
                  "Drop lobes below this share of the proposal mass W (the density sampled "
                  "and its pdfs are then the pruned ones)")
      ->check(Real())
      ->check(CLI::Range(0.0, 0.999999))
      ->capture_default_str();
  AddChoice(app, "--exhaustion", o->exhaustion, ExhaustionNames(),
            "When a stream has used every stored sample of a lobe");
  app->add_option("--format", o->format,
                  "csv (x,y,z,pdf, 9 digits) or f32 (little-endian float32 x, y, z, pdf)")
      ->check(CLI::IsMember({"csv", "f32"}))
      ->capture_default_str();
  app->add_option("--out", o->out, "Output file")->required();
  return {app, [o, app] { return RunSample(*o, *app); }};
}

}  // namespace shs::cli
