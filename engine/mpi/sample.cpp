// `shs-mpi sample`: `shs sample` across MPI ranks, writing the same file byte for byte.
//
// The stream is cut into rounds of draws, and each round into one contiguous range of draw
// blocks per rank:
// 1. each rank counts its range's lobe picks (picks depend on the draw index alone); an
//    exclusive scan of the counts over the ranks gives each range's start position, and their
//    sum the next round's;
// 2. each rank seeks its sampler there and takes its range's draws: one sample per draw, or in
//    exact mode the accepted ones;
// 3. an exclusive scan of the sample counts says which of them are among the first --count,
//    and one of their formatted sizes where each rank writes them (MPI-IO, one shared file).
// Per round and rank that is two scans of (lobes + 2) numbers and the rank's own bytes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "common.h"
#include "inject.h"
#include "sample_options.h"
#include "shs/coefficients.h"
#include "shs/sampler.h"
#include "world.h"

namespace shs::mpi {
namespace {

using cli::SampleOptions;

constexpr uint64_t kBlock = 4096;                   // ranks split rounds at multiples of this
constexpr uint64_t kRankDraws = uint64_t{1} << 21;  // most draws of a rank in one round

// A round's draws for `remaining` samples at `per_sample` draws each: exact mode adds a margin of
// four standard deviations, so that one round nearly always ends the run.
uint64_t RoundDraws(uint64_t remaining, double per_sample, bool exact, int ranks) {
  const uint64_t most = kRankDraws * static_cast<uint64_t>(ranks);
  if (!exact) return std::min(remaining, most);  // one sample per draw
  const double expected = static_cast<double>(remaining) * per_sample;
  const double want = expected + 4 * std::sqrt(expected * std::max(per_sample - 1, 0.0)) + 64;
  return static_cast<uint64_t>(std::ceil(std::min(want, static_cast<double>(most))));
}

// Rank r's share of a round's draws: the blocks from Split(r) to Split(r + 1).
uint64_t Split(uint64_t draws, int r, int ranks) {
  const uint64_t blocks = (draws + kBlock - 1) / kBlock;
  return std::min(draws, blocks * static_cast<uint64_t>(r) / static_cast<uint64_t>(ranks) * kBlock);
}

}  // namespace

int RunSample(const World& world, SampleOptions o, const CLI::App& app) {
  std::shared_ptr<const SequenceSet> set;
  std::optional<Density> density;
  std::optional<Sampler> sampler;
  world.Agree([&] {
    cli::ApplySampleProfile(o, app);
    set = SequenceSet::Load(o.sequences);
    density.emplace(set, ReadCoefficients(o.coeffs), cli::SampleDensityOptions(o));
    sampler.emplace(set, o.stream, cli::SampleSamplerOptions(o));
    // Exact mode's refusal and Z+, before any work.
    if (density->mode() == SampleMode::kExact) (void)density->NormalizedPositiveMass();
  });
  if (world.root()) cli::ReportPruning(*density);
  SharedFile file(world, o.out);
  const auto start = std::chrono::steady_clock::now();
  uint64_t written = 0;
  if (o.format == "csv") {
    const std::string header = cli::kCsvHeader;
    world.Agree([&] {
      if (world.root()) file.WriteAt(0, header);
    });
    written = header.size();
  }
  const bool exact = density->mode() == SampleMode::kExact;
  double per_sample = exact ? 1 / std::max(density->Acceptance(), 1e-12) : 1.0;
  const int ranks = world.size(), rank = world.rank();
  StreamPosition round{0, std::vector<uint64_t>(set->lobe_count(), 0)};
  std::vector<uint64_t> counts, total(set->lobe_count());
  std::vector<DirectionSample<double>> samples;
  std::string bytes;
  cli::Progress progress("sample", static_cast<double>(o.count));
  uint64_t produced = 0, drawn = 0, accepted = 0;
  while (produced < o.count) {
    const uint64_t remaining = o.count - produced;
    const uint64_t draws = RoundDraws(remaining, per_sample, exact, ranks);
    const uint64_t first = round.draw + Split(draws, rank, ranks);
    const uint64_t mine = round.draw + Split(draws, rank + 1, ranks) - first;
    world.Agree([&] { counts = sampler->CountPicks(*density, first, mine, o.threads); });
    world.ExclusiveScan(counts, total);
    StreamPosition at{first, round.taken};
    for (size_t k = 0; k < counts.size(); ++k) at.taken[k] += counts[k];
    world.Agree([&] {
      sampler->Seek(at);
      samples.clear();
      sampler->SampleDraws<double>(*density, mine, samples, o.threads);
      InjectedFailure(rank);
    });
    uint64_t round_samples = 0;
    const uint64_t before = world.ExclusiveScan(samples.size(), &round_samples);
    const size_t keep =
        before >= remaining ? 0 : std::min<uint64_t>(samples.size(), remaining - before);
    bytes.clear();
    cli::FormatSamples(o.format, std::span(samples).first(keep), bytes);
    uint64_t round_bytes = 0;
    const uint64_t offset = written + world.ExclusiveScan(bytes.size(), &round_bytes);
    world.Agree([&] { file.WriteAt(offset, bytes); });
    written += round_bytes;
    produced += std::min(round_samples, remaining);
    drawn += draws;
    accepted += round_samples;
    if (exact && accepted >= 16) per_sample = static_cast<double>(drawn) / accepted;
    round.draw += draws;
    for (size_t k = 0; k < total.size(); ++k) round.taken[k] += total[k];
    if (world.root()) progress.Update(static_cast<double>(produced) / o.count);
  }
  file.Commit();
  const double seconds =
      world.Max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  progress.Finish();
  if (world.root()) {
    std::fprintf(stderr,
                 "sample: %llu samples in %.3f s (%.3g M/s) on %d ranks, mode %s, proposal %s, "
                 "acceptance %.4f, draws %llu (the last round's past the last sample included)\n",
                 static_cast<unsigned long long>(o.count), seconds,
                 o.count / std::max(seconds, 1e-9) * 1e-6, ranks, SampleModeName(o.mode),
                 ProposalName(density->proposal()), density->Acceptance(),
                 static_cast<unsigned long long>(drawn));
  }
  return 0;
}

}  // namespace shs::mpi
