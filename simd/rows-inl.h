// Per-target code for rows.h; included once per Highway target by rows.cpp. Each column's sum
// runs over the rows in order, in one accumulator, as in the scalar twin.

#if defined(SHS_SIMD_ROWS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_ROWS_INL_H_
#undef SHS_SIMD_ROWS_INL_H_
#else
#define SHS_SIMD_ROWS_INL_H_
#endif

#include <cmath>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One column's sum, as the vectors round it: the tails past the last whole vector.
HWY_INLINE double ColumnSum(size_t rows, size_t cols, size_t c, const double* HWY_RESTRICT w,
                            size_t w_stride, const double* HWY_RESTRICT table) {
  double acc = 0;
  for (size_t r = 0; r < rows; ++r) {
    const double weight = w[r * w_stride], term = table[r * cols + c];
    acc = HWY_NATIVE_FMA ? std::fma(weight, term, acc) : weight * term + acc;
  }
  return acc;
}

HWY_INLINE void RowCombinationImpl(size_t rows, size_t cols, const double* HWY_RESTRICT w,
                                   size_t w_stride, const double* HWY_RESTRICT table,
                                   double* HWY_RESTRICT out) {
  const hn::ScalableTag<double> d;
  const size_t lanes = hn::Lanes(d);
  size_t c = 0;
  // Four vectors of columns per pass over the rows: four independent add chains.
  for (; c + 4 * lanes <= cols; c += 4 * lanes) {
    auto a0 = hn::Zero(d), a1 = hn::Zero(d), a2 = hn::Zero(d), a3 = hn::Zero(d);
    for (size_t r = 0; r < rows; ++r) {
      const auto x = hn::Set(d, w[r * w_stride]);
      const double* row = table + r * cols + c;
      a0 = hn::MulAdd(x, hn::LoadU(d, row), a0);
      a1 = hn::MulAdd(x, hn::LoadU(d, row + lanes), a1);
      a2 = hn::MulAdd(x, hn::LoadU(d, row + 2 * lanes), a2);
      a3 = hn::MulAdd(x, hn::LoadU(d, row + 3 * lanes), a3);
    }
    hn::StoreU(a0, d, out + c);
    hn::StoreU(a1, d, out + c + lanes);
    hn::StoreU(a2, d, out + c + 2 * lanes);
    hn::StoreU(a3, d, out + c + 3 * lanes);
  }
  for (; c + lanes <= cols; c += lanes) {
    auto acc = hn::Zero(d);
    for (size_t r = 0; r < rows; ++r) {
      acc = hn::MulAdd(hn::Set(d, w[r * w_stride]), hn::LoadU(d, table + r * cols + c), acc);
    }
    hn::StoreU(acc, d, out + c);
  }
  // The last columns one at a time: no load past the table.
  for (; c < cols; ++c) out[c] = ColumnSum(rows, cols, c, w, w_stride, table);
}

// K = 2 .. 4 weight vectors at once: each load of the table feeds K chains.
template <size_t K>
HWY_INLINE void RowCombinationBlock(size_t rows, size_t cols, const double* HWY_RESTRICT w,
                                    size_t w_stride, const double* HWY_RESTRICT table,
                                    double* HWY_RESTRICT out) {
  static_assert(K >= 2 && K <= 4);
  const hn::ScalableTag<double> d;
  const size_t lanes = hn::Lanes(d);
  size_t c = 0;
  for (; c + lanes <= cols; c += lanes) {
    auto a0 = hn::Zero(d), a1 = hn::Zero(d);
    [[maybe_unused]] auto a2 = hn::Zero(d), a3 = hn::Zero(d);
    for (size_t r = 0; r < rows; ++r) {
      const auto t = hn::LoadU(d, table + r * cols + c);
      const double* wr = w + r * w_stride;
      a0 = hn::MulAdd(hn::Set(d, wr[0]), t, a0);
      a1 = hn::MulAdd(hn::Set(d, wr[1]), t, a1);
      if constexpr (K > 2) a2 = hn::MulAdd(hn::Set(d, wr[2]), t, a2);
      if constexpr (K > 3) a3 = hn::MulAdd(hn::Set(d, wr[3]), t, a3);
    }
    hn::StoreU(a0, d, out + c);
    hn::StoreU(a1, d, out + cols + c);
    if constexpr (K > 2) hn::StoreU(a2, d, out + 2 * cols + c);
    if constexpr (K > 3) hn::StoreU(a3, d, out + 3 * cols + c);
  }
  for (; c < cols; ++c) {
    for (size_t q = 0; q < K; ++q)
      out[q * cols + c] = ColumnSum(rows, cols, c, w + q, w_stride, table);
  }
}

HWY_INLINE void RowCombinationsImpl(size_t k, size_t rows, size_t cols,
                                    const double* HWY_RESTRICT w, size_t w_stride,
                                    const double* HWY_RESTRICT table, double* HWY_RESTRICT out) {
  size_t q = 0;
  for (; q + 4 <= k; q += 4)
    RowCombinationBlock<4>(rows, cols, w + q, w_stride, table, out + q * cols);
  switch (k - q) {
    case 3:
      RowCombinationBlock<3>(rows, cols, w + q, w_stride, table, out + q * cols);
      break;
    case 2:
      RowCombinationBlock<2>(rows, cols, w + q, w_stride, table, out + q * cols);
      break;
    case 1:
      RowCombinationImpl(rows, cols, w + q, w_stride, table, out + q * cols);
      break;
    default:
      break;
  }
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_ROWS_INL_H_
