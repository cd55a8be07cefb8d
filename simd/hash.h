// The counter generator's hash over a batch of words: shs/rng.h's Mix64 (SplitMix64's
// finalizer), a vector of 64-bit lanes at a time. Its scalar twin is Mix64 itself.
#pragma once

#include <cstddef>
#include <cstdint>

namespace shs::simd {

// out[k] = Mix64(in[k]) for k < n; in and out may be the same array.
//   Lanes: uint64_t.
//   Error: none (integer arithmetic, bit-identical to Mix64).
//   Range: any words, any n.
void Mix64Batch(size_t n, const uint64_t* in, uint64_t* out);

// out[k] = Mix64(base + k * step) for k < n (mod 2^64): the counter generator's words of n
// consecutive counters, made in lanes rather than stored and loaded first.
//   Lanes: uint64_t.
//   Error: none (integer arithmetic, bit-identical to Mix64).
//   Range: any base, step and n.
void Mix64Sequence(size_t n, uint64_t base, uint64_t step, uint64_t* out);

}  // namespace shs::simd
