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
#include <array>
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

constexpr uint64_t kBlock = 4096;  // ranks split rounds at multiples of this

// A round's draws for `remaining` samples at `per_sample` draws each, at most `rank_draws` (as
// shs sample's chunks) per rank: exact mode adds a margin of four standard deviations, so that
// the last round nearly always ends the run.
uint64_t RoundDraws(uint64_t remaining, double per_sample, bool exact, int ranks,
                    uint64_t rank_draws) {
  const uint64_t most = rank_draws * static_cast<uint64_t>(ranks);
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

// One run: the inputs every rank loaded, where the stream stands at the round's start, and
// this rank's buffers, kept from round to round.
class Run {
 public:
  Run(const World& world, const SampleOptions& o, const SequenceSet& set, const Density& density,
      Sampler& sampler)
      : world_(world),
        o_(o),
        density_(density),
        sampler_(sampler),
        exact_(density.mode() == SampleMode::kExact),
        per_sample_(exact_ ? 1 / std::max(density.Acceptance(), 1e-12) : 1.0),
        rank_draws_(cli::ChunkDraws(o.threads)),
        round_{0, std::vector<uint64_t>(set.lobe_count(), 0)},
        total_(set.lobe_count()) {
    // Room for a round's most bytes (a csv line has at most 4 x 16 characters), reserved once:
    // regrowing it would touch fresh pages round after round.
    bytes_.reserve(rank_draws_ * (o.format == "csv" ? 64 : 16));
  }

  // Rounds until --count samples are written; returns the draws taken.
  uint64_t All(SharedFile& file, uint64_t written) {
    cli::Progress progress("sample", static_cast<double>(o_.count));
    uint64_t produced = 0;
    while (produced < o_.count) {
      produced += Round(file, o_.count - produced, written);
      if (world_.root()) progress.Update(static_cast<double>(produced) / o_.count);
    }
    progress.Finish();
    return drawn_;
  }

  double sampling = 0, writing = 0;  // this rank's seconds: counting and sampling; the rest

 private:
  // One round for `remaining` samples, written from byte `written` on (advanced); returns the
  // samples it wrote, all ranks together.
  uint64_t Round(SharedFile& file, uint64_t remaining, uint64_t& written) {
    const int ranks = world_.size(), rank = world_.rank();
    const uint64_t draws = RoundDraws(remaining, per_sample_, exact_, ranks, rank_draws_);
    const uint64_t first = round_.draw + Split(draws, rank, ranks);
    const uint64_t mine = round_.draw + Split(draws, rank + 1, ranks) - first;
    const auto t0 = std::chrono::steady_clock::now();
    // One rank's sampler already stands where its range starts: nothing to count or exchange.
    const bool alone = ranks == 1;
    if (!alone) {
      world_.Agree([&] { counts_ = sampler_.CountPicks(density_, first, mine, o_.threads); });
      world_.ExclusiveScan(counts_, total_);
    }
    size_t taken = 0;
    world_.Agree([&] {
      if (!alone) {
        StreamPosition at{first, round_.taken};
        for (size_t k = 0; k < counts_.size(); ++k) at.taken[k] += counts_[k];
        sampler_.Seek(at);
      }
      // Grown, never shrunk: its pages are touched once for the run.
      if (samples_.size() < mine) samples_.resize(mine);
      taken = sampler_.SampleDraws<double>(density_, mine, samples_, o_.threads);
      InjectedFailure(rank);
    });
    const auto t1 = std::chrono::steady_clock::now();
    uint64_t round_samples = 0;
    const uint64_t before = world_.ExclusiveScan(taken, &round_samples);
    const size_t keep = before >= remaining ? 0 : std::min<uint64_t>(taken, remaining - before);
    bytes_.clear();
    cli::FormatSamples(o_.format, std::span(samples_).first(keep), bytes_, o_.threads);
    uint64_t round_bytes = 0;
    const uint64_t offset = written + world_.ExclusiveScan(bytes_.size(), &round_bytes);
    world_.Agree([&] { file.WriteAt(offset, bytes_); });
    sampling += std::chrono::duration<double>(t1 - t0).count();
    writing += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    written += round_bytes;
    drawn_ += draws;
    accepted_ += round_samples;
    if (exact_ && accepted_ >= 16) per_sample_ = static_cast<double>(drawn_) / accepted_;
    round_.draw += draws;
    if (!alone) {
      for (size_t k = 0; k < total_.size(); ++k) round_.taken[k] += total_[k];
    }
    return std::min(round_samples, remaining);
  }

  const World& world_;
  const SampleOptions& o_;
  const Density& density_;
  Sampler& sampler_;
  bool exact_;
  double per_sample_;
  uint64_t rank_draws_;
  StreamPosition round_;
  std::vector<uint64_t> counts_, total_;
  std::vector<DirectionSample<double>> samples_;
  std::string bytes_;
  uint64_t drawn_ = 0, accepted_ = 0;
};

// shs sample's warning when samples repeated. The last rank's sampler stands where the stream
// ends (each Seek gave it every lobe's t), so its counters and busiest pool are the stream's;
// rank 0 prints them. In exact mode they include the last round's look-ahead.
void RepeatWarning(const World& world, const Sampler& sampler, const SequenceSet& set,
                   uint64_t drawn, uint64_t count) {
  const SamplerCounters c = sampler.counters();
  const PoolUse busiest = sampler.BusiestPool();
  std::array<uint64_t, 7> fields = {c.reused,
                                    c.wraps,
                                    static_cast<uint64_t>(busiest.lobe.index),
                                    static_cast<uint64_t>(busiest.lobe.sign),
                                    busiest.kernel ? 1u : 0u,
                                    busiest.draws,
                                    busiest.segment};
  MPI_Bcast(fields.data(), static_cast<int>(fields.size()), MPI_UINT64_T, world.size() - 1,
            MPI_COMM_WORLD);
  if (!world.root()) return;
  SamplerCounters stream;
  stream.reused = fields[0];
  stream.wraps = fields[1];
  stream.draws = drawn;
  const PoolUse pool{{static_cast<int>(fields[2]), static_cast<Sign>(fields[3])},
                     fields[4] != 0,
                     fields[5],
                     fields[6]};
  cli::WarnRepeats("sample", stream, pool, set, count);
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
    world.Agree([&] { file.WriteAt(0, world.root() ? std::span(header) : std::span<char>()); });
    written = header.size();
  }
  Run run(world, o, *set, *density, *sampler);
  const uint64_t drawn = run.All(file, written);
  // Timed as shs sample times itself: from the first draw to the last bytes written.
  const double seconds =
      world.Max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  file.Commit();
  // Where the time went, on the slowest rank: counting and sampling, then formatting and
  // writing (with the waits for the others at each round's scans).
  const double sampling = world.Max(run.sampling), writing = world.Max(run.writing);
  if (world.root()) {
    std::fprintf(stderr,
                 "sample: %llu samples in %.3f s (%.3g M/s) on %d ranks, mode %s, proposal %s, "
                 "acceptance %.4f, draws %llu (the last round's past the last sample included); "
                 "sampling %.3f s, writing %.3f s\n",
                 static_cast<unsigned long long>(o.count), seconds,
                 o.count / std::max(seconds, 1e-9) * 1e-6, world.size(), SampleModeName(o.mode),
                 ProposalName(density->proposal()), density->Acceptance(),
                 static_cast<unsigned long long>(drawn), sampling, writing);
  }
  RepeatWarning(world, *sampler, *set, drawn, o.count);
  return 0;
}

}  // namespace shs::mpi
