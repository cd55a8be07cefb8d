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

// An alias table's shares in fixed point, a slot being 2^32, and its entries split by whether
// they fill a slot: shares[j] = trunc(weights[j] * scale) (scale = n 2^32 / sum of weights);
// j < n in smalls if shares[j] < 2^32, else in larges, each list in increasing j. Returns the
// number of smalls (the larges are the rest). Done one entry at a time, the conversion and the
// data-dependent split were half of a table's build.
//   Lanes: double / int64_t / uint64_t, the indices narrowed to uint32_t.
//   Error: none: bit-identical to AliasSharesScalar (one multiply, truncation).
//   Range: finite weights >= 0 with weights[j] * scale < 2^63; n < 2^32; smalls and larges
//          hold n entries each (whole vectors are stored, but none past n).
size_t AliasShares(size_t n, const double* weights, double scale, int64_t* shares, uint32_t* smalls,
                   uint32_t* larges);

// The twin; from entry `first` on, with `small` of the entries before it small (the SIMD
// routine's tail).
inline size_t AliasSharesScalar(size_t n, const double* weights, double scale, int64_t* shares,
                                uint32_t* smalls, uint32_t* larges, size_t first = 0,
                                size_t small = 0) {
  size_t large = first - small;
  for (size_t j = first; j < n; ++j) {
    shares[j] = static_cast<int64_t>(weights[j] * scale);
    if (shares[j] < (int64_t{1} << 32)) {
      smalls[small++] = static_cast<uint32_t>(j);
    } else {
      larges[large++] = static_cast<uint32_t>(j);
    }
  }
  return small;
}

}  // namespace shs::simd
