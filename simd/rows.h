// A dense row combination, out = w^T A for a small row-major A: the kernel-mixture proposal's
// grid transforms, synthesis (amplitudes times cos / sin tables, one ring of azimuths) and
// analysis (a ring's weights times the tables again).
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

}  // namespace shs::simd
