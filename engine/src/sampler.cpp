#include "shs/sampler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "shs/error.h"
#include "simd/basis.h"
#include "simd/lobe.h"
#include "validate.h"

namespace shs {
namespace {

constexpr size_t kBatch = 256;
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
};

struct LobeState {
  LobeCursor at;
  uint64_t used = 0;  // samples taken since the stream started (or last reused) this pool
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
  candidates += o.candidates;
  wraps += o.wraps;
  extended += o.extended;
  return *this;
}

struct Sampler::State {
  std::shared_ptr<const SequenceSet> set;
  uint64_t stream;
  SamplerOptions options;
  SamplerCounters counters;
  GeneratorKind kind;
  bool hemisphere;
  std::vector<LobeReplay> replay;
  std::vector<LobeState> lobes;
  CounterRng picks;
  // Scratch for one batch.
  std::vector<uint32_t> picked, pending;
  std::vector<double> ud, vd, xd, yd, zd, fd, gd;
  std::vector<float> uf, vf, xf, yf, zf, ff, gf;

  State(std::shared_ptr<const SequenceSet> s, uint64_t stream_id, SamplerOptions o)
      : set(std::move(s)),
        stream(stream_id),
        options(o),
        kind(set->generator()),
        hemisphere(set->domain() == Domain::kHemisphere),
        picks(Mix64(set->seed() ^ kPickSalt), stream_id) {
    replay.resize(set->lobe_count());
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
    }
    for (auto* v : {&ud, &vd, &xd, &yd, &zd, &fd, &gd}) v->resize(kBatch);
    for (auto* v : {&uf, &vf, &xf, &yf, &zf, &ff, &gf}) v->resize(kBatch);
    picked.resize(kBatch);
  }

  void Start(size_t k) {
    LobeState& s = lobes[k];
    const LobeReplay& r = replay[k];
    s.started = true;
    if (r.checkpoints == 0) {
      s.at = {};
      return;
    }
    const uint64_t which = Mix64(stream ^ Mix64(k + 0x9E3779B97F4A7C15ull)) % r.checkpoints;
    s.at = set->Checkpoint(k, which);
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

  // Past the stored samples: Algorithm 1 on the fly, from this stream's own generators.
  void ExtendedCandidate(size_t k, uint64_t& a, uint64_t& b) {
    LobeState& s = lobes[k];
    const LobeReplay& r = replay[k];
    const double sign = r.id.sign == Sign::kPositive ? 1.0 : -1.0;
    for (;;) {
      a = s.extend_candidates.Next();
      b = s.extend_candidates.Next();
      const double u = UnitDouble(a), v = UnitDouble(b);
      const double threshold = UnitDouble(s.extend_thresholds.Next()) * r.bound;
      double y;
      simd::EvalLobeScalar(hemisphere, r.l, r.m, 1, &u, &v, &y);
      ++counters.candidates;
      if (threshold < sign * y) break;
    }
    ++counters.extended;
  }

  // The raw outputs (a, b) of lobe k's next sample.
  void NextCandidate(size_t k, uint64_t& a, uint64_t& b) {
    LobeState& s = lobes[k];
    if (!s.started) Start(k);
    const LobeReplay& r = replay[k];
    if (!s.extended && s.used == r.samples) Exhausted(k);
    if (s.extended) {
      ExtendedCandidate(k, a, b);
      return;
    }
    if (s.at.sample == r.samples) s.at = set->Checkpoint(k, 0);
    ++s.used;
    uint64_t skip = 0;
    ReadSkip(r.skips, s.at.byte, skip);  // validated at load: never runs past the end
    s.at.candidate += skip;
    counters.candidates += skip + 1;
    if (kind == GeneratorKind::kCounter) {
      const uint64_t c = r.base + 2 * s.at.candidate;
      a = CounterRng::Hash(r.key, c);
      b = CounterRng::Hash(r.key, c + 1);
    } else {
      Xorshift64Star g = Xorshift64Star::FromState(s.at.state);
      if (kind == GeneratorKind::kXorshiftJump) {
        g.Advance(2 * skip);
      } else {
        g.Discard(2 * skip);
      }
      a = g.Next();
      b = g.Next();
      s.at.state = g.state();
    }
    ++s.at.candidate;
    ++s.at.sample;
  }

  // Proposal draws for n slots: lobe picks by the alias table, then each lobe's next sample.
  template <typename T>
  void Draw(const Density& density, size_t n, T* u, T* v) {
    const auto lobes_of = density.lobes();
    const auto threshold = density.alias_threshold();
    const auto alias = density.alias();
    const uint64_t count = lobes_of.size();
    for (size_t i = 0; i < n; ++i) {
      const uint64_t bits = picks.Next();
      uint32_t j = static_cast<uint32_t>(((bits >> 32) * count) >> 32);
      if ((bits & 0xFFFFFFFFull) >= threshold[j]) j = alias[j];
      picked[i] = j;
      uint64_t a, b;
      NextCandidate(lobes_of[j].stored, a, b);
      u[i] = Unit<T>(a);
      v[i] = Unit<T>(b);
    }
    counters.draws += n;
  }

  template <typename T>
  void Buffers(T*& u, T*& v, T*& x, T*& y, T*& z, T*& f, T*& g) {
    if constexpr (sizeof(T) == 4) {
      u = uf.data(), v = vf.data(), x = xf.data(), y = yf.data(), z = zf.data();
      f = ff.data(), g = gf.data();
    } else {
      u = ud.data(), v = vd.data(), x = xd.data(), y = yd.data(), z = zd.data();
      f = fd.data(), g = gd.data();
    }
  }

  template <typename T>
  void EvalFG(const Density& density, size_t n, const T* x, const T* y, const T* z, T* f, T* g) {
    const T* coeffs;
    if constexpr (sizeof(T) == 4) {
      coeffs = density.normalized_coefficients_float().data();
    } else {
      coeffs = density.normalized_coefficients().data();
    }
    simd::EvalDensityProposal<T>(hemisphere, density.degree(), coeffs, n, x, y, z, f, g);
  }

  // Mixture and paper modes: one draw per sample.
  template <typename T>
  void Proposals(const Density& density, std::span<DirectionSample<T>> out, bool with_pdf) {
    T *u, *v, *x, *y, *z, *f, *g;
    Buffers(u, v, x, y, z, f, g);
    const T inv_mass = static_cast<T>(1 / density.NormalizedProposalMass());
    for (size_t begin = 0; begin < out.size(); begin += kBatch) {
      const size_t n = std::min(kBatch, out.size() - begin);
      Draw(density, n, u, v);
      simd::MapDirections<T>(hemisphere, n, u, v, x, y, z);
      if (with_pdf && density.mode() == SampleMode::kMixture) {
        EvalFG(density, n, x, y, z, f, g);
        for (size_t i = 0; i < n; ++i) f[i] = g[i] * inv_mass;
      } else if (with_pdf) {
        // The paper: pick probability times the picked basis function normalized by its peak.
        for (size_t i = 0; i < n; ++i) {
          const Density::Lobe& lobe = density.lobes()[picked[i]];
          const double du = u[i], dv = v[i];
          double value;
          simd::EvalLobeScalar(hemisphere, lobe.l, lobe.m, 1, &du, &dv, &value);
          f[i] = static_cast<T>(lobe.weight / density.NormalizedProposalMass() *
                                std::max(lobe.sign * value, 0.0) / lobe.bound);
        }
      }
      for (size_t i = 0; i < n; ++i) out[begin + i] = {x[i], y[i], z[i], with_pdf ? f[i] : T(0)};
    }
    counters.samples += out.size();
  }

  // Exact mode: every slot draws until a proposal is accepted with probability f+ / g.
  template <typename T>
  void Exact(const Density& density, std::span<DirectionSample<T>> out) {
    T *u, *v, *x, *y, *z, *f, *g;
    Buffers(u, v, x, y, z, f, g);
    const T inv_mass = static_cast<T>(1 / density.NormalizedPositiveMass());
    for (size_t begin = 0; begin < out.size(); begin += kBatch) {
      const size_t n = std::min(kBatch, out.size() - begin);
      pending.resize(n);
      for (size_t i = 0; i < n; ++i) pending[i] = static_cast<uint32_t>(begin + i);
      for (uint64_t round = 0; !pending.empty(); ++round) {
        if (round == options.max_draws_per_sample) {
          throw Error(ErrorCode::kExhausted, "Sampler: exact mode needed more than " +
                                                 std::to_string(options.max_draws_per_sample) +
                                                 " draws for one sample (acceptance Z+/W = " +
                                                 detail::Format(density.Acceptance()) + ")");
        }
        const size_t m = pending.size();
        Draw(density, m, u, v);
        simd::MapDirections<T>(hemisphere, m, u, v, x, y, z);
        EvalFG(density, m, x, y, z, f, g);
        size_t still = 0;
        for (size_t i = 0; i < m; ++i) {
          const T positive = std::max(f[i], T(0));
          if (Unit<T>(picks.Next()) * g[i] < positive) {
            out[pending[i]] = {x[i], y[i], z[i], positive * inv_mass};
          } else {
            pending[still++] = pending[i];
          }
        }
        counters.rejections += still;
        pending.resize(still);
      }
    }
    counters.samples += out.size();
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
  if (density.mode() == SampleMode::kExact) {
    state_->Exact(density, out);
  } else {
    state_->Proposals(density, out, true);
  }
}

template <typename T>
void Sampler::SampleDirections(const Density& density, std::span<Vector3<T>> out) {
  CheckSameSet(density, *state_->set);
  std::vector<DirectionSample<T>> buffer(std::min(out.size(), kBatch));
  for (size_t begin = 0; begin < out.size(); begin += kBatch) {
    const size_t n = std::min(kBatch, out.size() - begin);
    const std::span<DirectionSample<T>> part(buffer.data(), n);
    if (density.mode() == SampleMode::kExact) {
      state_->Exact(density, part);
    } else {
      state_->Proposals(density, part, false);
    }
    for (size_t i = 0; i < n; ++i) out[begin + i] = {part[i].x, part[i].y, part[i].z};
  }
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
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks, 1), [&](const auto& range) {
      for (size_t b = range.begin(); b != range.end(); ++b) {
        Sampler sampler(density.set_ptr(), options.first_stream + b, options.sampler);
        const size_t begin = b * options.block;
        sampler.Sample(density, out.subspan(begin, std::min(options.block, out.size() - begin)));
        counters[b] = sampler.counters();
      }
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
