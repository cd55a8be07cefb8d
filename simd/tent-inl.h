// Per-target code for tent.h; included once per Highway target by tent.cpp.

#if defined(SHS_SIMD_TENT_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_TENT_INL_H_
#undef SHS_SIMD_TENT_INL_H_
#else
#define SHS_SIMD_TENT_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"
#include "simd/directions-inl.h"
#include "simd/tent.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// A triangle variate on [-1, 1] from a uniform: sqrt(2w) - 1 below 1/2, 1 - sqrt(2 - 2w)
// above; one square root either way.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V TriangleLanes(D d, V w) {
  const V one = hn::Set(d, 1), two = hn::Set(d, 2);
  const auto low = hn::Lt(w, hn::Set(d, 0.5));
  const V root = hn::Sqrt(hn::IfThenElse(low, hn::Mul(two, w), hn::NegMulAdd(two, w, two)));
  return hn::IfThenElse(low, hn::Sub(root, one), hn::Sub(one, root));
}

// One coordinate of a draw: from the node's index along it and its triangle offset t, the cell
// (index) and the fraction s within it. `last` is the last cell: a draw at offset 0 of the
// last node (the far pole or rim) lies at the end of the cell before.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void TentAxis(D d, V index, V t, V last, V& cell, V& s) {
  const V one = hn::Set(d, 1);
  const auto below = hn::Lt(t, hn::Zero(d));
  cell = hn::IfThenElse(below, hn::Sub(index, one), index);
  s = hn::IfThenElse(below, hn::Add(t, one), t);
  const auto past = hn::Gt(cell, last);
  cell = hn::IfThenElse(past, last, cell);
  s = hn::IfThenElse(past, one, s);
}

template <typename T>
HWY_INLINE void TentSamplesImpl(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                                const uint32_t* HWY_RESTRICT picked, const uint64_t* HWY_RESTRICT a,
                                const uint64_t* HWY_RESTRICT b, T* HWY_RESTRICT x,
                                T* HWY_RESTRICT y, T* HWY_RESTRICT z, T* HWY_RESTRICT g) {
  using V = hn::Vec<hn::ScalableTag<double>>;
  const hn::ScalableTag<double> d;
  const hn::Rebind<T, decltype(d)> dt;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::Rebind<int32_t, decltype(d)> d32;
  const V zero = hn::Zero(d), one = hn::Set(d, 1), rings = hn::Set(d, grid.rings),
          azimuths = hn::Set(d, grid.azimuths), inv_rings = hn::Set(d, 1.0 / grid.rings),
          inv_azimuths = hn::Set(d, 1.0 / grid.azimuths);
  ForEachCandidateUniforms(hashed, n, a, b, [&](V wu, V wv, size_t k, size_t count) {
    HWY_ALIGN int32_t nodes[HWY_MAX_BYTES / sizeof(double)] = {};
    for (size_t j = 0; j < count; ++j) nodes[j] = static_cast<int32_t>(picked[k + j]);
    const V node = hn::ConvertTo(d, hn::PromoteTo(di, hn::Load(d32, nodes)));
    // Ring and azimuth: the quotient of exact small integers, kept off the boundary by 1/2.
    const V ring = hn::Floor(hn::Mul(hn::Add(node, hn::Set(d, 0.5)), inv_azimuths));
    const V azimuth = hn::NegMulAdd(ring, azimuths, node);
    V tu = TriangleLanes(d, wu);
    tu = hn::IfThenElse(hn::Eq(ring, zero), hn::Abs(tu), tu);
    tu = hn::IfThenElse(hn::Eq(ring, rings), hn::Neg(hn::Abs(tu)), tu);
    const V tv = TriangleLanes(d, wv);
    const V u = hn::Min(hn::Max(hn::Mul(hn::Add(ring, tu), inv_rings), zero), one);
    V v = hn::Mul(hn::Add(azimuth, tv), inv_azimuths);
    v = hn::IfThenElse(hn::Lt(v, zero), hn::Add(v, one), v);
    v = hn::IfThenElse(hn::Ge(v, one), hn::Sub(v, one), v);
    V vx, vy, vz;
    DirectionAt(d, hemisphere, u, v, vx, vy, vz);
    const auto mask = hn::FirstN(dt, count);
    hn::BlendedStore(AsT<T>(d, vx), mask, dt, x + k);
    hn::BlendedStore(AsT<T>(d, vy), mask, dt, y + k);
    hn::BlendedStore(AsT<T>(d, vz), mask, dt, z + k);
    if (g == nullptr) return;
    V ci, s, cj, t;
    TentAxis(d, ring, tu, hn::Sub(rings, one), ci, s);
    TentAxis(d, azimuth, tv, azimuths, cj, t);  // azimuths wrap: no last cell
    cj = hn::IfThenElse(hn::Lt(cj, zero), hn::Add(cj, azimuths), cj);
    V cj1 = hn::Add(cj, one);
    cj1 = hn::IfThenElse(hn::Eq(cj1, azimuths), zero, cj1);
    const V row = hn::Mul(ci, azimuths);
    const auto index = [&](V r, V c) { return hn::ConvertTo(di, hn::Add(r, c)); };
    const V v00 = hn::GatherIndex(d, grid.values, index(row, cj));
    const V v01 = hn::GatherIndex(d, grid.values, index(row, cj1));
    const V v10 = hn::GatherIndex(d, grid.values, index(hn::Add(row, azimuths), cj));
    const V v11 = hn::GatherIndex(d, grid.values, index(hn::Add(row, azimuths), cj1));
    const V lower = hn::MulAdd(t, hn::Sub(v01, v00), v00);
    const V upper = hn::MulAdd(t, hn::Sub(v11, v10), v10);
    hn::BlendedStore(AsT<T>(d, hn::MulAdd(s, hn::Sub(upper, lower), lower)), mask, dt, g + k);
  });
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_TENT_INL_H_
