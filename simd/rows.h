// Dense row combinations, out = W^T A for a small row-major A: the kernel-mixture proposal's
// grid transforms, synthesis (amplitudes times cos / sin tables, one ring of azimuths) and
// analysis (a ring's weights times the tables again), and the ring synthesis of the tent and the
// grid peers, which combines the same table with many weight vectors at once.
#pragma once

#include <cstddef>

#include "simd/targets.h"

namespace shs::simd {

// out[c] = sum_r w[r] table[r * cols + c] for c < cols, the rows added in order r = 0, 1, ...
// by multiply-adds, vectors of columns at a time (the tail masked).
//   Lanes: double.
//   Error: bit-identical to RowCombinationScalar with DispatchedRounding() (targets.h);
//          against the exact sum, 3e-16 of sum_r |w[r] table[r * cols + c]| for rows <= 200.
//   Range: any finite values, any rows and cols; out does not alias w or table.
void RowCombination(size_t rows, size_t cols, const double* w, const double* table, double* out);
// The scalar twin: the same order of operations, rounded as `rounding` says.
void RowCombinationScalar(size_t rows, size_t cols, const double* w, const double* table,
                          double* out, Rounding rounding = Rounding::kSeparate);

// k row combinations of one table: out[q * cols + c] = sum_r w[r * w_stride + q]
// table[r * cols + c] for q < k, each column's sum as RowCombination's. Up to four weight
// vectors share each load of the table, so the multiply-adds run four chains at once instead of
// one (per vector of columns: one chain is bound by the adds' latency).
//   Lanes: double.
//   Error: bit-identical to RowCombinationsScalar with DispatchedRounding(), and to k calls of
//          RowCombination.
//   Range: as RowCombination; w_stride >= k.
void RowCombinations(size_t k, size_t rows, size_t cols, const double* w, size_t w_stride,
                     const double* table, double* out);
void RowCombinationsScalar(size_t k, size_t rows, size_t cols, const double* w, size_t w_stride,
                           const double* table, double* out,
                           Rounding rounding = Rounding::kSeparate);

}  // namespace shs::simd
