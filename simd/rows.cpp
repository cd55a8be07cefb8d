// Dynamic dispatch for the row combinations (rows-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/rows.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/rows-inl.h"
#include "simd/rows.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE void RowCombinationF64(size_t rows, size_t cols, const double* w, const double* table,
                                    double* out) {
  RowCombinationImpl(rows, cols, w, 1, table, out);
}

HWY_NOINLINE void RowCombinationsF64(size_t k, size_t rows, size_t cols, const double* w,
                                     size_t w_stride, const double* table, double* out) {
  RowCombinationsImpl(k, rows, cols, w, w_stride, table, out);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(RowCombinationF64);
HWY_EXPORT(RowCombinationsF64);

void RowCombination(size_t rows, size_t cols, const double* w, const double* table, double* out) {
  HWY_DYNAMIC_DISPATCH(RowCombinationF64)(rows, cols, w, table, out);
}

void RowCombinations(size_t k, size_t rows, size_t cols, const double* w, size_t w_stride,
                     const double* table, double* out) {
  HWY_DYNAMIC_DISPATCH(RowCombinationsF64)(k, rows, cols, w, w_stride, table, out);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
