// The stream is cut into blocks of draws, computed in waves of blocks:
// 1. first pass, in parallel: every draw's lobe pick (counter-hashed words, alias table) and
//    each block's count of picks per lobe; their prefix sums from the stream's position give
//    each lobe's t at each block's first draw;
// 2. second pass, in parallel: each block restarts a stream of its own there (its cursors seek
//    their lobes' samples from the checkpoints) and runs the batch pipeline over its draws,
//    with the picks of the first pass;
// 3. mixture and paper modes write samples in place (one per draw); exact mode's blocks keep
//    their accepted draws, which are concatenated in block order up to the count: the block
//    holding the last sample is then walked once more by the stream itself, up to that
//    sample's draw, so that its cursors and counters stand exactly where Sample's would.
// Waves are sized by the draws expected (exact mode: by the acceptance Z+ / W).
#include "replay/sample_parallel.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "parallel.h"
#include "proposal/proposal.h"
#include "replay/pipeline.h"

namespace shs::detail {
namespace {

constexpr size_t kMinBlock = 4096, kMaxBlock = 65536;
constexpr size_t kWaveDraws = size_t{1} << 20;

// The stored lobes that a density's alias entries draw from, numbered q = 0, 1, ...
struct LobeIndex {
  LobeIndex(const Density& density, size_t lobe_count) {
    std::vector<int> q_of_lobe(lobe_count, -1);
    for (const uint32_t k : density.proposal_density().stored_lobes()) {
      if (q_of_lobe[k] < 0) {
        q_of_lobe[k] = static_cast<int>(lobes.size());
        lobes.push_back(k);
      }
      of_entry.push_back(static_cast<uint32_t>(q_of_lobe[k]));
    }
  }
  std::vector<uint32_t> of_entry;  // alias entry j -> q
  std::vector<uint32_t> lobes;     // q -> stored lobe k
};

struct Worker {
  Worker(const std::shared_ptr<const Replay>& replay, uint64_t id, const SamplerOptions& options)
      : stream(replay, id, options),
        pipeline(replay->hemisphere, replay->kind),
        words(kBatch),
        picks(kBatch) {}
  Stream stream;
  Pipeline pipeline;
  std::vector<uint64_t> words;
  std::vector<uint32_t> picks;  // CountStreamPicks' batch
};

using Workers = tbb::enumerable_thread_specific<Worker>;

// Exact mode's accepted draws of one block, in order, with their offsets in the block.
template <typename T>
struct Accepted {
  std::unique_ptr<RawSample<T>[]> samples;
  std::unique_ptr<uint32_t[]> offsets;
  size_t capacity = 0, count = 0;
  uint64_t candidates = 0;

  // Room for n, uninitialized (what was there is dropped).
  void Reserve(size_t n) {
    if (n <= capacity) return;
    samples = std::make_unique_for_overwrite<RawSample<T>[]>(n);
    offsets = std::make_unique_for_overwrite<uint32_t[]>(n);
    capacity = n;
  }
};

}  // namespace

struct ParallelScratch::Buffers {
  std::vector<uint32_t> picks, counts;  // per draw of a wave; per block and lobe
  std::vector<uint64_t> starts, ends;   // each lobe's t at each block's first draw; after
  std::vector<Accepted<float>> accepted_float;
  std::vector<Accepted<double>> accepted_double;
  std::optional<Workers> workers;
  std::optional<Pipeline> serial;  // one thread, mixture and paper modes

  template <typename T>
  std::vector<Accepted<T>>& accepted() {
    if constexpr (sizeof(T) == 4) {
      return accepted_float;
    } else {
      return accepted_double;
    }
  }
};

ParallelScratch::ParallelScratch() : buffers(std::make_unique<Buffers>()) {}
ParallelScratch::~ParallelScratch() = default;
ParallelScratch::ParallelScratch(ParallelScratch&&) noexcept = default;
ParallelScratch& ParallelScratch::operator=(ParallelScratch&&) noexcept = default;

namespace {

using Buffers = ParallelScratch::Buffers;

// Draws [first, first + draws) in blocks of `block`, the last one possibly shorter.
struct Wave {
  uint64_t first = 0;
  size_t draws = 0, block = 0, blocks = 0;

  Wave(uint64_t first_draw, size_t wave_draws, size_t block_draws)
      : first(first_draw),
        draws(wave_draws),
        block(block_draws),
        blocks((wave_draws + block_draws - 1) / block_draws) {}
  size_t Begin(size_t b) const { return b * block; }
  size_t Size(size_t b) const { return std::min(block, draws - Begin(b)); }
};

// The first pass: buffers.picks, and buffers.starts and .ends from the counts.
void CountPicks(const Stream& head, const Density& density, const LobeIndex& index, const Wave& w,
                Buffers& buffers) {
  const size_t lobes = index.lobes.size();
  if (buffers.picks.size() < w.draws) buffers.picks.resize(w.draws);
  buffers.counts.assign(w.blocks * lobes, 0);
  ParallelFor(size_t{0}, w.blocks, [&](size_t b) {
    std::vector<uint64_t>& words = buffers.workers->local().words;
    uint32_t* picks = buffers.picks.data() + w.Begin(b);
    uint32_t* count = buffers.counts.data() + b * lobes;
    const size_t n = w.Size(b);
    for (size_t begin = 0; begin < n; begin += kBatch) {
      PickAndCount(head, density, w.first + w.Begin(b) + begin, std::min(kBatch, n - begin),
                   index.of_entry.data(), picks + begin, count, words.data());
    }
  });
  buffers.starts.resize(w.blocks * lobes);
  buffers.ends.resize(lobes);
  for (size_t q = 0; q < lobes; ++q) {
    uint64_t t = head.Taken(index.lobes[q]);
    for (size_t b = 0; b < w.blocks; ++b) {
      buffers.starts[b * lobes + q] = t;
      t += buffers.counts[b * lobes + q];
    }
    buffers.ends[q] = t;
  }
}

std::span<const uint64_t> Starts(const Buffers& buffers, const LobeIndex& index, size_t b) {
  const size_t lobes = index.lobes.size();
  return {buffers.starts.data() + b * lobes, lobes};
}

size_t BlockDraws(size_t block, double expected_draws, size_t threads) {
  if (block > 0) return block;
  const double share = expected_draws / static_cast<double>(4 * threads);
  const size_t want = share >= kMaxBlock ? kMaxBlock : std::bit_ceil(static_cast<size_t>(share));
  return std::clamp(want, kMinBlock, kMaxBlock);
}

template <typename T>
void Proposals(Stream& head, const Density& density, const LobeIndex& index,
               std::span<DirectionSample<T>> out, size_t block, Buffers& buffers) {
  const size_t wave_draws = std::max(block, kWaveDraws / block * block);
  std::vector<uint64_t> candidates;
  for (size_t done = 0; done < out.size();) {
    const Wave w(head.draw(), std::min(wave_draws, out.size() - done), block);
    CountPicks(head, density, index, w, buffers);
    candidates.assign(w.blocks, 0);
    ParallelFor(size_t{0}, w.blocks, [&](size_t b) {
      Worker& worker = buffers.workers->local();
      worker.stream.Restart(w.first + w.Begin(b), index.lobes, Starts(buffers, index, b));
      const uint64_t before = worker.stream.counters().candidates;
      worker.pipeline.Proposals<T>(worker.stream, density, w.Size(b),
                                   buffers.picks.data() + w.Begin(b),
                                   {out.data() + done + w.Begin(b), nullptr});
      candidates[b] = worker.stream.counters().candidates - before;
    });
    head.Restart(w.first + w.draws, index.lobes, buffers.ends);
    SamplerCounters& c = head.counters();
    c.samples += w.draws;
    c.draws += w.draws;
    for (const uint64_t n : candidates) c.candidates += n;
    done += w.draws;
  }
}

// One block's rejection runs among its first `consumed` draws: before its first acceptance,
// the longest between two, and after its last (all of them where none was accepted).
struct BlockRuns {
  uint64_t leading = 0, inner = 0, trailing = 0;
  bool any = false;
};

BlockRuns RunsOf(std::span<const uint32_t> offsets, size_t consumed) {
  BlockRuns r;
  if (offsets.empty()) {
    r.trailing = consumed;
    return r;
  }
  r.any = true;
  r.leading = offsets.front();
  for (size_t i = 1; i < offsets.size(); ++i) {
    r.inner = std::max<uint64_t>(r.inner, offsets[i] - offsets[i - 1] - 1);
  }
  r.trailing = consumed - (offsets.back() + 1);
  return r;
}

// The stream's run of rejections continued by a block's: throws kExhausted where a run reached
// the options' limit.
void ContinueRuns(Stream& head, const Density& density, const BlockRuns& r, uint64_t limit) {
  uint64_t& run = head.rejected_in_a_row;
  uint64_t longest = 0;
  if (r.any) {
    longest = std::max({run + r.leading, r.inner, r.trailing});
    run = r.trailing;
  } else {
    run += r.trailing;
    longest = run;
  }
  if (longest >= limit) RejectedInARow(longest, density);
}

// What a wave's blocks [0, take.size()) give: take[j] accepted draws of block j (among its
// first consumed[j]) go to out from at[j] on; runs[j] are block j's rejection runs.
struct WaveTake {
  std::vector<size_t> take, consumed, at;
  std::vector<BlockRuns> runs;

  void Clear() {
    take.clear();
    consumed.clear();
    at.clear();
  }
};

// TakeBlocks' loop body: block j's accepted draws copied out, and its runs. A named type, not a
// lambda, so that the loop's symbols stay short: ThreadSanitizer matches tests/tsan.supp against
// them, and its symbolizer gives up on names of tens of kilobytes.
template <typename T>
struct TakeBlock {
  const std::vector<Accepted<T>>& accepted;
  WaveTake& w;
  DirectionSample<T>* out;

  void operator()(size_t j) const {
    const Accepted<T>& block = accepted[j];
    DirectionSample<T>* to = out + w.at[j];
    for (size_t i = 0; i < w.take[j]; ++i) {
      const RawSample<T>& r = block.samples[i];
      to[i] = {r.x, r.y, r.z, r.pdf};
    }
    w.runs[j] = RunsOf({block.offsets.get(), w.take[j]}, w.consumed[j]);
  }
};

// The blocks of `w` copied into out in parallel, with their runs.
template <typename T>
void TakeBlocks(const std::vector<Accepted<T>>& accepted, WaveTake& w, DirectionSample<T>* out) {
  w.runs.resize(w.take.size());
  ParallelFor(size_t{0}, w.take.size(), TakeBlock<T>{accepted, w, out});
}

// Draws for `remaining` samples at per_sample each, the acceptance being exact (Z+ is known):
// a margin of four standard deviations of the draws those samples take (negative binomial:
// variance E (per_sample - 1) for E expected), so that one wave nearly always holds them. It
// needs no room for an estimate's error, as the serial pipeline's rounds do (RoundDraws).
size_t ExactWaveDraws(size_t remaining, double per_sample, size_t most) {
  const double expected = static_cast<double>(remaining) * per_sample;
  const double want =
      std::ceil(expected + 4 * std::sqrt(expected * std::max(per_sample - 1, 0.0)) + 64);
  return static_cast<size_t>(std::min<double>(want, static_cast<double>(most)));
}

// Exact mode's block j, on the worker's own stream: its accepted draws and candidates.
template <typename T>
void AcceptBlock(Worker& worker, const Density& density, const LobeIndex& index, const Wave& w,
                 size_t j, const Buffers& buffers, Accepted<T>& mine) {
  worker.stream.Restart(w.first + w.Begin(j), index.lobes, Starts(buffers, index, j));
  const uint64_t before = worker.stream.counters().candidates;
  const uint32_t* picks = buffers.picks.data() + w.Begin(j);
  mine.count = 0;
  mine.Reserve(w.Size(j) + 1);  // untouched pages of it cost nothing
  for (size_t begin = 0; begin < w.Size(j); begin += kBatch) {
    const size_t m = std::min(kBatch, w.Size(j) - begin);
    mine.count += worker.pipeline.ExactDraws<T>(
        worker.stream, density, m, picks + begin, mine.samples.get() + mine.count,
        mine.offsets.get() + mine.count, static_cast<uint32_t>(begin));
  }
  mine.candidates = worker.stream.counters().candidates - before;
}

// The stream walks block j itself, up to its draw `consumed`, where Sample would stand.
void WalkBlock(Stream& head, const Density& density, const LobeIndex& index, const Wave& w,
               size_t j, size_t consumed, const Buffers& buffers) {
  std::vector<uint64_t> a(kBatch), b(kBatch);
  head.Restart(w.first + w.Begin(j), index.lobes, Starts(buffers, index, j));
  const uint32_t* picks = buffers.picks.data() + w.Begin(j);
  for (size_t begin = 0; begin < consumed; begin += kBatch) {
    const size_t m = std::min(kBatch, consumed - begin);
    head.Advance(density, m, picks + begin, a.data(), b.data());
  }
}

// Exact mode's passes over wave w: the picks, then every block's accepted draws, in parallel.
template <typename T>
std::vector<Accepted<T>>& AcceptWave(const Stream& head, const Density& density,
                                     const LobeIndex& index, const Wave& w, Buffers& buffers) {
  CountPicks(head, density, index, w, buffers);
  std::vector<Accepted<T>>& accepted = buffers.accepted<T>();
  if (accepted.size() < w.blocks) accepted.resize(w.blocks);
  ParallelFor(size_t{0}, w.blocks, [&](size_t j) {
    AcceptBlock<T>(buffers.workers->local(), density, index, w, j, buffers, accepted[j]);
  });
  return accepted;
}

// per_sample: 1 / the acceptance Z+ / W (at most the options' limit).
template <typename T>
void Exact(Stream& head, const Density& density, const LobeIndex& index,
           std::span<DirectionSample<T>> out, size_t block, size_t threads, Buffers& buffers,
           double per_sample) {
  const uint64_t limit = head.options().max_draws_per_sample;
  const size_t most = std::max(kWaveDraws / 2, block * threads);
  SamplerCounters& c = head.counters();
  size_t produced = 0;
  WaveTake t;
  while (produced < out.size()) {
    const Wave w(head.draw(), ExactWaveDraws(out.size() - produced, per_sample, most), block);
    const std::vector<Accepted<T>>& accepted = AcceptWave<T>(head, density, index, w, buffers);
    // The blocks up to the one holding the last sample (`last`, if this wave has it), what
    // each gives and where its samples go; copied in parallel, then counted in block order.
    t.Clear();
    size_t last = w.blocks;
    for (size_t j = 0, p = produced; j < w.blocks && last == w.blocks; ++j) {
      const size_t need = out.size() - p;
      t.take.push_back(std::min(accepted[j].count, need));
      t.at.push_back(p);
      p += t.take.back();
      if (t.take.back() == need) last = j;
      t.consumed.push_back(j == last ? accepted[j].offsets[need - 1] + 1 : w.Size(j));
    }
    TakeBlocks<T>(accepted, t, out.data());
    for (size_t j = 0; j < t.take.size(); ++j) {
      ContinueRuns(head, density, t.runs[j], limit);
      produced += t.take[j];
      c.draws += t.consumed[j];
      c.rejections += t.consumed[j] - t.take[j];
      if (j != last) {
        c.candidates += accepted[j].candidates;
        continue;
      }
      WalkBlock(head, density, index, w, j, t.consumed[j], buffers);
      c.discarded += w.draws - (w.Begin(j) + t.consumed[j]);
    }
    if (last == w.blocks) head.Restart(w.first + w.draws, index.lobes, buffers.ends);
  }
  c.samples += out.size();
}

// Exact mode over the draw range [head.draw(), + draws): every block's accepted draws written
// to out, in order, and the stream left after the range. Returns their count.
template <typename T>
size_t ExactRange(Stream& head, const Density& density, const LobeIndex& index, uint64_t draws,
                  std::span<DirectionSample<T>> out, size_t block, size_t threads,
                  Buffers& buffers) {
  const uint64_t limit = head.options().max_draws_per_sample;
  const size_t most = std::max(kWaveDraws / 2, block * threads);  // as Exact
  SamplerCounters& c = head.counters();
  size_t written = 0;
  WaveTake t;
  for (uint64_t done = 0; done < draws;) {
    const Wave w(head.draw(), static_cast<size_t>(std::min<uint64_t>(most, draws - done)), block);
    const std::vector<Accepted<T>>& accepted = AcceptWave<T>(head, density, index, w, buffers);
    t.Clear();
    for (size_t j = 0, p = written; j < w.blocks; ++j) {
      t.take.push_back(accepted[j].count);
      t.consumed.push_back(w.Size(j));
      t.at.push_back(p);
      p += accepted[j].count;
    }
    TakeBlocks<T>(accepted, t, out.data());
    for (size_t j = 0; j < w.blocks; ++j) {
      ContinueRuns(head, density, t.runs[j], limit);
      written += t.take[j];
      c.draws += t.consumed[j];
      c.rejections += t.consumed[j] - t.take[j];
      c.candidates += accepted[j].candidates;
    }
    head.Restart(w.first + w.draws, index.lobes, buffers.ends);
    done += w.draws;
  }
  c.samples += written;
  return written;
}

void EnsureWorkers(const Stream& stream, Buffers& buffers) {
  if (!buffers.workers) {
    buffers.workers.emplace([replay = stream.replay_ptr(), id = stream.id(),
                             options = stream.options()] { return Worker(replay, id, options); });
  }
}

}  // namespace

void PickAndCount(const Stream& stream, const Density& density, uint64_t first, size_t n,
                  const uint32_t* q_of_entry, uint32_t* picks, uint32_t* counts, uint64_t* words) {
  stream.Pick(density, first, n, picks, words);
  for (size_t i = 0; i < n; ++i) ++counts[q_of_entry[picks[i]]];
}

template <typename T>
void SampleParallel(Stream& stream, const Density& density, std::span<DirectionSample<T>> out,
                    int threads, size_t block, ParallelScratch& scratch) {
  if (out.empty()) return;
  const bool exact = density.mode() == SampleMode::kExact;
  // Up front, before the threads: exact mode's refusal and Z+ for its pdfs.
  double per_sample = exact ? ExactDrawsPerSample(density, stream.options()) : 1.0;
  if (exact) {
    // With Z+ the acceptance is exact: waves then need no margin for an estimate's error.
    (void)density.NormalizedPositiveMass();
    per_sample = std::min(1 / density.Acceptance(),
                          static_cast<double>(stream.options().max_draws_per_sample));
  }
  const LobeIndex index(density, stream.replay().lobes.size());
  Buffers& buffers = *scratch.buffers;
  EnsureWorkers(stream, buffers);
  WithThreads(threads, [&] {
    const auto concurrency = static_cast<size_t>(tbb::this_task_arena::max_concurrency());
    const size_t draws =
        BlockDraws(block, static_cast<double>(out.size()) * per_sample, concurrency);
    if (exact) {
      Exact<T>(stream, density, index, out, draws, concurrency, buffers, per_sample);
    } else if (concurrency == 1 && block == 0) {
      // One thread gains nothing from blocks; the batch pipeline is the stream's definition.
      if (!buffers.serial) buffers.serial.emplace(stream.replay().hemisphere, stream.replay().kind);
      buffers.serial->Proposals<T>(stream, density, out.size(), nullptr, {out.data(), nullptr});
    } else {
      Proposals<T>(stream, density, index, out, draws, buffers);
    }
  });
}

void CountStreamPicks(const Stream& stream, const Density& density, uint64_t first, uint64_t draws,
                      int threads, std::span<uint64_t> counts, ParallelScratch& scratch) {
  const LobeIndex index(density, stream.replay().lobes.size());
  Buffers& buffers = *scratch.buffers;
  EnsureWorkers(stream, buffers);
  const size_t lobes = index.lobes.size();
  WithThreads(threads, [&] {
    for (uint64_t done = 0; done < draws;) {
      const Wave w(first + done,
                   static_cast<size_t>(std::min<uint64_t>(16 * kWaveDraws, draws - done)),
                   kMaxBlock);
      // Per block, picks reuse the worker's batch of scratch: only the counts are kept.
      buffers.counts.assign(w.blocks * lobes, 0);
      ParallelFor(size_t{0}, w.blocks, [&](size_t b) {
        Worker& worker = buffers.workers->local();
        uint32_t* count = buffers.counts.data() + b * lobes;
        for (size_t begin = 0; begin < w.Size(b); begin += kBatch) {
          PickAndCount(stream, density, w.first + w.Begin(b) + begin,
                       std::min(kBatch, w.Size(b) - begin), index.of_entry.data(),
                       worker.picks.data(), count, worker.words.data());
        }
      });
      for (size_t b = 0; b < w.blocks; ++b) {
        for (size_t q = 0; q < lobes; ++q) counts[index.lobes[q]] += buffers.counts[b * lobes + q];
      }
      done += w.draws;
    }
  });
}

template <typename T>
size_t SampleDraws(Stream& stream, const Density& density, uint64_t draws,
                   std::span<DirectionSample<T>> out, int threads, ParallelScratch& scratch) {
  if (draws == 0) return 0;
  if (density.mode() != SampleMode::kExact) {
    SampleParallel<T>(stream, density, out.first(static_cast<size_t>(draws)), threads, 0, scratch);
    return static_cast<size_t>(draws);
  }
  // Up front, before the threads: exact mode's refusal and Z+ for its pdfs.
  (void)ExactDrawsPerSample(density, stream.options());
  (void)density.NormalizedPositiveMass();
  const LobeIndex index(density, stream.replay().lobes.size());
  Buffers& buffers = *scratch.buffers;
  EnsureWorkers(stream, buffers);
  size_t written = 0;
  WithThreads(threads, [&] {
    const auto concurrency = static_cast<size_t>(tbb::this_task_arena::max_concurrency());
    const size_t block = BlockDraws(0, static_cast<double>(draws), concurrency);
    written = ExactRange<T>(stream, density, index, draws, out, block, concurrency, buffers);
  });
  return written;
}

template void SampleParallel<float>(Stream&, const Density&, std::span<DirectionSample<float>>, int,
                                    size_t, ParallelScratch&);
template void SampleParallel<double>(Stream&, const Density&, std::span<DirectionSample<double>>,
                                     int, size_t, ParallelScratch&);

template size_t SampleDraws<float>(Stream&, const Density&, uint64_t,
                                   std::span<DirectionSample<float>>, int, ParallelScratch&);
template size_t SampleDraws<double>(Stream&, const Density&, uint64_t,
                                    std::span<DirectionSample<double>>, int, ParallelScratch&);

}  // namespace shs::detail
