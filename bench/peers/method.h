// One interface over every way to sample an SH / HSH density that the trade benchmarks
// compare: the engine's modes, the seed paper's algorithm, and the peers a renderer would pick
// instead. A Method is built once per degree (tables, baked sets) and then given coefficient
// vectors one after another, as a renderer gives it one per shading point.
//
// Methods (MethodNames):
//   naive           the seed's Algorithm 2 as written (peers/naive.h); its "pdf" is the
//                   paper's, not the density of its samples
//   engine_mixture  shs::Sampler, SampleMode::kMixture: draws g / W, returns g / W
//   engine_exact    shs::Sampler, SampleMode::kExact: draws f+ / Z+, returns f+ / Z+
//   engine_kernels  the same through the kernel-mixture proposal (Proposal::kKernels; the set
//                   must hold its lobe: KernelCandidates)
//   tabulated       f+ at the centres of an equal-area grid, marginal and conditional CDFs,
//                   binary search (pbrt-v4's and Mitsuba 3's piecewise-constant 2D
//                   distribution); pdf = cell value / integral of the tabulated function
//   alias           the same grid through one alias table over cells: O(1) per sample
//   bilinear        Mitsuba 3's continuous Marginal2D on the tent's nodes: the tent's density,
//                   drawn by inversion (marginal and blended conditional CDFs)
//   hierarchical    Jarosz, Carr and Jensen 2009: a quadtree over (cos theta, phi) whose
//                   child integrals are dot products of the coefficients with precomputed
//                   basis integrals, negatives clamped
//   rejection       uniform candidates accepted against the maximum of f (exact; the maximum
//                   is found by a grid search refined by local ascent, then padded)
// The grid methods and hierarchical sample a piecewise-constant approximation of f+ and
// return its pdf: true for their samples, but not f+ / Z+; the trade program measures how far.
//
// A Method is not thread-safe: one per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "peers/sets.h"
#include "shs/basis.h"
#include "shs/sampler.h"
#include "shs/sequence.h"
#include "shs/stats.h"

namespace shs::peers {

struct MethodOptions {
  Domain domain = Domain::kSphere;
  int degree = 8;
  // Engine and naive: the baked set (xorshift for naive). Others ignore it.
  std::shared_ptr<const SequenceSet> set;
  uint64_t stream = 1;            // engine stream, or the seed of a peer's generator
  bool double_precision = false;  // engine: sample in double (returned as float)
  double prune = 0;               // engine: Density's pruning threshold
  int tent_rings = 0;             // engine_tent: the tent's ring count R (0: the default rule)
  // tabulated, alias: rows = resolution (L+1) bands in cos theta, 2 rows columns in phi.
  int resolution = 4;
  // hierarchical: quadtree depth; 0 picks the smallest with 2^depth >= 4 (L+1) leaf rows.
  int depth = 0;
};

class Method {
 public:
  virtual ~Method() = default;

  // Everything that depends on the coefficient vector, (degree+1)^2 of them; throws
  // shs::Error for a vector the method cannot sample (non-finite, nowhere positive).
  virtual void SetCoefficients(std::span<const double> coeffs) = 0;

  virtual void Sample(std::span<DirectionSample<float>> out) = 0;
  virtual void SampleDirections(std::span<Vector3f> out) = 0;

  // Whether PDF is the density of the samples. Naive has none (its "pdf" depends on the basis
  // function that produced a sample); PDF then returns the target it claims, f+ / Z+.
  virtual bool HasPDF() const { return true; }
  virtual double PDF(const Vector3d& w) const = 0;

  // total times the probability of each cell of `grid` under PDF. Piecewise-constant methods
  // compute it exactly from their cells; the rest integrate PDF (ExpectedCounts).
  virtual std::vector<double> Expected(const DirectionGrid& grid, double total) const;

  // Events that break the method's claim, which the trade program reports: for rejection,
  // candidates found above the bound it searched for.
  virtual uint64_t anomalies() const { return 0; }
  // Turns of reuse of stored samples begun so far (the engine's SamplerCounters::wraps).
  virtual uint64_t reuses() const { return 0; }

  // Bytes the method holds for the current vector and degree, shared tables included (a
  // baked set counts in full).
  virtual size_t memory_bytes() const = 0;
};

std::span<const char* const> MethodNames();
std::unique_ptr<Method> MakeMethod(const std::string& name, const MethodOptions& options);

// Kernel-lobe candidates for about `samples` stored kernel samples at this degree (the lobe
// keeps 1 / (n + 1)^2 of its candidates, n = ceil(L / 2)).
inline uint64_t KernelCandidates(int degree, uint64_t samples) {
  const uint64_t n = static_cast<uint64_t>(degree + 1) / 2;
  return (n + 1) * (n + 1) * samples;
}

}  // namespace shs::peers
