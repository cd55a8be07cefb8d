#include "shs/sampler.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "hwy/base.h"
#include "kernels.h"
#include "parallel.h"
#include "shs/error.h"
#include "simd/basis.h"
#include "simd/lobe.h"
#include "validate.h"

namespace shs {
namespace {

constexpr size_t kBatch = 1024;
constexpr uint64_t kPickSalt = 0x5A4D504C45525321ull;    // picks and acceptance uniforms
constexpr uint64_t kExtendSalt = 0x455854454E445321ull;  // on-the-fly candidates

template <typename T>
T Unit(uint64_t bits) {
  if constexpr (sizeof(T) == 4) {
    return UnitFloat(bits);
  } else {
    return UnitDouble(bits);
  }
}

// What replaying one stored lobe needs, copied out of the set once.
struct LobeReplay {
  LobeId id;
  std::span<const uint8_t> skips;
  uint64_t samples = 0, checkpoints = 0, stream = 0;
  uint64_t key = 0, base = 0;  // counter generator
  int l = 0, m = 0;
  double bound = 0;
  bool kernel = false;  // the proposal kernel's lobe (Density's kernel proposal)
};

// The cursor fields every draw touches, 32 bytes per lobe so that a degree-16 set's cursors
// stay in L1. `byte` is an offset into the whole file image; `ahead` counts the draws left
// before the end of the stored samples or of the stream's turn, when Refill runs.
struct alignas(32) HotCursor {
  uint64_t byte = 0, candidate = 0;
  uint64_t origin = 0;  // counter generator: key + base * gamma, the hash input of candidate 0
  uint32_t ahead = 0, granted = 0;
};

struct LobeState {
  uint64_t used = 0;    // samples taken since the stream started (or last reused) this pool
  uint64_t sample = 0;  // index of the next stored sample
  bool started = false, extended = false;
  CounterRng extend_candidates{0, 0}, extend_thresholds{0, 0};
};

}  // namespace

const char* ExhaustionName(Exhaustion exhaustion) {
  switch (exhaustion) {
    case Exhaustion::kWrap:
      return "wrap";
    case Exhaustion::kExtend:
      return "extend";
    case Exhaustion::kFail:
      return "fail";
  }
  return "unknown";
}

SamplerCounters& SamplerCounters::operator+=(const SamplerCounters& o) {
  samples += o.samples;
  draws += o.draws;
  rejections += o.rejections;
  discarded += o.discarded;
  candidates += o.candidates;
  wraps += o.wraps;
  extended += o.extended;
  return *this;
}

// The batch pipeline: (1) hash a batch of pick words in SIMD; (2) scalar bookkeeping only:
// alias pick, cursor advance, and the candidate's counter (or, for xorshift, its outputs);
// (3) hash the candidates' counters in SIMD; (4) map to directions, evaluate f and g, in SIMD.
struct Sampler::State {
  std::shared_ptr<const SequenceSet> set;
  uint64_t stream;
  SamplerOptions options;
  SamplerCounters counters;
  GeneratorKind kind;
  bool hemisphere;
  std::vector<LobeReplay> replay;
  std::vector<HotCursor> hot;
  std::vector<uint64_t> state;  // xorshift candidate streams
  std::vector<uint64_t> begin;  // offset of each lobe's skip bytes in the image
  const uint8_t* image = nullptr;
  std::vector<LobeState> lobes;
  std::optional<detail::ZonalKernel> kernel;  // of the set's kernel lobe, for extension
  uint64_t pick_key, pick_counter;            // a CounterRng, hashed in batches
  // Scratch for one batch.
  std::vector<uint32_t> picked, pending;
  std::vector<uint64_t> words, words_b;
  std::vector<double> xd, yd, zd, fd, gd;
  std::vector<float> xf, yf, zf, ff, gf;
  std::vector<double> oxd, oyd, ozd, opd;  // exact mode's accepted samples
  std::vector<float> oxf, oyf, ozf, opf;
  uint64_t rejected_in_a_row = 0;

  State(std::shared_ptr<const SequenceSet> s, uint64_t stream_id, SamplerOptions o)
      : set(std::move(s)),
        stream(stream_id),
        options(o),
        kind(set->generator()),
        hemisphere(set->domain() == Domain::kHemisphere) {
    const CounterRng picks(Mix64(set->seed() ^ kPickSalt), stream_id);
    pick_key = picks.key();
    pick_counter = picks.counter();
    replay.resize(set->lobe_count());
    hot.resize(set->lobe_count());
    state.resize(set->lobe_count());
    begin.resize(set->lobe_count());
    image = set->bytes().data();
    lobes.resize(set->lobe_count());
    for (size_t k = 0; k < replay.size(); ++k) {
      const StoredLobe stored = set->lobe(k);
      LobeReplay& r = replay[k];
      r.id = stored.id;
      r.skips = set->SkipBytes(k);
      r.samples = stored.samples;
      r.checkpoints = set->CheckpointCount(k);
      r.stream = set->CandidateStream(k);
      const CounterRng counter(set->seed(), r.stream);
      r.key = counter.key();
      r.base = counter.counter();
      r.l = static_cast<int>(std::sqrt(static_cast<double>(stored.id.index)));
      r.m = stored.id.index - r.l * (r.l + 1);
      r.bound = stored.bound;
      r.kernel = stored.kind == LobeKind::kKernel;
      if (r.kernel) kernel.emplace(detail::ProposalKernel(set->degree()));
      begin[k] = static_cast<uint64_t>(r.skips.data() - image);
      hot[k].byte = begin[k];
      hot[k].origin = r.key + r.base * kGoldenGamma;
    }
    for (auto* v : {&xd, &yd, &zd, &fd, &gd}) v->resize(kBatch);
    for (auto* v : {&xf, &yf, &zf, &ff, &gf}) v->resize(kBatch);
    // One spare slot past the last for exact mode's branch-free fill.
    for (auto* v : {&oxf, &oyf, &ozf, &opf}) v->resize(kBatch + 1);
    for (auto* v : {&oxd, &oyd, &ozd, &opd}) v->resize(kBatch + 1);
    picked.resize(kBatch);
    words.resize(kBatch);
    words_b.resize(kBatch);
  }

  // n uniform words of the pick stream.
  void PickWords(size_t n, uint64_t* out) {
    for (size_t i = 0; i < n; ++i) out[i] = pick_key + (pick_counter + i) * kGoldenGamma;
    pick_counter += n;
    simd::Mix64Batch(n, out, out);
  }

  // A stream sees its lobe's pool as a ring from its starting checkpoint: passing the end of
  // the stored samples continues at the first, and only a full turn (every stored sample
  // used once) exhausts it.
  void Exhausted(size_t k) {
    LobeState& s = lobes[k];
    const LobeReplay& r = replay[k];
    const auto fail = [&](const std::string& why) {
      throw Error(ErrorCode::kExhausted, "Sampler: lobe " + LobeName(r.id) + " " + why);
    };
    switch (options.exhaustion) {
      case Exhaustion::kWrap:
        if (r.samples == 0) {
          fail("has no stored samples to reuse (bake more candidates, or extend)");
        }
        s.used = 0;
        ++counters.wraps;
        return;
      case Exhaustion::kExtend: {
        s.extended = true;
        const uint64_t seed = Mix64(set->seed() ^ kExtendSalt ^ Mix64(stream));
        s.extend_candidates = CounterRng(seed, r.stream);
        s.extend_thresholds = CounterRng(seed, r.stream + 1);
        return;
      }
      case Exhaustion::kFail:
        fail("ran out: this stream used all " + std::to_string(r.samples) +
             " stored samples (policy fail)");
    }
  }

  void MoveTo(size_t k, const LobeCursor& c) {
    hot[k].byte = begin[k] + c.byte;
    hot[k].candidate = c.candidate;
    state[k] = c.state;
    lobes[k].sample = c.sample;
  }

  // Everything but the common step: first use, the end of the stored samples, a full turn.
  // Out of line: it runs once per turn or stored pool, not per draw.
  HWY_NOINLINE void Refill(size_t k) {
    HotCursor& h = hot[k];
    LobeState& s = lobes[k];
    const LobeReplay& r = replay[k];
    const uint64_t consumed = h.granted - h.ahead;
    s.used += consumed;
    s.sample += consumed;
    if (!s.started) {
      s.started = true;
      if (r.checkpoints > 0) {
        MoveTo(k, set->Checkpoint(k, Mix64(stream ^ Mix64(k + kGoldenGamma)) % r.checkpoints));
      }
    }
    if (s.used == r.samples) Exhausted(k);
    h.ahead = h.granted = 0;
    if (s.extended) return;
    if (s.sample == r.samples) MoveTo(k, set->Checkpoint(k, 0));
    constexpr uint64_t kMost = 0xFFFFFFFFu;  // beyond, Refill simply runs again
    h.ahead = h.granted =
        static_cast<uint32_t>(std::min({r.samples - s.used, r.samples - s.sample, kMost}));
  }

  // Past the stored samples: Algorithm 1 on the fly, from this stream's own counter
  // generators. Returns the accepted candidate's hash input (its outputs are Mix64 of it and
  // of it plus the golden gamma).
  HWY_NOINLINE uint64_t ExtendedCandidate(size_t k) {
    LobeState& s = lobes[k];
    const LobeReplay& r = replay[k];
    const double sign = r.id.sign == Sign::kPositive ? 1.0 : -1.0;
    for (;;) {
      const uint64_t input =
          s.extend_candidates.key() + s.extend_candidates.counter() * kGoldenGamma;
      s.extend_candidates.Discard(2);
      const double u = UnitDouble(Mix64(input)), v = UnitDouble(Mix64(input + kGoldenGamma));
      const double threshold = UnitDouble(s.extend_thresholds.Next()) * r.bound;
      double y;
      if (r.kernel) {
        y = (*kernel)(1 - 2 * u);
      } else {
        simd::EvalLobeScalar(hemisphere, r.l, r.m, 1, &u, &v, &y);
      }
      ++counters.candidates;
      if (threshold < sign * y) {
        ++counters.extended;
        return input;
      }
    }
  }

  // Proposal draws for n slots: picked[] their lobes, and words[], words_b[] their
  // candidates (for the counter generator, the hash input in words[]).
  void Draw(const Density& density, size_t n) {
    PickWords(n, words.data());
    switch (kind) {
      case GeneratorKind::kCounter:
        Advance<GeneratorKind::kCounter>(density, n);
        break;
      case GeneratorKind::kXorshiftJump:
        Advance<GeneratorKind::kXorshiftJump>(density, n);
        break;
      case GeneratorKind::kXorshiftStep:
        Advance<GeneratorKind::kXorshiftStep>(density, n);
        break;
    }
    counters.draws += n;
  }

  template <typename T>
  void Directions(size_t n, T* x, T* y, T* z) {
    simd::CandidateDirections<T>(hemisphere, kind == GeneratorKind::kCounter, n, words.data(),
                                 words_b.data(), x, y, z);
  }

  // The draws' directions: with the kernel proposal, samples of the kernel about +z (mapped in
  // double) turned into the frames of the centres picked.
  template <typename T>
  void Place(const Density& density, size_t n, T* x, T* y, T* z) {
    const detail::KernelTable* table = density.kernel_table();
    if (table == nullptr) {
      Directions(n, x, y, z);
      return;
    }
    Directions(n, xd.data(), yd.data(), zd.data());
    const detail::KernelFrame* frames = table->frames.data();
    for (size_t i = 0; i < n; ++i) {
      const detail::KernelFrame& f = frames[picked[i]];
      const double a = xd[i], b = yd[i], c = zd[i];
      x[i] = static_cast<T>(a * f.t.x + b * f.b.x + c * f.n.x);
      y[i] = static_cast<T>(a * f.t.y + b * f.b.y + c * f.n.y);
      z[i] = static_cast<T>(a * f.t.z + b * f.b.z + c * f.n.z);
    }
  }

  // u and v of draw i, for the paper's pdf.
  void Uniforms(size_t i, double& u, double& v) const {
    if (kind == GeneratorKind::kCounter) {
      u = UnitDouble(Mix64(words[i]));
      v = UnitDouble(Mix64(words[i] + kGoldenGamma));
    } else {
      u = UnitDouble(words[i]);
      v = UnitDouble(words_b[i]);
    }
  }

  // The scalar part of a draw: the alias pick from words[i], then the lobe's cursor past its
  // skip; leaves the candidate's two outputs in words[i], words_b[i] (for the counter
  // generator, their hash inputs). One instantiation per generator keeps the loop tight.
  template <GeneratorKind kKind>
  void Advance(const Density& density, size_t n) {
    const uint32_t* stored = density.stored_lobes().data();
    const uint64_t* threshold = density.alias_threshold().data();
    const uint32_t* alias = density.alias().data();
    const uint64_t count = density.alias().size();
    uint64_t* a = words.data();
    uint64_t* b = words_b.data();
    uint64_t candidates = 0;
    for (size_t i = 0; i < n; ++i) {
      const uint64_t bits = a[i];
      const uint32_t slot = static_cast<uint32_t>(((bits >> 32) * count) >> 32);
      // Branch-free (a ternary here compiles to a branch): the comparison is a coin flip the
      // predictor cannot learn.
      const uint32_t keep = 0u - static_cast<uint32_t>((bits & 0xFFFFFFFFull) < threshold[slot]);
      const uint32_t j = (slot & keep) | (alias[slot] & ~keep);
      picked[i] = j;
      const uint32_t k = stored[j];
      HotCursor& h = hot[k];
      if (h.ahead == 0) {
        if (!lobes[k].extended) Refill(k);
        if (lobes[k].extended) {
          const uint64_t input = ExtendedCandidate(k);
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
        ReadSkip(set->bytes(), h.byte, skip);  // validated at load: never runs off the end
      } else {
        ++h.byte;
      }
      h.candidate += skip;
      candidates += skip + 1;
      const uint64_t candidate = h.candidate++;
      if constexpr (kKind == GeneratorKind::kCounter) {
        a[i] = h.origin + candidate * (2 * kGoldenGamma);  // hashed by Directions
      } else {
        Xorshift64Star g = Xorshift64Star::FromState(state[k]);
        if constexpr (kKind == GeneratorKind::kXorshiftJump) {
          g.Advance(2 * skip);
        } else {
          g.Discard(2 * skip);
        }
        a[i] = g.Next();
        b[i] = g.Next();
        state[k] = g.state();
      }
    }
    counters.candidates += candidates;
  }

  template <typename T>
  void Buffers(T*& x, T*& y, T*& z, T*& f, T*& g) {
    if constexpr (sizeof(T) == 4) {
      x = xf.data(), y = yf.data(), z = zf.data();
      f = ff.data(), g = gf.data();
    } else {
      x = xd.data(), y = yd.data(), z = zd.data();
      f = fd.data(), g = gd.data();
    }
  }

  template <typename T>
  void Outputs(T*& x, T*& y, T*& z, T*& pdf) {
    if constexpr (sizeof(T) == 4) {
      x = oxf.data(), y = oyf.data(), z = ozf.data(), pdf = opf.data();
    } else {
      x = oxd.data(), y = oyd.data(), z = ozd.data(), pdf = opd.data();
    }
  }

  template <typename T>
  void EvalFG(const Density& density, size_t n, const T* x, const T* y, const T* z, T* f, T* g) {
    if (density.kernel_table() != nullptr) {
      // f and g in one pass over the basis of the kernel's degree (<= 33, in float's range).
      if constexpr (sizeof(T) == 4) {
        simd::EvalDensityMixture<float>(
            false, density.kernel_degree(), density.padded_coefficients_float().data(),
            density.proposal_coefficients_float().data(), n, x, y, z, f, g);
      } else {
        simd::EvalDensityMixture<double>(false, density.kernel_degree(),
                                         density.padded_coefficients().data(),
                                         density.proposal_coefficients().data(), n, x, y, z, f, g);
      }
      return;
    }
    if constexpr (sizeof(T) == 4) {
      if (density.degree() > kMaxDegree<float>) {
        // Past float's recurrence range (its polynomials overflow): evaluate in double.
        for (size_t i = 0; i < n; ++i) xd[i] = x[i], yd[i] = y[i], zd[i] = z[i];
        simd::EvalDensityProposal<double>(hemisphere, density.degree(),
                                          density.normalized_coefficients().data(), n, xd.data(),
                                          yd.data(), zd.data(), fd.data(), gd.data());
        for (size_t i = 0; i < n; ++i) {
          f[i] = static_cast<float>(fd[i]);
          g[i] = static_cast<float>(gd[i]);
        }
        return;
      }
      simd::EvalDensityProposal<float>(hemisphere, density.degree(),
                                       density.normalized_coefficients_float().data(), n, x, y, z,
                                       f, g);
    } else {
      simd::EvalDensityProposal<double>(hemisphere, density.degree(),
                                        density.normalized_coefficients().data(), n, x, y, z, f, g);
    }
  }

  // Mixture and paper modes: one draw per sample. emit(begin, n, x, y, z, pdf) takes each
  // batch; pdf is null without `with_pdf`.
  template <typename T, class Emit>
  void Proposals(const Density& density, size_t total, bool with_pdf, Emit&& emit) {
    T *x, *y, *z, *f, *g;
    Buffers(x, y, z, f, g);
    const T inv_mass = static_cast<T>(1 / density.NormalizedProposalMass());
    for (size_t begin = 0; begin < total; begin += kBatch) {
      const size_t n = std::min(kBatch, total - begin);
      Draw(density, n);
      Place(density, n, x, y, z);
      if (with_pdf && density.mode() == SampleMode::kMixture) {
        EvalFG(density, n, x, y, z, f, g);
        for (size_t i = 0; i < n; ++i) f[i] = g[i] * inv_mass;
      } else if (with_pdf) {
        // The paper: pick probability times the picked basis function normalized by its peak.
        for (size_t i = 0; i < n; ++i) {
          const Density::Lobe& lobe = density.lobes()[picked[i]];
          double du, dv, value;
          Uniforms(i, du, dv);
          simd::EvalLobeScalar(hemisphere, lobe.l, lobe.m, 1, &du, &dv, &value);
          f[i] = static_cast<T>(lobe.weight / density.NormalizedProposalMass() *
                                std::max(lobe.sign * value, 0.0) / lobe.bound);
        }
      }
      emit(begin, n, x, y, z, with_pdf ? f : nullptr);
    }
    counters.samples += total;
  }

  // Exact mode: proposals accepted with probability f+ / g fill the slots in order. Each
  // round draws about as many proposals as the acceptance rate says the remaining slots
  // need, so rounds stay full for the SIMD kernels; accepted proposals beyond the last slot
  // are dropped (counted in `discarded`), which depends on their order, not their values.
  // Rounds are sized by the density's estimated acceptance, then by the acceptance seen so
  // far: never by Z+, which directions alone (pdf false) do not need.
  template <typename T, class Emit>
  void Exact(const Density& density, size_t total, bool pdf, Emit&& emit) {
    T *x, *y, *z, *f, *g;
    Buffers(x, y, z, f, g);
    T *out_x, *out_y, *out_z, *out_pdf;
    Outputs(out_x, out_y, out_z, out_pdf);
    const T inv_mass = pdf ? static_cast<T>(1 / density.NormalizedPositiveMass()) : T(0);
    const double limit = static_cast<double>(options.max_draws_per_sample);
    double per_sample = 1 / density.EstimatedAcceptance();
    // The estimate may be a lower bound of the acceptance: only Z+ may refuse.
    if (!(per_sample <= limit) && !(1 / density.Acceptance() <= limit)) {
      // Say what it would cost up front instead of spinning until the limit.
      throw Error(
          ErrorCode::kExhausted,
          "Sampler: exact mode would draw " + detail::Format(1 / density.Acceptance()) +
              " proposals per sample (acceptance Z+/W = " + detail::Format(density.Acceptance()) +
              "), more than max_draws_per_sample " + std::to_string(options.max_draws_per_sample));
    }
    per_sample = std::min(per_sample, limit);
    uint64_t seen = 0, seen_accepted = 0;
    for (size_t begin = 0; begin < total; begin += kBatch) {
      const size_t n = std::min(kBatch, total - begin);
      size_t filled = 0;
      while (filled < n) {
        const double expected = (n - filled) * per_sample;
        const size_t m = static_cast<size_t>(
            std::min<double>(kBatch, std::ceil(1.05 * expected + 4 * std::sqrt(expected) + 1)));
        Draw(density, m);
        Place(density, m, x, y, z);
        EvalFG(density, m, x, y, z, f, g);
        PickWords(m, words.data());
        // Branch-free: acceptance is a coin flip. Every proposal is written to the next free
        // slot (or to the spare slot n once all are full), which advances only on acceptance.
        size_t accepted = 0;
        uint64_t run = rejected_in_a_row, longest = run;
        for (size_t i = 0; i < m; ++i) {
          const T positive = std::max(f[i], T(0));
          const bool accept = Unit<T>(words[i]) * g[i] < positive;
          const size_t slot = std::min(filled, n);
          out_x[slot] = x[i];
          out_y[slot] = y[i];
          out_z[slot] = z[i];
          out_pdf[slot] = positive * inv_mass;
          filled += accept;
          accepted += accept;
          run = accept ? 0 : run + 1;
          longest = std::max(longest, run);
        }
        counters.rejections += m - accepted;
        rejected_in_a_row = run;
        seen += m;
        seen_accepted += accepted;
        if (seen_accepted >= 16) {
          per_sample = static_cast<double>(seen) / static_cast<double>(seen_accepted);
        }
        if (longest >= options.max_draws_per_sample) {
          throw Error(ErrorCode::kExhausted, "Sampler: exact mode rejected " +
                                                 std::to_string(longest) +
                                                 " proposals in a row (acceptance Z+/W = " +
                                                 detail::Format(density.Acceptance()) + ")");
        }
        if (filled > n) {
          counters.discarded += filled - n;
          filled = n;
        }
      }
      emit(begin, n, out_x, out_y, out_z, out_pdf);
    }
    counters.samples += total;
  }
};

Sampler::Sampler(std::shared_ptr<const SequenceSet> set, uint64_t stream, SamplerOptions options) {
  if (!set) throw Error(ErrorCode::kInvalidArgument, "Sampler: no sequence set");
  if (static_cast<int>(options.exhaustion) > 2) {
    throw Error(ErrorCode::kInvalidArgument, "Sampler: unknown exhaustion policy");
  }
  if (options.max_draws_per_sample == 0) {
    throw Error(ErrorCode::kInvalidArgument, "Sampler: max_draws_per_sample is 0");
  }
  state_ = std::make_unique<State>(std::move(set), stream, options);
}

Sampler::~Sampler() = default;
Sampler::Sampler(Sampler&&) noexcept = default;
Sampler& Sampler::operator=(Sampler&&) noexcept = default;

const SamplerCounters& Sampler::counters() const { return state_->counters; }
uint64_t Sampler::stream() const { return state_->stream; }

namespace {

void CheckSameSet(const Density& density, const SequenceSet& set) {
  if (&density.set() != &set) {
    throw Error(ErrorCode::kInvalidArgument,
                "Sampler: the density was built over another sequence set than the sampler's");
  }
}

}  // namespace

template <typename T>
void Sampler::Sample(const Density& density, std::span<DirectionSample<T>> out) {
  CheckSameSet(density, *state_->set);
  const auto emit = [&](size_t begin, size_t n, const T* x, const T* y, const T* z, const T* pdf) {
    for (size_t i = 0; i < n; ++i) out[begin + i] = {x[i], y[i], z[i], pdf[i]};
  };
  if (density.mode() == SampleMode::kExact) {
    state_->Exact<T>(density, out.size(), true, emit);
  } else {
    state_->Proposals<T>(density, out.size(), true, emit);
  }
}

template <typename T>
void Sampler::SampleDirections(const Density& density, std::span<Vector3<T>> out) {
  CheckSameSet(density, *state_->set);
  const auto emit = [&](size_t begin, size_t n, const T* x, const T* y, const T* z, const T*) {
    for (size_t i = 0; i < n; ++i) out[begin + i] = {x[i], y[i], z[i]};
  };
  if (density.mode() == SampleMode::kExact) {
    state_->Exact<T>(density, out.size(), false, emit);
    return;
  }
  if (density.kernel_table() != nullptr) {
    state_->Proposals<T>(density, out.size(), false, emit);
    return;
  }
  // The cheapest path: draws mapped straight into the caller's interleaved array.
  static_assert(sizeof(Vector3<T>) == 3 * sizeof(T));
  State& s = *state_;
  for (size_t begin = 0; begin < out.size(); begin += kBatch) {
    const size_t n = std::min(kBatch, out.size() - begin);
    s.Draw(density, n);
    simd::CandidateDirectionsInterleaved<T>(s.hemisphere, s.kind == GeneratorKind::kCounter, n,
                                            s.words.data(), s.words_b.data(),
                                            reinterpret_cast<T*>(out.data() + begin));
  }
  s.counters.samples += out.size();
}

DirectionSample<double> Sampler::Sample(const Density& density) {
  DirectionSample<double> s;
  Sample<double>(density, {&s, 1});
  return s;
}

template <typename T>
SamplerCounters SampleParallel(const Density& density, std::span<DirectionSample<T>> out,
                               const SampleParallelOptions& options) {
  if (options.block == 0) throw Error(ErrorCode::kInvalidArgument, "SampleParallel: block 0");
  const size_t blocks = (out.size() + options.block - 1) / options.block;
  std::vector<SamplerCounters> counters(blocks);
  detail::WithThreads(options.threads, [&] {
    detail::ParallelFor(size_t{0}, blocks, [&](size_t b) {
      Sampler sampler(density.set_ptr(), options.first_stream + b, options.sampler);
      const size_t begin = b * options.block;
      sampler.Sample(density, out.subspan(begin, std::min(options.block, out.size() - begin)));
      counters[b] = sampler.counters();
    });
  });
  SamplerCounters total;
  for (const SamplerCounters& c : counters) total += c;
  return total;
}

template void Sampler::Sample<float>(const Density&, std::span<DirectionSample<float>>);
template void Sampler::Sample<double>(const Density&, std::span<DirectionSample<double>>);
template void Sampler::SampleDirections<float>(const Density&, std::span<Vector3<float>>);
template void Sampler::SampleDirections<double>(const Density&, std::span<Vector3<double>>);
template SamplerCounters SampleParallel<float>(const Density&, std::span<DirectionSample<float>>,
                                               const SampleParallelOptions&);
template SamplerCounters SampleParallel<double>(const Density&, std::span<DirectionSample<double>>,
                                                const SampleParallelOptions&);

}  // namespace shs
