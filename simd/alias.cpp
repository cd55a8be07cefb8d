// Dynamic dispatch for the alias picks and shares (alias-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/alias.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/alias-inl.h"
#include "simd/alias.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE void AliasPickBatchU32(const uint32_t* thresholds, const uint32_t* aliases,
                                    uint64_t count, size_t n, const uint64_t* words,
                                    uint32_t* entries) {
  AliasPickBatchImpl(thresholds, aliases, count, n, words, entries);
}

HWY_NOINLINE size_t AliasSharesF64(size_t n, const double* weights, double scale, int64_t* shares,
                                   uint32_t* smalls, uint32_t* larges) {
  return AliasSharesImpl(n, weights, scale, shares, smalls, larges);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(AliasPickBatchU32);
HWY_EXPORT(AliasSharesF64);

void AliasPickBatch(const uint32_t* thresholds, const uint32_t* aliases, uint64_t count, size_t n,
                    const uint64_t* words, uint32_t* entries) {
  HWY_DYNAMIC_DISPATCH(AliasPickBatchU32)(thresholds, aliases, count, n, words, entries);
}

size_t AliasShares(size_t n, const double* weights, double scale, int64_t* shares, uint32_t* smalls,
                   uint32_t* larges) {
  return HWY_DYNAMIC_DISPATCH(AliasSharesF64)(n, weights, scale, shares, smalls, larges);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
