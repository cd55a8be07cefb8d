#include "replay/pipeline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "proposal/proposal.h"
#include "shs/error.h"
#include "simd/basis.h"
#include "simd/directions.h"
#include "simd/lobe.h"
#include "validate.h"

namespace shs::detail {
namespace {

template <typename T>
T Unit(uint64_t bits) {
  if constexpr (sizeof(T) == 4) {
    return UnitFloat(bits);
  } else {
    return UnitDouble(bits);
  }
}

template <typename T>
void Emit(Output<T> out, size_t begin, size_t n, const T* x, const T* y, const T* z, const T* pdf) {
  if (out.samples != nullptr) {
    for (size_t i = 0; i < n; ++i) out.samples[begin + i] = {x[i], y[i], z[i], pdf[i]};
    return;
  }
  simd::InterleaveDirections<T>(n, x, y, z, reinterpret_cast<T*>(out.directions + begin));
  if (out.pdfs != nullptr) std::copy(pdf, pdf + n, out.pdfs + begin);
}

// Rejections in a row after `consumed` draws flagged `ok`, from the run carried in; `longest`:
// the longest run, carried in included, counted gap by gap only where it could reach `limit`.
uint64_t RunAfter(const uint8_t* ok, size_t consumed, uint64_t run, uint64_t limit,
                  uint64_t& longest) {
  longest = run;
  if (run + consumed >= limit) {
    for (size_t i = 0; i < consumed; ++i) {
      run = ok[i] ? 0 : run + 1;
      longest = std::max(longest, run);
    }
    return run;
  }
  size_t last = consumed;  // just past the last acceptance, if any
  while (last > 0 && !ok[last - 1]) --last;
  return last == 0 ? run + consumed : consumed - last;
}

}  // namespace

void RejectedInARow(uint64_t longest, const Density& density) {
  throw Error(ErrorCode::kExhausted,
              "Sampler: exact mode rejected " + std::to_string(longest) +
                  " proposals in a row (acceptance Z+/W = " + Format(density.Acceptance()) + ")");
}

double ExactDrawsPerSample(const Density& density, const SamplerOptions& options) {
  const double limit = static_cast<double>(options.max_draws_per_sample);
  const double per_sample = 1 / density.EstimatedAcceptance();
  // The estimate may be a lower bound of the acceptance: only Z+ may refuse.
  if (!(per_sample <= limit) && !(1 / density.Acceptance() <= limit)) {
    // Say what it would cost up front instead of spinning until the limit.
    throw Error(ErrorCode::kExhausted,
                "Sampler: exact mode would draw " + Format(1 / density.Acceptance()) +
                    " proposals per sample (acceptance Z+/W = " + Format(density.Acceptance()) +
                    "), more than max_draws_per_sample " +
                    std::to_string(options.max_draws_per_sample));
  }
  return std::min(per_sample, limit);
}

Pipeline::Pipeline(bool hemisphere, GeneratorKind kind) : hemisphere_(hemisphere), kind_(kind) {
  for (auto* v : {&xd_, &yd_, &zd_, &fd_, &gd_}) v->resize(kBatch);
  for (auto* v : {&xf_, &yf_, &zf_, &ff_, &gf_}) v->resize(kBatch);
  // Exact mode stages under a batch of samples, plus a round's, plus a spare slot for its
  // branch-free fill.
  for (auto* v : {&sxf_, &syf_, &szf_, &spf_}) v->resize(2 * kBatch + 1);
  for (auto* v : {&sxd_, &syd_, &szd_, &spd_}) v->resize(2 * kBatch + 1);
  picked_.resize(kBatch);
  for (auto* v : {&ud_, &vd_}) v->resize(kBatch);
  hashed_.resize(2 * kBatch);
  left_.resize(kBatch);
  for (auto* v :
       {&squeeze_f_.squeeze, &squeeze_f_.x, &squeeze_f_.y, &squeeze_f_.z, &squeeze_f_.f}) {
    v->resize(kBatch);
  }
  for (auto* v :
       {&squeeze_d_.squeeze, &squeeze_d_.x, &squeeze_d_.y, &squeeze_d_.z, &squeeze_d_.f}) {
    v->resize(kBatch);
  }
  words_.resize(kBatch);
  words_b_.resize(kBatch);
  accept_.resize(kBatch);
  ok_.resize(kBatch);
}

template <typename T>
void Pipeline::Buffers(T*& x, T*& y, T*& z, T*& f, T*& g) {
  if constexpr (sizeof(T) == 4) {
    x = xf_.data(), y = yf_.data(), z = zf_.data();
    f = ff_.data(), g = gf_.data();
  } else {
    x = xd_.data(), y = yd_.data(), z = zd_.data();
    f = fd_.data(), g = gd_.data();
  }
}

template <typename T>
void Pipeline::Staging(T*& x, T*& y, T*& z, T*& pdf) {
  if constexpr (sizeof(T) == 4) {
    x = sxf_.data(), y = syf_.data(), z = szf_.data(), pdf = spf_.data();
  } else {
    x = sxd_.data(), y = syd_.data(), z = szd_.data(), pdf = spd_.data();
  }
}

// The draws' directions, in the frames of the entries picked.
template <typename T>
void Pipeline::Place(const Density& density, size_t n, const uint32_t* picked, T* x, T* y, T* z) {
  density.proposal_density().Place(kind_ == GeneratorKind::kCounter, n, picked, words_.data(),
                                   words_b_.data(), x, y, z, Scratch());
}

// u and v of draw i, for the paper's pdf.
void Pipeline::Uniforms(size_t i, double& u, double& v) const {
  if (kind_ == GeneratorKind::kCounter) {
    u = UnitDouble(Mix64(words_[i]));
    v = UnitDouble(Mix64(words_[i] + kGoldenGamma));
  } else {
    u = UnitDouble(words_[i]);
    v = UnitDouble(words_b_[i]);
  }
}

template <typename T>
void Pipeline::EvalFG(const Density& density, size_t n, const T* x, const T* y, const T* z, T* f,
                      T* g) {
  density.proposal_density().EvaluateFG(n, x, y, z, f, g, Scratch());
}

ProposalScratch Pipeline::Scratch() {
  return {xd_.data(), yd_.data(), zd_.data(), fd_.data(),
          gd_.data(), ud_.data(), vd_.data(), hashed_.data()};
}

template <typename T>
Pipeline::SqueezeBuffers<T>& Pipeline::Squeeze() {
  if constexpr (sizeof(T) == 4) {
    return squeeze_f_;
  } else {
    return squeeze_d_;
  }
}

template <typename T>
T* Pipeline::ExactEvaluate(const Density& density, size_t n, const uint32_t* picked, bool every_f,
                           T* x, T* y, T* z, T* f, T* g) {
  const ProposalDensity& proposal = density.proposal_density();
  SqueezeBuffers<T>& b = Squeeze<T>();
  T* squeeze = b.squeeze.data();
  if (!proposal.PlaceWithBounds(kind_ == GeneratorKind::kCounter, n, picked, words_.data(),
                                words_b_.data(), x, y, z, g, squeeze, Scratch())) {
    Place(density, n, picked, x, y, z);
    EvalFG(density, n, x, y, z, f, g);
    return nullptr;
  }
  if (every_f) {
    proposal.EvaluateFOnly(n, x, y, z, f);
    return squeeze;
  }
  // Gather the draws the squeeze does not accept, evaluate f there, scatter it back; the
  // squeezed draws' f stands at the squeeze (never read but defined).
  size_t left = 0;
  for (size_t i = 0; i < n; ++i) {
    left_[left] = static_cast<uint32_t>(i);
    left += !(Unit<T>(accept_[i]) * g[i] < squeeze[i]);
    f[i] = squeeze[i];
  }
  for (size_t k = 0; k < left; ++k) {
    const uint32_t i = left_[k];
    b.x[k] = x[i], b.y[k] = y[i], b.z[k] = z[i];
  }
  proposal.EvaluateFOnly(left, b.x.data(), b.y.data(), b.z.data(), b.f.data());
  for (size_t k = 0; k < left; ++k) f[left_[k]] = b.f[k];
  return squeeze;
}

template <typename T>
void Pipeline::Proposals(Stream& stream, const Density& density, size_t n, const uint32_t* picks,
                         Output<T> out) {
  T *x, *y, *z, *f, *g;
  Buffers(x, y, z, f, g);
  const T inv_mass = static_cast<T>(1 / density.NormalizedProposalMass());
  const bool hashed = kind_ == GeneratorKind::kCounter;
  // Directions only, in the lobes' own frame: mapped straight into the caller's interleaved
  // array.
  const bool straight = !out.with_pdf() && density.proposal_density().places_in_lobe_frame();
  static_assert(sizeof(Vector3<T>) == 3 * sizeof(T));
  for (size_t begin = 0; begin < n; begin += kBatch) {
    const size_t m = std::min(kBatch, n - begin);
    const uint32_t* picked = picks ? picks + begin : picked_.data();
    if (picks == nullptr) stream.Pick(density, stream.draw(), m, picked_.data(), words_.data());
    stream.Advance(density, m, picked, words_.data(), words_b_.data());
    if (straight) {
      simd::CandidateDirectionsInterleaved<T>(hemisphere_, hashed, m, words_.data(),
                                              words_b_.data(),
                                              reinterpret_cast<T*>(out.directions + begin));
      continue;
    }
    const bool mixture_pdf = out.with_pdf() && density.mode() == SampleMode::kMixture;
    if (!mixture_pdf ||
        !density.proposal_density().PlaceWithG(hashed, m, picked, words_.data(), words_b_.data(), x,
                                               y, z, g, Scratch())) {
      Place(density, m, picked, x, y, z);
      if (mixture_pdf) EvalFG(density, m, x, y, z, f, g);
    }
    if (mixture_pdf) {
      for (size_t i = 0; i < m; ++i) f[i] = g[i] * inv_mass;
    } else if (out.with_pdf()) {
      // The paper: pick probability times the picked basis function normalized by its peak.
      for (size_t i = 0; i < m; ++i) {
        const Density::Lobe& lobe = density.lobes()[picked[i]];
        double du, dv, value;
        Uniforms(i, du, dv);
        simd::EvalLobeScalar(hemisphere_, lobe.l, lobe.m, 1, &du, &dv, &value);
        f[i] = static_cast<T>(lobe.weight / density.NormalizedProposalMass() *
                              std::max(lobe.sign * value, 0.0) / lobe.bound);
      }
    }
    Emit(out, begin, m, x, y, z, f);
  }
  stream.counters().samples += n;
  stream.counters().draws += n;
}

// ok[i] = draw i is accepted: U g < f+, or U g < s where the proposal has a squeeze s <= f;
// then f[i] = f+ inv_mass, the pdf. One pass in lanes.
template <typename T>
void Pipeline::AcceptFlags(size_t n, T* f, const T* g, const T* squeeze, T inv_mass,
                           uint8_t* ok) const {
  const uint64_t* words = accept_.data();
  if (squeeze != nullptr) {
    for (size_t i = 0; i < n; ++i) {
      const T positive = std::max(f[i], T(0)), u = Unit<T>(words[i]) * g[i];
      ok[i] = static_cast<uint8_t>((u < positive) | (u < squeeze[i]));
      f[i] = positive * inv_mass;
    }
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    const T positive = std::max(f[i], T(0));
    ok[i] = static_cast<uint8_t>(Unit<T>(words[i]) * g[i] < positive);
    f[i] = positive * inv_mass;
  }
}

// Rounds draw about as many proposals as the acceptance says the remaining samples need, so
// they stay full for the SIMD kernels. Accepted samples are staged until a batch is full. A
// round that reaches the n-th acceptance consumes the draws up to it: the stream's cursors go
// back to where they stood before the round (Save / Restore) and walk only those again, so
// the evaluated rest stays the stream's next draws (counted in `discarded`).
template <typename T>
void Pipeline::Exact(Stream& stream, const Density& density, size_t n, Output<T> out) {
  T *x, *y, *z, *f, *g;
  Buffers(x, y, z, f, g);
  T *sx, *sy, *sz, *spdf;
  Staging(sx, sy, sz, spdf);
  const bool pdf = out.with_pdf();
  const T inv_mass = pdf ? static_cast<T>(1 / density.NormalizedPositiveMass()) : T(0);
  const uint64_t limit = stream.options().max_draws_per_sample;
  double per_sample = ExactDrawsPerSample(density, stream.options());
  SamplerCounters& counters = stream.counters();
  uint64_t seen = 0, seen_accepted = 0;
  size_t produced = 0, staged = 0;
  while (produced + staged < n) {
    const size_t need = n - produced - staged;
    const double expected = static_cast<double>(need) * per_sample;
    const size_t m = static_cast<size_t>(std::min<double>(kBatch, std::ceil(RoundDraws(expected))));
    const uint64_t first = stream.draw(), candidates = counters.candidates;
    stream.Pick(density, first, m, picked_.data(), words_.data());
    // Only a round that can reach the need can end before its last draw.
    const bool may_give_back = need < m;
    if (may_give_back) stream.Save(density, m, picked_.data(), saved_);
    stream.Advance(density, m, picked_.data(), words_.data(), words_b_.data());
    stream.AcceptWords(first, m, accept_.data());
    const T* squeeze = ExactEvaluate(density, m, picked_.data(), pdf, x, y, z, f, g);
    // The acceptance flags first, in lanes (f becomes the pdf f+ / Z+); then the compaction,
    // branch-free since acceptance is a coin flip: every draw is written to the next free
    // slot, which advances only on acceptance, until `need` are accepted (the draws consumed).
    uint8_t* ok = ok_.data();
    AcceptFlags(m, f, g, squeeze, inv_mass, ok);
    size_t accepted = 0, consumed = 0;
    for (; consumed < m && accepted < need; ++consumed) {
      const size_t slot = staged + accepted;
      sx[slot] = x[consumed];
      sy[slot] = y[consumed];
      sz[slot] = z[consumed];
      spdf[slot] = f[consumed];
      accepted += ok[consumed];
    }
    uint64_t longest = 0;
    const uint64_t run = RunAfter(ok, consumed, stream.rejected_in_a_row, limit, longest);
    if (consumed < m) {
      stream.Restore(saved_, first, candidates);
      stream.Advance(density, consumed, picked_.data(), words_.data(), words_b_.data());
      counters.discarded += m - consumed;
    }
    counters.draws += consumed;
    counters.rejections += consumed - accepted;
    stream.rejected_in_a_row = run;
    staged += accepted;
    seen += consumed;
    seen_accepted += accepted;
    if (seen_accepted >= 16) {
      per_sample = static_cast<double>(seen) / static_cast<double>(seen_accepted);
    }
    if (longest >= limit) RejectedInARow(longest, density);
    if (staged >= kBatch || produced + staged == n) {
      Emit(out, produced, staged, sx, sy, sz, spdf);
      produced += staged;
      staged = 0;
    }
  }
  counters.samples += n;
}

template <typename T>
size_t Pipeline::ExactDraws(Stream& stream, const Density& density, size_t n, const uint32_t* picks,
                            RawSample<T>* out, uint32_t* offsets, uint32_t base) {
  T *x, *y, *z, *f, *g;
  Buffers(x, y, z, f, g);
  const T inv_mass = static_cast<T>(1 / density.NormalizedPositiveMass());
  const uint64_t first = stream.draw();
  stream.Advance(density, n, picks, words_.data(), words_b_.data());
  stream.AcceptWords(first, n, accept_.data());
  const T* squeeze = ExactEvaluate(density, n, picks, true, x, y, z, f, g);
  uint8_t* ok = ok_.data();
  AcceptFlags(n, f, g, squeeze, inv_mass, ok);
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    out[count] = {x[i], y[i], z[i], f[i]};
    offsets[count] = base + static_cast<uint32_t>(i);
    count += ok[i];
  }
  return count;
}

template void Pipeline::Proposals<float>(Stream&, const Density&, size_t, const uint32_t*,
                                         Output<float>);
template void Pipeline::Proposals<double>(Stream&, const Density&, size_t, const uint32_t*,
                                          Output<double>);
template void Pipeline::Exact<float>(Stream&, const Density&, size_t, Output<float>);
template void Pipeline::Exact<double>(Stream&, const Density&, size_t, Output<double>);
template size_t Pipeline::ExactDraws<float>(Stream&, const Density&, size_t, const uint32_t*,
                                            RawSample<float>*, uint32_t*, uint32_t);
template size_t Pipeline::ExactDraws<double>(Stream&, const Density&, size_t, const uint32_t*,
                                             RawSample<double>*, uint32_t*, uint32_t);

}  // namespace shs::detail
