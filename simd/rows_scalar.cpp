// The scalar twin of rows-inl.h: each column summed over the rows in order.
#include <cmath>

#include "simd/rows.h"

namespace shs::simd {

void RowCombinationsScalar(size_t k, size_t rows, size_t cols, const double* w, size_t w_stride,
                           const double* table, double* out, Rounding rounding) {
  for (size_t q = 0; q < k; ++q) {
    for (size_t c = 0; c < cols; ++c) {
      double acc = 0;
      for (size_t r = 0; r < rows; ++r) {
        const double weight = w[r * w_stride + q], term = table[r * cols + c];
        acc = rounding == Rounding::kFused ? std::fma(weight, term, acc) : weight * term + acc;
      }
      out[q * cols + c] = acc;
    }
  }
}

void RowCombinationScalar(size_t rows, size_t cols, const double* w, const double* table,
                          double* out, Rounding rounding) {
  RowCombinationsScalar(1, rows, cols, w, 1, table, out, rounding);
}

}  // namespace shs::simd
