// Alias-table picks over a batch of uniform words: the table of engine/src/proposal's
// AliasTable, read by slot. The scalar twin is the definition; AliasTable::Sample calls it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace shs::simd {

// The entry of one uniform word in a table of `count` slots: its high 32 bits choose slot
// j = floor(hi * count / 2^32), which keeps entry j when the low 32 bits are below
// thresholds[j] and else takes aliases[j]. Branch-free: the comparison is a coin flip the
// predictor cannot learn.
inline uint32_t AliasPickScalar(const uint32_t* thresholds, const uint32_t* aliases, uint64_t count,
                                uint64_t word) {
  const auto slot = static_cast<uint32_t>(((word >> 32) * count) >> 32);
  const uint32_t keep = 0u - static_cast<uint32_t>((word & 0xFFFFFFFFull) < thresholds[slot]);
  return (slot & keep) | (aliases[slot] & ~keep);
}

// entries[k] = AliasPickScalar(thresholds, aliases, count, words[k]) for k < n.
//   Lanes: uint64_t for the slot, uint32_t for the gathers and the choice.
//   Error: none (integer arithmetic, bit-identical to AliasPickScalar).
//   Range: 1 <= count < 2^31 (the gathers' signed 32-bit indices), any words, any n.
void AliasPickBatch(const uint32_t* thresholds, const uint32_t* aliases, uint64_t count, size_t n,
                    const uint64_t* words, uint32_t* entries);

// values[k] /= divisor for k < n: a table's shares from its weights (a division per entry is
// most of a small table's build when done one at a time).
//   Lanes: double.
//   Error: none: IEEE division, correctly rounded, bit-identical to values[k] / divisor.
//   Range: any values and divisor, any n.
void DivideBy(size_t n, double* values, double divisor);

}  // namespace shs::simd
