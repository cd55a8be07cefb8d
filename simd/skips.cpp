// Dynamic dispatch for the skip-byte scan (skips-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/skips.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/skips-inl.h"
#include "simd/skips.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE size_t SkipRunU8(const uint8_t* p, size_t n, uint64_t* sum) {
  return SkipRunImpl(p, n, sum);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(SkipRunU8);

size_t SkipRun(const uint8_t* p, size_t n, uint64_t* sum) {
  return HWY_DYNAMIC_DISPATCH(SkipRunU8)(p, n, sum);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
