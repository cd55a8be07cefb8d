// Sampling streams over a shared, read-only sequence set.
//
// A stream is ONE deterministic sequence of draws, named by (set, stream id, partition). Draw d
// picks a lobe (or kernel centre) by a counter-based word keyed by d, and takes that lobe's
// next stored sample: each lobe's cursor starts at a per-stream hashed origin and walks the
// pool in order. Exact mode accepts draw d by a second counter-based word keyed by d. So the
// stream's samples do not depend on who computes them or in what pieces:
// - Sample(n1) then Sample(n2) returns what Sample(n1 + n2) would, for the same density;
// - SampleParallel returns exactly the samples Sample would, bit for bit, on any number of
//   threads (it counts each block's lobe picks first, so that blocks start where the stream
//   stands there, then runs the blocks in parallel).
//
// What repeats, and when. A stream returns no stored sample of a lobe twice before it has used
// every stored sample of that lobe once; only then does the exhaustion policy apply (wrap:
// reuse, counted in `wraps` and `reused`; extend: fresh candidates filtered on the fly; fail:
// an error). Two streams with different ids start at independent hashed origins, so they are
// decorrelated but may overlap; independent consumers of one run (renderer threads, tiles,
// processes of a farm) should instead take partitions of one stream id: partition i of n
// walks its own segment, a disjoint n-th of every lobe's pool, and the policy applies once
// that segment is used up. Distinct partitions of one stream never return the same stored
// sample.
//
// Pools for N draws: a lobe with weight w_k of W receives about N w_k / W draws (exact mode:
// N W / Z+ draws for N samples), so no sample repeats while its pool (its segment, with
// partitions) holds more than that. `shs plan` sizes pools this way; BusiestPool() says how far
// a stream got.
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

// When a stream has used every stored sample of a lobe's pool (or of its partition's segment)
// once:
enum class Exhaustion : uint8_t {
  kWrap,    // reuse them, another turn (counted in SamplerCounters::wraps and ::reused)
  kExtend,  // filter fresh candidates on the fly, keyed by the stream: the same
            // distribution, slower (counted in SamplerCounters::extended)
  kFail,    // throw shs::Error (kExhausted)
};

SHS_API const char* ExhaustionName(Exhaustion exhaustion);

// Partition `index` of `count` of a stream: its own disjoint segment, floor(S / count) stored
// samples, of every lobe's pool of S, and its own lobe picks and acceptance words. {0, 1} is
// the whole stream.
struct SHS_API StreamPartition {
  uint32_t index = 0;
  uint32_t count = 1;
};

struct SHS_API SamplerOptions {
  Exhaustion exhaustion = Exhaustion::kWrap;
  // Exact mode draws W / Z+ proposals per sample on average; this many rejections in a row
  // throw shs::Error (kExhausted) naming the acceptance, instead of spinning.
  uint64_t max_draws_per_sample = uint64_t{1} << 20;
  StreamPartition partition;
};

// All but `discarded` depend only on the samples taken, not on how they were computed.
struct SHS_API SamplerCounters {
  uint64_t samples = 0;     // returned
  uint64_t draws = 0;       // proposal draws taken from the stream: samples + rejections
  uint64_t rejections = 0;  // exact mode's rejected draws
  uint64_t discarded = 0;   // exact mode's draws evaluated past the last sample and given back
                            // to the stream (they are its next ones); depends on batching
  uint64_t candidates = 0;  // stored candidates stepped over, accepted ones included
  uint64_t wraps = 0;       // turns of reuse begun (see Exhaustion::kWrap)
  uint64_t reused = 0;      // draws that returned a stored sample this stream had returned
  uint64_t extended = 0;    // draws filtered on the fly past the stored samples

  SamplerCounters& operator+=(const SamplerCounters& other);
};

// How far a stream has drawn into one lobe's pool: `draws` of it against the `segment` of
// stored samples it may use before any repeats (the pool, or the partition's share of it).
struct SHS_API PoolUse {
  LobeId lobe;
  bool kernel = false;  // the kernel-mixture proposal's lobe
  uint64_t draws = 0;
  uint64_t segment = 0;
  // draws / segment (infinite for an empty segment that was drawn); above 1, samples repeat.
  double turns() const;
};

// A direction and the density of the sampling mode at it, per steradian.
template <typename T>
struct DirectionSample {
  T x = 0, y = 0, z = 0, pdf = 0;
};

// Where a stream stands: its next draw, and per stored lobe k of the set how many earlier draws
// picked it (taken[k], SequenceSet::lobe_count() entries). With the draw index, that is all a
// process needs to compute the stream's next draws (the comment at the top says why).
struct SHS_API StreamPosition {
  uint64_t draw = 0;
  std::vector<uint64_t> taken;
};

class SHS_API Sampler {
 public:
  // Stream `stream` of the set, or the partition options.partition of it.
  Sampler(std::shared_ptr<const SequenceSet> set, uint64_t stream, SamplerOptions options = {});
  ~Sampler();
  Sampler(Sampler&&) noexcept;
  Sampler& operator=(Sampler&&) noexcept;

  // Fills `out` with the stream's next samples of `density` (which must use this sampler's
  // set) and their pdfs, by the density's mode. Batches: lobe picks and cursor advances
  // first, then directions and pdfs for the whole batch with the SIMD kernels. T = float or
  // double (which rounds exact mode's acceptance tests, so the two differ).
  template <typename T>
  void Sample(const Density& density, std::span<DirectionSample<T>> out);

  // The same samples as Sample, the directions and their pdfs in arrays of their own (of one
  // length), as renderers and numpy often keep them: written there directly, with no record
  // array in between.
  template <typename T>
  void Sample(const Density& density, std::span<Vector3<T>> directions, std::span<T> pdfs);

  // The same samples as Sample, computed on oneTBB threads (`threads`, 0: as many as oneTBB
  // offers): bit for bit what Sample would return, and the stream stands where it would.
  template <typename T>
  void SampleParallel(const Density& density, std::span<DirectionSample<T>> out, int threads = 0);

  // Directions only: in mixture and paper modes the cheapest path (no basis is evaluated);
  // in exact mode the same accepted samples as Sample, without their pdfs.
  template <typename T>
  void SampleDirections(const Density& density, std::span<Vector3<T>> out);

  DirectionSample<double> Sample(const Density& density);

  // One stream cut into draw ranges for several processes (shs-mpi sample): each takes a
  // range, learns where the stream stands at its start from the others' pick counts, and its
  // samples are exactly those the whole stream has there.
  StreamPosition position() const;
  // Moves the stream to `position` (its taken has lobe_count() entries), as if it had drawn up
  // to there; the counters keep what this sampler computed.
  void Seek(const StreamPosition& position);
  // Per stored lobe, the picks among the stream's draws [first, first + draws) (lobe_count()
  // entries), on oneTBB threads: picks depend on the draw index alone, and the stream does not
  // move.
  std::vector<uint64_t> CountPicks(const Density& density, uint64_t first, uint64_t draws,
                                   int threads = 0);
  // Takes the next `draws` draws on oneTBB threads and writes their samples to the front of
  // `out` (room for `draws`), in draw order: one per draw in mixture and paper modes, the
  // accepted ones in exact mode. Returns how many it wrote.
  template <typename T>
  size_t SampleDraws(const Density& density, uint64_t draws, std::span<DirectionSample<T>> out,
                     int threads = 0);

  SamplerCounters counters() const;
  // The lobe this stream has drawn most, against its segment (nothing drawn: all zero).
  PoolUse BusiestPool() const;
  uint64_t stream() const;
  StreamPartition partition() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct SHS_API SampleParallelOptions {
  uint64_t stream = 0;
  SamplerOptions sampler;  // its partition included
  int threads = 0;         // 0: as many as oneTBB offers
  // Proposal draws per block, at most 2^24 (0: chosen by the count and the threads). The
  // result does not depend on it.
  size_t block = 0;
};

// The first out.size() samples of stream `options.stream` (its partition options.sampler.
// partition), in parallel with oneTBB: exactly what Sampler(set, stream, options.sampler)
// .Sample(density, out) returns, for any thread count. Returns that sampler's counters.
template <typename T>
SHS_API SamplerCounters SampleParallel(const Density& density, std::span<DirectionSample<T>> out,
                                       const SampleParallelOptions& options = {});

}  // namespace shs
