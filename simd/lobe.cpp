// Dynamic dispatch for the lobe evaluation (lobe-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/lobe.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/lobe-inl.h"
#include "simd/lobe.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE void EvalLobeF64(bool hemisphere, int l, int m, size_t n, const double* u,
                              const double* v, double* y) {
  EvalLobeImpl(hemisphere, l, m, n, u, v, y);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(EvalLobeF64);

void EvalLobe(bool hemisphere, int l, int m, size_t n, const double* u, const double* v,
              double* y) {
  HWY_DYNAMIC_DISPATCH(EvalLobeF64)(hemisphere, l, m, n, u, v, y);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
