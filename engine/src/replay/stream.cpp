#include "replay/stream.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hwy/base.h"
#include "proposal/proposal.h"
#include "shs/error.h"
#include "simd/hash.h"
#include "simd/lobe.h"
#include "simd/skips.h"

namespace shs::detail {
namespace {

constexpr uint64_t kPickSalt = 0x5A4D504C45525321ull;
constexpr uint64_t kAcceptSalt = 0x5450454343415321ull;
constexpr uint64_t kOriginSalt = 0x4E494749524F5321ull;
constexpr uint64_t kExtendSalt = 0x455854454E445321ull;
constexpr uint64_t kThresholdSalt = 0x4853455248545321ull;
constexpr uint64_t kPartitionSalt = 0x5452415041505321ull;

}  // namespace

Replay::Replay(std::shared_ptr<const SequenceSet> s)
    : set(std::move(s)),
      image(set->bytes().data()),
      kind(set->generator()),
      hemisphere(set->domain() == Domain::kHemisphere),
      interval(set->checkpoint_interval()) {
  lobes.resize(set->lobe_count());
  for (size_t k = 0; k < lobes.size(); ++k) {
    const StoredLobe stored = set->lobe(k);
    ReplayLobe& r = lobes[k];
    r.id = stored.id;
    r.samples = stored.samples;
    const std::span<const uint8_t> skips = set->SkipBytes(k);
    r.skip_begin = static_cast<uint64_t>(skips.data() - image);
    r.skip_bytes = skips.size();
    r.stream = set->CandidateStream(k);
    r.origin = CandidateOrigin(set->seed(), r.stream);
    r.kernel = stored.kind == LobeKind::kKernel;
    if (r.kernel) {
      kernel.emplace(ProposalKernel(set->degree()));
      r.test = LobeTest(&*kernel, stored.bound);
    } else {
      r.test = LobeTest(hemisphere, BasisDegree(stored.id.index), BasisOrder(stored.id.index),
                        stored.id.sign, stored.bound);
    }
  }
}

StreamKeys::StreamKeys(const SequenceSet& set, uint64_t stream, StreamPartition p) : partition(p) {
  // Partitions share the origins, and nothing else.
  const uint64_t lane = Mix64(kPartitionSalt + uint64_t{p.index} * kGoldenGamma);
  const CounterRng picks(Mix64(set.seed() ^ kPickSalt ^ lane), stream);
  pick = picks.key() + picks.counter() * kGoldenGamma;
  const CounterRng accepts(Mix64(set.seed() ^ kAcceptSalt ^ lane), stream);
  accept = accepts.key() + accepts.counter() * kGoldenGamma;
  origin = Mix64(Mix64(set.seed() ^ kOriginSalt) + stream * kGoldenGamma);
  extend = Mix64(Mix64(set.seed() ^ kExtendSalt ^ lane) + stream * kGoldenGamma);
}

Stream::Stream(std::shared_ptr<const Replay> replay, uint64_t stream, const SamplerOptions& options)
    : replay_(std::move(replay)),
      id_(stream),
      options_(options),
      keys_(*replay_->set, stream, options.partition) {
  const size_t count = replay_->lobes.size();
  hot_.resize(count);
  state_.resize(count);
  lobes_.resize(count);
  stamp_.resize(count);
  for (size_t k = 0; k < count; ++k) hot_[k].origin = replay_->lobes[k].origin;
}

void Stream::Pick(const Density& density, uint64_t first, size_t n, uint32_t* picked,
                  uint64_t* words) const {
  simd::Mix64Sequence(n, keys_.pick + first * kGoldenGamma, kGoldenGamma, words);
  density.proposal_density().alias().SampleBatch(n, words, picked);
}

void Stream::AcceptWords(uint64_t first, size_t n, uint64_t* words) const {
  simd::Mix64Sequence(n, keys_.accept + first * kGoldenGamma, kGoldenGamma, words);
}

// From the checkpoint at or below `sample`, the skips between counted and summed a vector of
// bytes at a time; escapes (255 and a varint) one by one.
void Stream::Seek(size_t k, uint64_t sample) {
  const ReplayLobe& r = replay_->lobes[k];
  const SequenceSet& set = *replay_->set;
  const LobeCursor at = set.Checkpoint(k, sample / replay_->interval);
  uint64_t byte = r.skip_begin + at.byte, candidate = at.candidate, steps = sample - at.sample;
  const uint64_t end = r.skip_begin + r.skip_bytes;
  while (steps > 0) {
    uint64_t sum = 0;
    const size_t run = simd::SkipRun(replay_->image + byte, std::min(steps, end - byte), &sum);
    byte += run;
    candidate += sum + run;
    steps -= run;
    if (steps == 0) break;
    uint64_t skip = 0;
    ReadSkip(set.bytes(), byte, skip);  // validated at load: never runs off the end
    candidate += skip + 1;
    --steps;
  }
  hot_[k].byte = byte;
  hot_[k].candidate = candidate;
  if (replay_->kind != GeneratorKind::kCounter) {
    // Seeking jumps whichever way the set skips: the states are the same.
    Xorshift64Star g = Xorshift64Star::FromState(at.state);
    g.Jump(2 * (candidate - at.candidate));
    state_[k] = g.state();
  }
  lobes_[k].sample = sample;
  lobes_[k].positioned = true;
}

// Lobe k's segment, on its first use.
void Stream::Know(size_t k) {
  LobeState& s = lobes_[k];
  if (s.known) return;
  const ReplayLobe& r = replay_->lobes[k];
  const StreamPartition p = keys_.partition;
  if (r.samples > 0) {
    // A pool of fewer samples than partitions cannot be split: each partition gets one.
    s.segment_length = std::max<uint64_t>(1, r.samples / p.count);
    const uint64_t origin = Mix64(keys_.origin + r.stream * kGoldenGamma) % r.samples;
    s.segment_begin = (origin + p.index % r.samples * s.segment_length) % r.samples;
  }
  s.known = true;
  touched_.push_back(static_cast<uint32_t>(k));
}

// Everything but the common step: first use, the end of the stored samples, the end of a turn
// of the segment, a restart. Out of line: it runs once per turn or stored pool, not per draw.
HWY_NOINLINE void Stream::Refill(size_t k) {
  HotCursor& h = hot_[k];
  LobeState& s = lobes_[k];
  const ReplayLobe& r = replay_->lobes[k];
  const uint64_t consumed = h.granted - h.ahead;
  s.taken += consumed;
  s.sample += consumed;
  h.ahead = h.granted = 0;
  Know(k);
  const uint64_t t = s.taken, length = s.segment_length;
  if (t >= length) {
    const auto fail = [&](const std::string& why) {
      throw Error(ErrorCode::kExhausted, "Sampler: lobe " + LobeName(r.id) + " " + why);
    };
    switch (options_.exhaustion) {
      case Exhaustion::kWrap:
        if (r.samples == 0)
          fail("has no stored samples to reuse (bake more candidates, or extend)");
        break;
      case Exhaustion::kExtend:
        s.extended = true;
        return;
      case Exhaustion::kFail:
        fail("ran out: this stream used all " + std::to_string(length) + " stored samples of " +
             (keys_.partition.count > 1 ? "its partition's segment" : "the pool") +
             " (policy fail)");
    }
  }
  const uint64_t in_turn = t % length;
  uint64_t target = s.segment_begin + in_turn;
  if (target >= r.samples) target -= r.samples;
  if (!s.positioned || s.sample != target) Seek(k, target);
  constexpr uint64_t kMost = 0xFFFFFFFFu;  // beyond, Refill simply runs again
  h.ahead = h.granted =
      static_cast<uint32_t>(std::min({length - in_turn, r.samples - s.sample, kMost}));
}

// Extended sample e of lobe k: Algorithm 1 on the fly, over candidates keyed by (stream, lobe,
// e), so that it does not depend on how many candidates earlier ones took. Returns the
// accepted candidate's hash input (its outputs are Mix64 of it and of it plus the gamma).
HWY_NOINLINE uint64_t Stream::ExtendedCandidate(size_t k, uint64_t e) {
  const ReplayLobe& r = replay_->lobes[k];
  const uint64_t base = Mix64(Mix64(keys_.extend + r.stream * kGoldenGamma) + e * kGoldenGamma);
  for (uint64_t c = 0;; ++c) {
    const uint64_t input = CandidateInput(base, c);
    double u, v;
    CandidateUniforms(input, u, v);
    const double threshold = UnitDouble(CounterRng::Hash(base ^ kThresholdSalt, c));
    ++counters_.candidates;
    if (r.test.Accepts(u, v, threshold)) return input;
  }
}

void Stream::Advance(const Density& density, size_t n, const uint32_t* picked, uint64_t* a,
                     uint64_t* b) {
  const uint32_t* stored = density.proposal_density().stored_lobes().data();
  switch (replay_->kind) {
    case GeneratorKind::kCounter:
      AdvanceImpl<GeneratorKind::kCounter>(stored, n, picked, a, b);
      break;
    case GeneratorKind::kXorshiftJump:
      AdvanceImpl<GeneratorKind::kXorshiftJump>(stored, n, picked, a, b);
      break;
    case GeneratorKind::kXorshiftStep:
      AdvanceImpl<GeneratorKind::kXorshiftStep>(stored, n, picked, a, b);
      break;
  }
  draw_ += n;
}

template <GeneratorKind kKind>
void Stream::AdvanceImpl(const uint32_t* stored, size_t n, const uint32_t* picked, uint64_t* a,
                         uint64_t* b) {
  const uint8_t* image = replay_->image;
  uint64_t candidates = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t k = stored[picked[i]];
    HotCursor& h = hot_[k];
    if (h.ahead == 0) {
      LobeState& s = lobes_[k];
      if (!s.extended) Refill(k);
      if (s.extended) {
        const uint64_t input = ExtendedCandidate(k, s.taken++ - s.segment_length);
        if constexpr (kKind == GeneratorKind::kCounter) {
          a[i] = input;
        } else {
          a[i] = Mix64(input);
          b[i] = Mix64(input + kGoldenGamma);
        }
        continue;
      }
    }
    --h.ahead;
    uint64_t skip = image[h.byte];
    if (skip == 255) {
      ReadSkip(replay_->set->bytes(), h.byte, skip);  // validated at load
    } else {
      ++h.byte;
    }
    h.candidate += skip;
    candidates += skip + 1;
    const uint64_t candidate = h.candidate++;
    if constexpr (kKind == GeneratorKind::kCounter) {
      a[i] = CandidateInput(h.origin, candidate);  // hashed when mapped
    } else {
      Xorshift64Star g = Xorshift64Star::FromState(state_[k]);
      if constexpr (kKind == GeneratorKind::kXorshiftJump) {
        g.Advance(2 * skip);
      } else {
        g.Discard(2 * skip);
      }
      a[i] = g.Next();
      b[i] = g.Next();
      state_[k] = g.state();
    }
  }
  counters_.candidates += candidates;
}

void Stream::Restart(uint64_t draw, std::span<const uint32_t> ks, std::span<const uint64_t> taken) {
  draw_ = draw;
  for (size_t j = 0; j < ks.size(); ++j) {
    const uint32_t k = ks[j];
    hot_[k].ahead = hot_[k].granted = 0;
    LobeState& s = lobes_[k];
    s.taken = taken[j];
    s.positioned = false;
    s.extended = false;
    Know(k);
  }
}

void Stream::Save(const Density& density, size_t n, const uint32_t* picked,
                  std::vector<SavedLobe>& out) {
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  out.clear();
  const uint32_t* stored = density.proposal_density().stored_lobes().data();
  for (size_t i = 0; i < n; ++i) {
    const uint32_t k = stored[picked[i]];
    if (stamp_[k] == epoch_) continue;
    stamp_[k] = epoch_;
    out.push_back({hot_[k], lobes_[k], state_[k], k});
  }
}

void Stream::Restore(std::span<const SavedLobe> saved, uint64_t draw, uint64_t candidates) {
  for (const SavedLobe& v : saved) {
    LobeState& s = lobes_[v.k];
    const LobeState now = s;
    hot_[v.k] = v.hot;
    state_[v.k] = v.state;
    s = v.lobe;
    if (now.known) {  // a first use stays listed, with its segment
      s.known = true;
      s.segment_begin = now.segment_begin;
      s.segment_length = now.segment_length;
    }
  }
  draw_ = draw;
  counters_.candidates = candidates;
}

SamplerCounters Stream::Counters() const {
  SamplerCounters c = counters_;
  for (const uint32_t k : touched_) {
    const uint64_t t = Taken(k), length = lobes_[k].segment_length;
    if (t <= length) continue;
    if (options_.exhaustion == Exhaustion::kExtend) {
      c.extended += t - length;
    } else {
      c.reused += t - length;
      c.wraps += (t - 1) / length;
    }
  }
  return c;
}

PoolUse Stream::BusiestPool() const {
  PoolUse busiest;
  double most = -1;
  for (const uint32_t k : touched_) {
    const uint64_t t = Taken(k), length = lobes_[k].segment_length;
    const double turns = length > 0 ? static_cast<double>(t) / static_cast<double>(length)
                                    : std::numeric_limits<double>::infinity();
    if (turns > most) {
      most = turns;
      busiest = {replay_->lobes[k].id, replay_->lobes[k].kernel, t, length};
    }
  }
  return busiest;
}

}  // namespace shs::detail
