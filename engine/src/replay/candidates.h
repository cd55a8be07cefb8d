// Candidate k of a stored lobe: the one definition that the bake, the replay and the
// extension share (engine/DESIGN.md sections 3, 4 and 8), so that they agree bit for bit.
//
// A lobe's candidates come from its candidate stream s: candidate k's uniforms (u, v) are
// outputs 2k and 2k + 1 of stream s, its threshold r is output k of stream s + 1. With the
// counter generator, output j of a stream is Hash(key, counter + j), so candidate k's u is
// Mix64(CandidateInput(origin, k)) and v is Mix64 of that input plus the golden gamma
// (simd::CandidateDirections hashes the same way). With xorshift, they are the next two
// outputs after skipping 2 (k - previous - 1). Candidate k is accepted when r B < s Y(u, v):
// the lobe's sign s, its bound B, Y the basis function (or the zonal kernel K(1 - 2u)).
#pragma once

#include <cstdint>
#include <vector>

#include "proposal/kernel_grid.h"
#include "shs/lobes.h"
#include "shs/rng.h"

namespace shs::detail {

// The hash input of candidate 0 of a counter-generator stream.
inline uint64_t CandidateOrigin(uint64_t seed, uint64_t stream) {
  const CounterRng counter(seed, stream);
  return counter.key() + counter.counter() * kGoldenGamma;
}

// The hash input of candidate k's u; v's is that plus the golden gamma.
constexpr uint64_t CandidateInput(uint64_t origin, uint64_t k) {
  return origin + k * (2 * kGoldenGamma);
}

inline void CandidateUniforms(uint64_t input, double& u, double& v) {
  u = UnitDouble(Mix64(input));
  v = UnitDouble(Mix64(input + kGoldenGamma));
}

// The candidates of one lobe in order from candidate `first`, with their thresholds.
class CandidateSource {
 public:
  CandidateSource(GeneratorKind kind, uint64_t seed, uint64_t candidate_stream, uint64_t first)
      : counter_(kind == GeneratorKind::kCounter),
        candidates_(seed, candidate_stream),
        thresholds_(seed, candidate_stream + 1),
        origin_(CandidateOrigin(seed, candidate_stream)),
        threshold_rng_(seed, candidate_stream + 1),
        next_(first) {
    if (!counter_) {
      candidates_.Jump(2 * first);
      thresholds_.Jump(first);
    }
  }

  // u, v of the next candidate and its threshold r, all in [0, 1).
  void Next(double& u, double& v, double& r) {
    if (counter_) {
      CandidateUniforms(CandidateInput(origin_, next_), u, v);
      r = UnitDouble(CounterRng::Hash(threshold_rng_.key(), threshold_rng_.counter() + next_));
    } else {
      u = UnitDouble(candidates_.Next());
      v = UnitDouble(candidates_.Next());
      r = UnitDouble(thresholds_.Next());
    }
    ++next_;
  }

 private:
  bool counter_;
  Xorshift64Star candidates_, thresholds_;
  uint64_t origin_;
  CounterRng threshold_rng_;
  uint64_t next_;
};

// The acceptance test of one lobe's candidates: r B < s Y(u, v).
class LobeTest {
 public:
  // A basis function's lobe.
  LobeTest(bool hemisphere, int l, int m, Sign sign, double bound)
      : hemisphere_(hemisphere),
        l_(l),
        m_(m),
        sign_(sign == Sign::kPositive ? 1 : -1),
        bound_(bound) {}
  // The zonal kernel's lobe about +z.
  LobeTest(const ZonalKernel* kernel, double bound) : kernel_(kernel), bound_(bound) {}

  double bound() const { return bound_; }

  // One candidate, in plain arithmetic and libm: the same on every CPU.
  bool Accepts(double u, double v, double r) const;

  // n candidates; appends base + i for each accepted i. Basis functions are evaluated in
  // SIMD, whose result decides unless it lies within 1e-12 B of the threshold, where Accepts
  // decides: so the outcome does not depend on the SIMD target.
  void AcceptBatch(size_t n, const double* u, const double* v, const double* r, uint32_t base,
                   std::vector<uint32_t>& accepted) const;

 private:
  const ZonalKernel* kernel_ = nullptr;
  bool hemisphere_ = false;
  int l_ = 0, m_ = 0;
  double sign_ = 1;
  double bound_;
};

}  // namespace shs::detail
