// One sampling stream over a baked set: what its draws are, whoever computes them.
//
// Draw d of stream s (partition i of n) is defined by counters alone:
// - its pick word is Hash(pick key, d) and its acceptance word Hash(accept key, d), both keyed
//   by (set seed, s, i): the alias pick of a lobe (or kernel centre) and exact mode's uniform;
// - if it is the t-th draw of stored lobe k in the stream, it takes stored sample
//   (b_k + t mod len_k) mod S_k of the lobe's S_k, where b_k = (o_k + i len_k) mod S_k,
//   len_k = floor(S_k / n), and o_k = Hash(origin key, k) mod S_k is shared by the partitions
//   of one stream. So partition i walks its own segment of every pool, in order, and a lobe's
//   stored sample is returned twice only once the segment is used up (t >= len_k): then the
//   exhaustion policy applies (wrap: t mod len_k again; extend: extended sample t - len_k,
//   a rejection loop over candidates keyed by (stream, lobe, t); fail: an error).
// Since t is the number of earlier draws of lobe k, a block of draws starting at draw d0 can be
// computed by anyone who knows d0 and each lobe's t there: Stream::Restart. The sampler walks
// draws in order; SampleParallel counts picks per block first and runs blocks in parallel.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "proposal/kernel_grid.h"
#include "replay/candidates.h"
#include "shs/density.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs::detail {

// What replaying one stored lobe needs, copied out of the set once.
struct ReplayLobe {
  LobeId id;
  uint64_t samples = 0;     // S
  uint64_t skip_begin = 0;  // offset of its skip bytes in the file image
  uint64_t skip_bytes = 0;
  uint64_t origin = 0;  // counter generator: key + base * gamma, the hash input of candidate 0
  uint64_t stream = 0;  // candidate stream id (extension keys)
  LobeTest test{nullptr, 0};  // acceptance of its candidates, for extension
  bool kernel = false;        // the proposal kernel's lobe
};

// Per set, read-only: shared by every stream computed from it at once.
struct Replay {
  explicit Replay(std::shared_ptr<const SequenceSet> set);

  std::shared_ptr<const SequenceSet> set;
  const uint8_t* image;
  GeneratorKind kind;
  bool hemisphere;
  uint32_t interval;
  std::vector<ReplayLobe> lobes;
  std::optional<ZonalKernel> kernel;  // of the set's kernel lobe, for extension
};

// The counters' keys of stream s, partition i, and the partition's shape.
struct StreamKeys {
  StreamKeys(const SequenceSet& set, uint64_t stream, StreamPartition partition);

  uint64_t pick, accept;  // hash inputs of draw 0; draw d adds d * golden gamma
  uint64_t origin;        // o_k = Hash(origin + k * gamma) mod S_k
  uint64_t extend;        // extension candidates
  StreamPartition partition;
};

// The cursor fields every draw touches, 32 bytes per lobe so that a degree-16 set's cursors
// stay in L1. `byte` is an offset into the whole file image; `ahead` counts the draws left
// before the end of the stored samples or of the segment's turn, when Refill runs.
struct alignas(32) HotCursor {
  uint64_t byte = 0, candidate = 0;
  uint64_t origin = 0;  // the lobe's ReplayLobe::origin, here for the hot loop
  uint32_t ahead = 0, granted = 0;
};

struct LobeState {
  uint64_t taken = 0;   // t at the last Refill: draws of this lobe before it
  uint64_t sample = 0;  // stored index of the next sample (valid when positioned)
  uint64_t segment_begin = 0, segment_length = 0;
  bool known = false;       // segment computed, lobe listed in Stream::touched
  bool positioned = false;  // byte, candidate (and state) stand at `sample`
  bool extended = false;    // past the segment under Exhaustion::kExtend
};

// A lobe's full cursor, for exact mode to give back draws it evaluated but did not consume.
struct SavedLobe {
  HotCursor hot;
  LobeState lobe;
  uint64_t state;
  uint32_t k;
};

// The stream's position (next draw, each lobe's t) and the cursors that walk it.
class Stream {
 public:
  Stream(std::shared_ptr<const Replay> replay, uint64_t stream, const SamplerOptions& options);

  const Replay& replay() const { return *replay_; }
  const std::shared_ptr<const Replay>& replay_ptr() const { return replay_; }
  const SamplerOptions& options() const { return options_; }
  uint64_t id() const { return id_; }
  uint64_t draw() const { return draw_; }

  // Alias picks of draws [first, first + n): entries of `density`'s alias table (`words`:
  // n words of scratch).
  void Pick(const Density& density, uint64_t first, size_t n, uint32_t* picked,
            uint64_t* words) const;
  // Exact mode's acceptance words of draws [first, first + n).
  void AcceptWords(uint64_t first, size_t n, uint64_t* words) const;

  // The draws picked[0, n) (starting at draw()): each lobe's cursor past its skip. Leaves the
  // candidates' two outputs in a[i], b[i] (for the counter generator, their hash input in a[i]).
  void Advance(const Density& density, size_t n, const uint32_t* picked, uint64_t* a, uint64_t* b);

  // t of lobe k now: draws of it so far.
  uint64_t Taken(size_t k) const { return lobes_[k].taken + (hot_[k].granted - hot_[k].ahead); }
  // Moves the stream to draw `draw` with lobe ks[j] at t = taken[j]; other lobes keep theirs.
  // Cursors seek lazily, on their next draw.
  void Restart(uint64_t draw, std::span<const uint32_t> ks, std::span<const uint64_t> taken);

  // Cursors of the lobes picked[0, n) will touch, to give draws back (Restore) after Advance.
  void Save(const Density& density, size_t n, const uint32_t* picked, std::vector<SavedLobe>& out);
  void Restore(std::span<const SavedLobe> saved, uint64_t draw, uint64_t candidates);

  // Accumulated by the pipelines: samples, draws, rejections, discarded, candidates.
  SamplerCounters& counters() { return counters_; }
  // Those plus wraps, reused and extended, which follow from each lobe's t.
  SamplerCounters Counters() const;
  // The lobe whose segment the stream has drawn most, relative to its length.
  PoolUse BusiestPool() const;

  uint64_t rejected_in_a_row = 0;

 private:
  void Know(size_t k);
  void Seek(size_t k, uint64_t sample);
  void Refill(size_t k);
  uint64_t ExtendedCandidate(size_t k, uint64_t e);
  template <GeneratorKind kKind>
  void AdvanceImpl(const uint32_t* stored, size_t n, const uint32_t* picked, uint64_t* a,
                   uint64_t* b);

  std::shared_ptr<const Replay> replay_;
  uint64_t id_;
  SamplerOptions options_;
  StreamKeys keys_;
  uint64_t draw_ = 0;
  std::vector<HotCursor> hot_;
  std::vector<uint64_t> state_;  // xorshift candidate streams
  std::vector<LobeState> lobes_;
  std::vector<uint32_t> touched_;  // lobes whose segment is known, in first-use order
  std::vector<uint32_t> stamp_;    // Save's "seen in this call" marks
  uint32_t epoch_ = 0;
  SamplerCounters counters_;
};

}  // namespace shs::detail
