// Dynamic dispatch for the batch hash (hash-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/hash.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/hash-inl.h"
#include "simd/hash.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE void Mix64BatchU64(size_t n, const uint64_t* in, uint64_t* out) {
  Mix64BatchImpl(n, in, out);
}

HWY_NOINLINE void Mix64SequenceU64(size_t n, uint64_t base, uint64_t step, uint64_t* out) {
  Mix64SequenceImpl(n, base, step, out);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(Mix64BatchU64);
HWY_EXPORT(Mix64SequenceU64);

void Mix64Batch(size_t n, const uint64_t* in, uint64_t* out) {
  HWY_DYNAMIC_DISPATCH(Mix64BatchU64)(n, in, out);
}

void Mix64Sequence(size_t n, uint64_t base, uint64_t step, uint64_t* out) {
  HWY_DYNAMIC_DISPATCH(Mix64SequenceU64)(n, base, step, out);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
