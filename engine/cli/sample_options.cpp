// `shs sample`'s options and output format (sample_options.h).
#include "sample_options.h"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <vector>

#include "command.h"
#include "common.h"
#include "shs/profile.h"

namespace shs::cli {

void AddSampleOptions(CLI::App* app, SampleOptions& o) {
  app->add_option("--sequences", o.sequences, "Baked .shseq file")->required();
  app->add_option("--coeffs", o.coeffs,
                  "Coefficient file: (L+1)^2 numbers, i = l(l+1)+m, # comments")
      ->required();
  app->add_option("--count", o.count, "Number of samples")
      ->check(Integer())
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40))
      ->required();
  AddChoice(app, "--mode", o.mode, ModeNames(), "Sampling mode");
  AddChoice(app, "--proposal", o.proposal, ProposalNames(),
            "Proposal: signed lobes, the kernel mixture (sphere, degree <= 32, a set baked with "
            "--kernel-candidates; mixture and exact modes), the tent (mixture mode), the "
            "certified bound with its squeeze (exact mode), or auto: "
            "in mixture mode the tent where it is predicted more accurate per second, else "
            "whichever is predicted cheaper for --count samples");
  AddCallerNs(app, o.caller_ns,
              "What the consumer spends on the vector and its --count samples, in ns: auto "
              "weighs the proposals' variance against it");
  app->add_option("--tent-rings", o.tent_rings,
                  "The tent proposal's ring count R (0: max(10, ceil(1.25 (L + 1))))")
      ->check(Integer())
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app->add_option(
         "--bound-rings", o.bound_rings,
         "The bound proposal's ring count R (0: max(ceil(pi L), k (L + 1)), k = 10 up to L = 16, "
         "12 above)")
      ->check(Integer())
      ->check(CLI::Range(0, 1448))
      ->capture_default_str();
  app->add_option("--stream", o.stream,
                  "Stream id: the output is this stream's first --count samples, for any "
                  "--threads")
      ->check(Integer())
      ->capture_default_str();
  AddPartition(app, o.partition);
  app->add_option("--threads", o.threads, "Threads (0: all)")
      ->check(Integer())
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app->add_option(
      "--profile", o.profile,
      "A profile (fast, balanced, exact, or a .json path) for --mode, --prune and --exhaustion; "
      "options given win");
  app->add_option("--prune", o.prune,
                  "Drop lobes below this share of the proposal mass W (the density sampled "
                  "and its pdfs are then the pruned ones)")
      ->check(Real())
      ->check(CLI::Range(0.0, 0.999999))
      ->capture_default_str();
  AddChoice(app, "--exhaustion", o.exhaustion, ExhaustionNames(),
            "When a stream has used every stored sample of a lobe");
  app->add_option("--format", o.format,
                  "csv (x,y,z,pdf, 9 digits) or f32 (little-endian float32 x, y, z, pdf)")
      ->check(CLI::IsMember({"csv", "f32"}))
      ->capture_default_str();
  app->add_option("--out", o.out, "Output file")->required();
}

void ApplySampleProfile(SampleOptions& o, const CLI::App& app) {
  if (o.profile.empty()) return;
  const Profile profile = FindProfile(o.profile);
  if (app.count("--mode") == 0 && profile.mode) o.mode = *profile.mode;
  if (app.count("--prune") == 0 && profile.prune) o.prune = *profile.prune;
  if (app.count("--exhaustion") == 0 && profile.exhaustion) o.exhaustion = *profile.exhaustion;
}

DensityOptions SampleDensityOptions(const SampleOptions& o) {
  return {o.mode,       o.prune,     o.proposal,   static_cast<double>(o.count),
          o.tent_rings, o.caller_ns, o.bound_rings};
}

SamplerOptions SampleSamplerOptions(const SampleOptions& o) {
  SamplerOptions options;
  options.exhaustion = o.exhaustion;
  options.partition = o.partition;
  return options;
}

void ReportPruning(const Density& density) {
  if (density.pruned_lobes() == 0) return;
  std::fprintf(stderr, "sample: pruning dropped %zu lobes, %.3g%% of the proposal mass\n",
               density.pruned_lobes(), 100 * density.pruned_fraction());
}

uint64_t ChunkDraws(int threads) {
  // --threads 0 runs as many threads as oneTBB's default arena, so the chunk counts those.
  const auto cores =
      static_cast<uint64_t>(threads > 0 ? threads : tbb::info::default_concurrency());
  return std::min(uint64_t{1} << 20, (uint64_t{1} << 16) * cores);
}

namespace {

// One csv line per sample. std::to_chars in general format at precision 9 writes what printf's
// %.9g does (the standard defines it so), about 1.8x faster than snprintf.
void FormatCsv(std::span<const DirectionSample<double>> samples, std::string& out) {
  char line[128];
  for (const auto& s : samples) {
    char* at = line;
    for (const double v : {s.x, s.y, s.z, s.pdf}) {
      at = std::to_chars(at, line + sizeof line, v, std::chars_format::general, 9).ptr;
      *at++ = ',';
    }
    at[-1] = '\n';
    out.append(line, static_cast<size_t>(at - line));
  }
}

}  // namespace

void FormatSamples(const std::string& format, std::span<const DirectionSample<double>> samples,
                   std::string& out, int threads) {
  if (format == "csv") {
    // Lines differ in length: pieces formatted on the threads, then joined in order.
    constexpr size_t kPiece = 8192;
    const size_t pieces = (samples.size() + kPiece - 1) / kPiece;
    if (threads == 1 || pieces < 2) {
      FormatCsv(samples, out);
      return;
    }
    std::vector<std::string> text(pieces);
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(size_t{0}, pieces, [&](size_t p) {
        FormatCsv(samples.subspan(p * kPiece, std::min(kPiece, samples.size() - p * kPiece)),
                  text[p]);
      });
    });
    for (const std::string& t : text) out += t;
    return;
  }
  const size_t begin = out.size();
  out.resize(begin + 4 * sizeof(float) * samples.size());
  char* to = out.data() + begin;
  for (const auto& s : samples) {
    const float record[4] = {static_cast<float>(s.x), static_cast<float>(s.y),
                             static_cast<float>(s.z), static_cast<float>(s.pdf)};
    std::memcpy(to, record, sizeof record);
    to += sizeof record;
  }
}

}  // namespace shs::cli
