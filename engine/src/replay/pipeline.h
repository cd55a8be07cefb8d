// The batch pipeline that turns a stream's draws into samples: (1) lobe picks (hashed in SIMD,
// or given by SampleParallel's first pass); (2) the scalar cursor walk (Stream::Advance);
// (3) candidate directions, hashed and mapped in SIMD; (4) f and g in SIMD, then the pdf
// (mixture, paper) or the acceptance test (exact).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "proposal/proposal.h"
#include "replay/stream.h"
#include "shs/density.h"
#include "shs/sampler.h"

namespace shs::detail {

inline constexpr size_t kBatch = 1024;

// The draws exact mode evaluates to reach `expected` expected ones: a 5% and four-sigma margin
// past them, so that one round (or SampleParallel's block) rarely falls short. Exact mode's cost
// model counts the same margin.
inline double RoundDraws(double expected) { return 1.05 * expected + 4 * std::sqrt(expected) + 1; }

// Where samples go: records with pdfs (samples), or directions, with pdfs in an array of their
// own (pdfs) or without.
template <typename T>
struct Output {
  DirectionSample<T>* samples = nullptr;
  Vector3<T>* directions = nullptr;
  T* pdfs = nullptr;

  bool with_pdf() const { return samples != nullptr || pdfs != nullptr; }
};

// A sample without default member initializers, so that buffers of them are not zeroed.
template <typename T>
struct RawSample {
  T x, y, z, pdf;
};

// Exact mode's expected draws per sample for sizing rounds (the density's estimate, capped by
// the options' limit); throws kExhausted up front when Z+ says the limit would be exceeded.
double ExactDrawsPerSample(const Density& density, const SamplerOptions& options);

// Throws kExhausted: exact mode rejected `longest` draws in a row, the options' limit.
[[noreturn]] void RejectedInARow(uint64_t longest, const Density& density);

// Scratch for one batch at a time; one per thread.
class Pipeline {
 public:
  explicit Pipeline(bool hemisphere, GeneratorKind kind);

  // Mixture and paper modes: the stream's next n draws, one sample each. `picks`: the draws'
  // alias picks if known (SampleParallel's first pass), else null.
  template <typename T>
  void Proposals(Stream& stream, const Density& density, size_t n, const uint32_t* picks,
                 Output<T> out);

  // Exact mode: the stream's next n samples. Draws evaluated past the n-th acceptance are
  // given back to the stream (Stream::Save / Restore), so that the next call starts with them.
  template <typename T>
  void Exact(Stream& stream, const Density& density, size_t n, Output<T> out);

  // Exact mode over exactly n <= kBatch draws with known picks: every accepted one, in order,
  // into out[0, count) (out has room for n + 1), with its draw's offset plus `base` in
  // offsets. Returns count. Counts only candidates; the caller knows which draws it consumes.
  template <typename T>
  size_t ExactDraws(Stream& stream, const Density& density, size_t n, const uint32_t* picks,
                    RawSample<T>* out, uint32_t* offsets, uint32_t base);

 private:
  template <typename T>
  void Place(const Density& density, size_t n, const uint32_t* picked, T* x, T* y, T* z);
  template <typename T>
  void EvalFG(const Density& density, size_t n, const T* x, const T* y, const T* z, T* f, T* g);
  // Exact mode's directions, f and g for n draws whose acceptance words are known. A bounding
  // proposal (PlaceWithBounds) also gives the squeeze, returned (else null); f is then
  // evaluated only at the draws the squeeze leaves, unless `every_f` (pdfs want f+ everywhere).
  template <typename T>
  T* ExactEvaluate(const Density& density, size_t n, const uint32_t* picked, bool every_f, T* x,
                   T* y, T* z, T* f, T* g);
  template <typename T>
  void AcceptFlags(size_t n, T* f, const T* g, const T* squeeze, T inv_mass, uint8_t* ok) const;
  ProposalScratch Scratch();
  void Uniforms(size_t i, double& u, double& v) const;
  template <typename T>
  void Buffers(T*& x, T*& y, T*& z, T*& f, T*& g);
  template <typename T>
  void Staging(T*& x, T*& y, T*& z, T*& pdf);

  bool hemisphere_;
  GeneratorKind kind_;
  std::vector<uint32_t> picked_;
  std::vector<uint64_t> words_, words_b_, accept_;
  std::vector<uint8_t> ok_;
  std::vector<double> xd_, yd_, zd_, fd_, gd_;
  std::vector<float> xf_, yf_, zf_, ff_, gf_;
  std::vector<double> sxd_, syd_, szd_, spd_;  // exact mode's accepted samples
  std::vector<float> sxf_, syf_, szf_, spf_;
  std::vector<SavedLobe> saved_;
  // The squeeze's: the draw's uniforms in its cell, the squeeze, and the draws left to f.
  template <typename T>
  struct SqueezeBuffers {
    std::vector<T> squeeze, x, y, z, f;
  };
  template <typename T>
  SqueezeBuffers<T>& Squeeze();
  std::vector<double> ud_, vd_;
  std::vector<uint64_t> hashed_;
  std::vector<uint32_t> left_;
  SqueezeBuffers<float> squeeze_f_;
  SqueezeBuffers<double> squeeze_d_;
};

}  // namespace shs::detail
