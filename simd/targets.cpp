// Dynamic dispatch for the target queries of targets.h: each is one line per target, so
// there is no -inl.h.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/targets.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/targets.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE int64_t CurrentTarget() { return HWY_TARGET; }
HWY_NOINLINE bool CurrentTargetHasFma() { return HWY_NATIVE_FMA != 0; }

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(CurrentTarget);
HWY_EXPORT(CurrentTargetHasFma);

std::vector<int64_t> SupportedTargets() { return hwy::SupportedAndGeneratedTargets(); }

const char* DispatchedTargetName() {
  return hwy::TargetName(HWY_DYNAMIC_DISPATCH(CurrentTarget)());
}

Rounding DispatchedRounding() {
  return HWY_DYNAMIC_DISPATCH(CurrentTargetHasFma)() ? Rounding::kFused : Rounding::kSeparate;
}

}  // namespace shs::simd
#endif  // HWY_ONCE
