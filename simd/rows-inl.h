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

HWY_INLINE void RowCombinationImpl(size_t rows, size_t cols, const double* HWY_RESTRICT w,
                                   const double* HWY_RESTRICT table, double* HWY_RESTRICT out) {
  const hn::ScalableTag<double> d;
  const size_t lanes = hn::Lanes(d);
  size_t c = 0;
  // Four vectors of columns per pass over the rows: four independent add chains.
  for (; c + 4 * lanes <= cols; c += 4 * lanes) {
    auto a0 = hn::Zero(d), a1 = hn::Zero(d), a2 = hn::Zero(d), a3 = hn::Zero(d);
    for (size_t r = 0; r < rows; ++r) {
      const auto x = hn::Set(d, w[r]);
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
      acc = hn::MulAdd(hn::Set(d, w[r]), hn::LoadU(d, table + r * cols + c), acc);
    }
    hn::StoreU(acc, d, out + c);
  }
  // The last columns one at a time, rounded as the vectors are: no load past the table.
  for (; c < cols; ++c) {
    double acc = 0;
    for (size_t r = 0; r < rows; ++r) {
      acc = HWY_NATIVE_FMA ? std::fma(w[r], table[r * cols + c], acc)
                           : w[r] * table[r * cols + c] + acc;
    }
    out[c] = acc;
  }
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_ROWS_INL_H_
