// Per-target alias picks; included once per Highway target by alias.cpp.
//
// Two vectors of words at a time: their slots (high half times count, in 64-bit lanes) and
// low halves narrow into one vector of 32-bit lanes, which gathers thresholds and aliases.

#if defined(SHS_SIMD_ALIAS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_ALIAS_INL_H_
#undef SHS_SIMD_ALIAS_INL_H_
#else
#define SHS_SIMD_ALIAS_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"
#include "simd/alias.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

HWY_INLINE void AliasPickBatchImpl(const uint32_t* HWY_RESTRICT thresholds,
                                   const uint32_t* HWY_RESTRICT aliases, uint64_t count, size_t n,
                                   const uint64_t* HWY_RESTRICT words,
                                   uint32_t* HWY_RESTRICT entries) {
  size_t k = 0;
#if HWY_TARGET != HWY_SCALAR
  const hn::ScalableTag<uint64_t> d64;
  const hn::Repartition<uint32_t, decltype(d64)> d32;
  const hn::RebindToSigned<decltype(d32)> di32;
  const size_t lanes = hn::Lanes(d64);
  const auto vcount = hn::Set(d32, static_cast<uint32_t>(count));
  // slot = (hi * count) >> 32: the high half moved to the even 32-bit lane, times count.
  const auto slots = [&](hn::Vec<decltype(d64)> w) {
    return hn::ShiftRight<32>(hn::MulEven(hn::BitCast(d32, hn::ShiftRight<32>(w)), vcount));
  };
  for (; k + 2 * lanes <= n; k += 2 * lanes) {
    const auto wa = hn::LoadU(d64, words + k), wb = hn::LoadU(d64, words + k + lanes);
    const auto slot = hn::ConcatEven(d32, hn::BitCast(d32, slots(wb)), hn::BitCast(d32, slots(wa)));
    const auto low = hn::ConcatEven(d32, hn::BitCast(d32, wb), hn::BitCast(d32, wa));
    const auto index = hn::BitCast(di32, slot);
    const auto keep = hn::Lt(low, hn::GatherIndex(d32, thresholds, index));
    hn::StoreU(hn::IfThenElse(keep, slot, hn::GatherIndex(d32, aliases, index)), d32, entries + k);
  }
#endif
  for (; k < n; ++k) entries[k] = AliasPickScalar(thresholds, aliases, count, words[k]);
}

HWY_INLINE size_t AliasSharesImpl(size_t n, const double* HWY_RESTRICT weights, double scale,
                                  int64_t* HWY_RESTRICT shares, uint32_t* HWY_RESTRICT smalls,
                                  uint32_t* HWY_RESTRICT larges) {
  size_t j = 0, small = 0;
#if HWY_TARGET != HWY_SCALAR
  size_t large = 0;
  const hn::ScalableTag<double> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::Rebind<uint32_t, decltype(d)> d32;
  const size_t lanes = hn::Lanes(d);
  const auto vscale = hn::Set(d, scale);
  const auto lane = hn::Iota(d32, 0);  // hoisted: built in memory, it stalls every pass
  // The split in 32-bit lanes (a share is small where its high half is 0), whose Compress is
  // native (64-bit Compress copies a table per call on some targets), and into a register:
  // compressing stores to memory are microcoded on AMD's Zen 4, 3x slower than this.
  for (; j + lanes <= n; j += lanes) {
    const auto share = hn::ConvertTo(di, hn::Mul(hn::LoadU(d, weights + j), vscale));
    hn::StoreU(share, di, shares + j);
    const auto high = hn::TruncateTo(d32, hn::ShiftRight<32>(hn::BitCast(du, share)));
    const auto is_small = hn::Eq(high, hn::Zero(d32));
    const auto index = hn::Add(lane, hn::Set(d32, static_cast<uint32_t>(j)));
    hn::StoreU(hn::Compress(index, is_small), d32, smalls + small);
    hn::StoreU(hn::Compress(index, hn::Not(is_small)), d32, larges + large);
    const size_t count = hn::CountTrue(d32, is_small);
    small += count;
    large += lanes - count;
  }
#endif
  return AliasSharesScalar(n, weights, scale, shares, smalls, larges, j, small);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_ALIAS_INL_H_
