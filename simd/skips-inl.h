// Per-target code for skips.h; included once per Highway target by skips.cpp. A vector of
// bytes at a time: one comparison finds an escape, SumsOf8 adds the bytes in 64-bit lanes.

#if defined(SHS_SIMD_SKIPS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_SKIPS_INL_H_
#undef SHS_SIMD_SKIPS_INL_H_
#else
#define SHS_SIMD_SKIPS_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

HWY_INLINE size_t SkipRunImpl(const uint8_t* HWY_RESTRICT p, size_t n, uint64_t* sum) {
  const hn::ScalableTag<uint8_t> d8;
  const size_t lanes = hn::Lanes(d8);
  const auto escape = hn::Set(d8, 255);
  auto acc = hn::SumsOf8(hn::Zero(d8));  // 64-bit lanes, as many as SumsOf8 gives
  const hn::DFromV<decltype(acc)> d64;
  size_t r = 0;
  for (; r + lanes <= n; r += lanes) {
    const auto v = hn::LoadU(d8, p + r);
    const intptr_t first = hn::FindFirstTrue(d8, hn::Eq(v, escape));
    if (first >= 0) {
      // Only the bytes before the escape count.
      const auto before = hn::IfThenElseZero(hn::FirstN(d8, static_cast<size_t>(first)), v);
      acc = hn::Add(acc, hn::SumsOf8(before));
      *sum = hn::GetLane(hn::SumOfLanes(d64, acc));
      return r + static_cast<size_t>(first);
    }
    acc = hn::Add(acc, hn::SumsOf8(v));
  }
  uint64_t total = hn::GetLane(hn::SumOfLanes(d64, acc));
  for (; r < n && p[r] != 255; ++r) total += p[r];
  *sum = total;
  return r;
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_SKIPS_INL_H_
