// One stream computed in parallel (shs/sampler.h's Sampler::SampleParallel and SampleParallel).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "replay/stream.h"
#include "shs/density.h"
#include "shs/sampler.h"

namespace shs::detail {

// What SampleParallel allocates (picks, counts, exact mode's accepted draws, per-thread
// streams), kept from wave to wave and, by a Sampler, from call to call: reallocating and
// zeroing them each time cost more than the sampling at low degree.
class ParallelScratch {
 public:
  ParallelScratch();
  ~ParallelScratch();
  ParallelScratch(ParallelScratch&&) noexcept;
  ParallelScratch& operator=(ParallelScratch&&) noexcept;
  struct Buffers;
  std::unique_ptr<Buffers> buffers;
};

// The stream's next out.size() samples of `density`, exactly those Pipeline would return one
// batch after another, computed on oneTBB threads (`threads`, 0: all) in blocks of `block`
// draws (0: chosen by the count and the threads); leaves the stream where they end.
template <typename T>
void SampleParallel(Stream& stream, const Density& density, std::span<DirectionSample<T>> out,
                    int threads, size_t block, ParallelScratch& scratch);

// Per stored lobe k of the set, counts[k] += the picks of lobe k among the stream's draws
// [first, first + draws), which are not taken (the stream does not move).
void CountStreamPicks(const Stream& stream, const Density& density, uint64_t first, uint64_t draws,
                      int threads, std::span<uint64_t> counts, ParallelScratch& scratch);

// The stream's next `draws` draws taken, their samples written to the front of `out` (room for
// `draws`) in draw order: one per draw in mixture and paper modes, the accepted ones in exact
// mode. Returns their count.
template <typename T>
size_t SampleDraws(Stream& stream, const Density& density, uint64_t draws,
                   std::span<DirectionSample<T>> out, int threads, ParallelScratch& scratch);

// The first pass over draws [first, first + n) (n <= kBatch of pipeline.h): their picks, and
// counts[q_of_entry[pick]] incremented for each (`words`: n words of scratch).
void PickAndCount(const Stream& stream, const Density& density, uint64_t first, size_t n,
                  const uint32_t* q_of_entry, uint32_t* picks, uint32_t* counts, uint64_t* words);

}  // namespace shs::detail
