// `shs sample`: draw samples of a coefficient vector from a baked set.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "common.h"
#include "sample_options.h"
#include "shs/coefficients.h"
#include "shs/error.h"
#include "shs/file.h"
#include "shs/sampler.h"

namespace shs::cli {
namespace {

int RunSample(SampleOptions o, const CLI::App& app) {
  ApplySampleProfile(o, app);
  const auto set = SequenceSet::Load(o.sequences);
  const Density density(set, ReadCoefficients(o.coeffs), SampleDensityOptions(o));
  ReportPruning(density);
  InstallInterruptHandler();
  AtomicFile file(o.out);
  std::string bytes = o.format == "csv" ? kCsvHeader : "";
  // One stream, continued chunk after chunk: the file is its first --count samples whatever
  // the chunk size and --threads.
  Sampler sampler(set, o.stream, SampleSamplerOptions(o));
  const uint64_t chunk = ChunkDraws(o.threads);
  std::vector<DirectionSample<double>> samples;
  Progress progress("sample", static_cast<double>(o.count));
  const auto start = std::chrono::steady_clock::now();
  for (uint64_t done = 0; done < o.count; done += chunk) {
    if (interrupted) {
      progress.Finish();
      std::fprintf(stderr, "shs: error: sample: interrupted; nothing was written\n");
      return kInterruptedExit;
    }
    samples.resize(static_cast<size_t>(std::min(chunk, o.count - done)));
    sampler.SampleParallel<double>(density, samples, o.threads);
    FormatSamples(o.format, samples, bytes, o.threads);
    file.Write(bytes.data(), bytes.size());
    bytes.clear();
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
  AddSampleOptions(app, *o);
  return {app, [o, app] { return RunSample(*o, *app); }};
}

}  // namespace shs::cli
