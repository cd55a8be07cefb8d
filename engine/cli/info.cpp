// `shs info`: what a .shseq file holds.
#include <cstdio>
#include <memory>
#include <string>

#include "command.h"
#include "shs/sequence.h"

namespace shs::cli {
namespace {

struct InfoOptions {
  std::string file;
};

int RunInfo(const InfoOptions& o) {
  const auto set = SequenceSet::Load(o.file);
  const uint64_t samples = set->total_samples(), bytes = set->memory_bytes();
  uint64_t skip_bytes = 0, candidates = 0;
  for (size_t k = 0; k < set->lobe_count(); ++k) {
    skip_bytes += set->lobe(k).bytes;
    candidates += set->lobe(k).candidates;
  }
  std::printf("%s: shs sequence set, %s, degree %d, generator %s, seed %llu\n", o.file.c_str(),
              DomainName(set->domain()), set->degree(), GeneratorKindName(set->generator()),
              static_cast<unsigned long long>(set->seed()));
  std::printf(
      "%zu lobes, %llu candidates, %llu samples (acceptance %.4f), %llu bytes: "
      "%.4f bytes per sample (%.2f%% beyond one byte each)\n",
      set->lobe_count(), static_cast<unsigned long long>(candidates),
      static_cast<unsigned long long>(samples), candidates ? double(samples) / candidates : 0.0,
      static_cast<unsigned long long>(bytes), samples ? double(bytes) / samples : 0.0,
      samples ? 100.0 * (double(bytes) - samples) / samples : 0.0);
  std::printf("checkpoint every %u samples; skip bytes %llu (escapes %.3f%%)\n\n",
              set->checkpoint_interval(), static_cast<unsigned long long>(skip_bytes),
              samples ? 100.0 * (double(skip_bytes) - samples) / samples : 0.0);
  std::printf("%-12s %14s %14s %10s %12s %14s %14s\n", "lobe", "candidates", "samples", "accepted",
              "bytes", "mass", "bound");
  for (size_t k = 0; k < set->lobe_count(); ++k) {
    const StoredLobe l = set->lobe(k);
    const std::string name = l.kind == LobeKind::kKernel
                                 ? "kernel^" + std::to_string(l.id.index) + "^2"
                                 : LobeName(l.id);
    std::printf("%-12s %14llu %14llu %10.4f %12llu %14.9g %14.9g\n", name.c_str(),
                static_cast<unsigned long long>(l.candidates),
                static_cast<unsigned long long>(l.samples), double(l.samples) / l.candidates,
                static_cast<unsigned long long>(l.bytes), l.mass, l.bound);
  }
  return 0;
}

}  // namespace

Command AddInfoCommand(CLI::App& parent) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* app = parent.add_subcommand("info", "Describe a .shseq file: header and lobes");
  app->add_option("file", o->file, "The .shseq file")->required();
  return {app, [o] { return RunInfo(*o); }};
}

}  // namespace shs::cli
