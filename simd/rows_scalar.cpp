// The scalar twin of rows-inl.h: each column summed over the rows in order.
#include <cmath>

#include "simd/rows.h"

namespace shs::simd {

void RowCombinationScalar(size_t rows, size_t cols, const double* w, const double* table,
                          double* out, Rounding rounding) {
  for (size_t c = 0; c < cols; ++c) {
    double acc = 0;
    for (size_t r = 0; r < rows; ++r) {
      const double term = table[r * cols + c];
      acc = rounding == Rounding::kFused ? std::fma(w[r], term, acc) : w[r] * term + acc;
    }
    out[c] = acc;
  }
}

}  // namespace shs::simd
