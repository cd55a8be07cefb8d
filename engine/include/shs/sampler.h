// Per-thread sampling streams over a shared sequence set (DESIGN.md section 3, "Streams").
//
// A Sampler holds, for every lobe of its set, a cursor into the lobe's stored samples; the
// set itself is shared read-only. Stream s starts each lobe at a checkpoint chosen by a hash of
// (s, lobe), so streams are decorrelated and reproducible: the same (set, stream, sequence of
// calls) gives the same samples on any machine and thread. Cursors persist across densities,
// as a renderer draws from a new coefficient vector at every shading point.
//
// A Sampler is not thread-safe: use one per thread (or SampleParallel).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "shs/basis.h"
#include "shs/density.h"
#include "shs/export.h"
#include "shs/sequence.h"

namespace shs {

// When a stream has used every stored sample of a lobe once (it starts at a checkpoint and
// continues past the end at the first sample, so this is a full turn):
enum class Exhaustion : uint8_t {
  kWrap,    // reuse them, another turn (counted in SamplerCounters::wraps)
  kExtend,  // filter fresh candidates on the fly from a stream-private generator: the same
            // distribution, slower (counted in SamplerCounters::extended)
  kFail,    // throw shs::Error (kExhausted)
};

SHS_API const char* ExhaustionName(Exhaustion exhaustion);

struct SHS_API SamplerOptions {
  Exhaustion exhaustion = Exhaustion::kWrap;
  // Exact mode draws W / Z+ proposals per sample on average; this many rejections in a row
  // throw shs::Error (kExhausted) naming the acceptance, instead of spinning.
  uint64_t max_draws_per_sample = uint64_t{1} << 20;
};

struct SHS_API SamplerCounters {
  uint64_t samples = 0;     // returned
  uint64_t draws = 0;       // proposal draws: samples + rejections + discarded
  uint64_t rejections = 0;  // exact mode's rejected draws
  uint64_t discarded = 0;   // exact mode's accepted draws beyond a batch's last slot
  uint64_t candidates = 0;  // stored candidates stepped over, accepted ones included
  uint64_t wraps = 0;       // turns of reuse begun (see Exhaustion::kWrap)
  uint64_t extended = 0;    // draws filtered on the fly past the stored samples

  SamplerCounters& operator+=(const SamplerCounters& other);
};

// A direction and the density of the sampling mode at it, per steradian.
template <typename T>
struct DirectionSample {
  T x = 0, y = 0, z = 0, pdf = 0;
};

class SHS_API Sampler {
 public:
  Sampler(std::shared_ptr<const SequenceSet> set, uint64_t stream, SamplerOptions options = {});
  ~Sampler();
  Sampler(Sampler&&) noexcept;
  Sampler& operator=(Sampler&&) noexcept;

  // Fills `out` with samples of `density` (which must use this sampler's set) and their pdfs,
  // by the density's mode. Batches: lobe picks and cursor advances first, then directions and
  // pdfs for the whole batch with the SIMD kernels. T = float or double.
  template <typename T>
  void Sample(const Density& density, std::span<DirectionSample<T>> out);

  // Directions only: in mixture and paper modes the cheapest path (no basis is evaluated);
  // in exact mode the same accepted samples as Sample, without their pdfs.
  template <typename T>
  void SampleDirections(const Density& density, std::span<Vector3<T>> out);

  DirectionSample<double> Sample(const Density& density);

  const SamplerCounters& counters() const;
  uint64_t stream() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct SHS_API SampleParallelOptions {
  uint64_t first_stream = 0;
  size_t block = 4096;  // samples per block; block b is drawn by stream first_stream + b
  SamplerOptions sampler;
  int threads = 0;  // 0: as many as oneTBB offers
};

// Fills `out` in parallel with oneTBB: the result depends on neither the thread count nor the
// scheduling, only on the options. Returns the counters summed over all blocks.
template <typename T>
SHS_API SamplerCounters SampleParallel(const Density& density, std::span<DirectionSample<T>> out,
                                       const SampleParallelOptions& options = {});

}  // namespace shs
