// Per-target code for hash.h; included once per Highway target by hash.cpp, and by
// directions-inl.h, whose hashed candidates use the same lanes.

#if defined(SHS_SIMD_HASH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_HASH_INL_H_
#undef SHS_SIMD_HASH_INL_H_
#else
#define SHS_SIMD_HASH_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// SplitMix64's finalizer, lane by lane.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V Mix64Lanes(D d, V z) {
  z = hn::Mul(hn::Xor(z, hn::ShiftRight<30>(z)), hn::Set(d, 0xBF58476D1CE4E5B9ull));
  z = hn::Mul(hn::Xor(z, hn::ShiftRight<27>(z)), hn::Set(d, 0x94D049BB133111EBull));
  return hn::Xor(z, hn::ShiftRight<31>(z));
}

HWY_INLINE void Mix64BatchImpl(size_t n, const uint64_t* in, uint64_t* out) {
  const hn::ScalableTag<uint64_t> d;
  const size_t lanes = hn::Lanes(d);
  const auto mix = [&](hn::Vec<decltype(d)> z) { return Mix64Lanes(d, z); };
  size_t k = 0;
  for (; k + lanes <= n; k += lanes) hn::StoreU(mix(hn::LoadU(d, in + k)), d, out + k);
  if (k < n) {
    const auto mask = hn::FirstN(d, n - k);
    HWY_ALIGN uint64_t buffer[HWY_MAX_BYTES / sizeof(uint64_t)] = {};
    for (size_t j = 0; j < n - k; ++j) buffer[j] = in[k + j];
    hn::BlendedStore(mix(hn::Load(d, buffer)), mask, d, out + k);
  }
}

HWY_INLINE void Mix64SequenceImpl(size_t n, uint64_t base, uint64_t step, uint64_t* out) {
  const hn::ScalableTag<uint64_t> d;
  const size_t lanes = hn::Lanes(d);
  HWY_ALIGN uint64_t first[HWY_MAX_BYTES / sizeof(uint64_t)];
  for (size_t j = 0; j < lanes; ++j) first[j] = base + j * step;
  auto z = hn::Load(d, first);
  const auto stride = hn::Set(d, lanes * step);
  size_t k = 0;
  for (; k + lanes <= n; k += lanes, z = hn::Add(z, stride)) {
    hn::StoreU(Mix64Lanes(d, z), d, out + k);
  }
  if (k < n) hn::BlendedStore(Mix64Lanes(d, z), hn::FirstN(d, n - k), d, out + k);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_HASH_INL_H_
