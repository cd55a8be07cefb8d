// A dense row combination, the kernel-mixture proposal's per-vector transforms (issue 8):
// the grid's synthesis (amplitudes times cos / sin tables, one ring of azimuths) and analysis
// (a ring's weights times the tables again) are both out = w^T A for a small row-major A.
#pragma once

#include <cstddef>

#include "shs/export.h"
#include "simd/basis.h"

namespace shs::simd {

// out[c] = sum_r w[r] table[r * cols + c] for c < cols, the rows added in order r = 0, 1, ...
// by multiply-adds, vectors of columns at a time (the tail masked).
void RowCombination(size_t rows, size_t cols, const double* w, const double* table, double* out);
// The scalar twin: the same order of operations, rounded as `rounding` says.
void RowCombinationScalar(size_t rows, size_t cols, const double* w, const double* table,
                          double* out, Rounding rounding = Rounding::kSeparate);

}  // namespace shs::simd
