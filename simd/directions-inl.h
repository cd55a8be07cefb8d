// Per-target code for directions.h; included once per Highway target by directions.cpp.

#if defined(SHS_SIMD_DIRECTIONS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_DIRECTIONS_INL_H_
#undef SHS_SIMD_DIRECTIONS_INL_H_
#else
#define SHS_SIMD_DIRECTIONS_INL_H_
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"
#include "shs/rng.h"
#include "simd/hash-inl.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// z = 1 - 2u or 1 - u; the radius sqrt(1 - z^2) as 2 sqrt(u (1 - u)) or sqrt(u (2 - u)),
// accurate at the pole where 1 - z^2 would cancel.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void DirectionAt(D d, bool hemisphere, V u, V v, V& x, V& y, V& z) {
  using T = hn::TFromD<D>;
  const V one = hn::Set(d, 1);
  V r;
  if (hemisphere) {
    z = hn::Sub(one, u);
    r = hn::Sqrt(hn::Mul(u, hn::Sub(hn::Set(d, 2), u)));
  } else {
    z = hn::NegMulAdd(hn::Set(d, 2), u, one);
    r = hn::Mul(hn::Set(d, 2), hn::Sqrt(hn::Mul(u, hn::Sub(one, u))));
  }
  const V phi = hn::Mul(hn::Set(d, static_cast<T>(2 * std::numbers::pi)), v);
  x = hn::Mul(r, hn::Cos(d, phi));
  y = hn::Mul(r, hn::Sin(d, phi));
}

// The uniforms (u, v) of candidates' words a vector at a time, handed to
// visit(vu, vv, k, count) in double lanes: UnitDouble of Mix64(a) and Mix64(a + golden gamma)
// (hashed), else of a and b.
template <class Visit>
HWY_INLINE void ForEachCandidateUniforms(bool hashed, size_t n, const uint64_t* HWY_RESTRICT a,
                                         const uint64_t* HWY_RESTRICT b, Visit&& visit) {
  const hn::ScalableTag<double> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::RebindToSigned<decltype(d)> di;
  using VU = hn::Vec<decltype(du)>;
  const size_t lanes = hn::Lanes(d);
  const auto unit = [&](VU w) {  // UnitDouble: the top 53 bits
    return hn::Mul(hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<11>(w))), hn::Set(d, 0x1p-53));
  };
  const auto one_vector = [&](VU wa, VU wb, size_t k, size_t count) {
    if (hashed) {
      wb = Mix64Lanes(du, hn::Add(wa, hn::Set(du, kGoldenGamma)));
      wa = Mix64Lanes(du, wa);
    }
    visit(unit(wa), unit(wb), k, count);
  };
  size_t k = 0;
  for (; k + lanes <= n; k += lanes) {
    one_vector(hn::LoadU(du, a + k), hashed ? hn::Zero(du) : hn::LoadU(du, b + k), k, lanes);
  }
  if (k < n) {
    HWY_ALIGN uint64_t ba[HWY_MAX_BYTES / sizeof(uint64_t)] = {};
    HWY_ALIGN uint64_t bb[HWY_MAX_BYTES / sizeof(uint64_t)] = {};
    for (size_t j = 0; j < n - k; ++j) {
      ba[j] = a[k + j];
      bb[j] = hashed ? 0 : b[k + j];
    }
    one_vector(hn::Load(du, ba), hn::Load(du, bb), k, n - k);
  }
}

// Directions of candidates a vector at a time, handed to store(vx, vy, vz, k, count) in
// double lanes.
template <class Store>
HWY_INLINE void ForEachCandidateDirection(bool hemisphere, bool hashed, size_t n,
                                          const uint64_t* HWY_RESTRICT a,
                                          const uint64_t* HWY_RESTRICT b, Store&& store) {
  const hn::ScalableTag<double> d;
  ForEachCandidateUniforms(hashed, n, a, b, [&](auto vu, auto vv, size_t k, size_t count) {
    hn::Vec<decltype(d)> vx, vy, vz;
    DirectionAt(d, hemisphere, vu, vv, vx, vy, vz);
    store(vx, vy, vz, k, count);
  });
}

// A double vector as T (float: demoted to a half-width vector) and its tag.
template <typename T, class D, class V = hn::Vec<D>>
HWY_INLINE auto AsT(D d, V v) {
  if constexpr (sizeof(T) == sizeof(double)) {
    (void)d;
    return v;
  } else {
    return hn::DemoteTo(hn::Rebind<float, D>(), v);
  }
}

template <typename T>
HWY_INLINE void CandidateDirectionsImpl(bool hemisphere, bool hashed, size_t n,
                                        const uint64_t* HWY_RESTRICT a,
                                        const uint64_t* HWY_RESTRICT b, T* HWY_RESTRICT x,
                                        T* HWY_RESTRICT y, T* HWY_RESTRICT z) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<T, decltype(d)> dt;
  ForEachCandidateDirection(hemisphere, hashed, n, a, b,
                            [&](auto vx, auto vy, auto vz, size_t k, size_t count) {
                              const auto mask = hn::FirstN(dt, count);
                              hn::BlendedStore(AsT<T>(d, vx), mask, dt, x + k);
                              hn::BlendedStore(AsT<T>(d, vy), mask, dt, y + k);
                              hn::BlendedStore(AsT<T>(d, vz), mask, dt, z + k);
                            });
}

// Directions at given uniforms (u, v), a vector at a time in double lanes; the tail padded.
template <typename T>
HWY_INLINE void MapDirectionsImpl(bool hemisphere, size_t n, const double* HWY_RESTRICT u,
                                  const double* HWY_RESTRICT v, T* HWY_RESTRICT x,
                                  T* HWY_RESTRICT y, T* HWY_RESTRICT z) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<T, decltype(d)> dt;
  const size_t lanes = hn::Lanes(d);
  for (size_t k = 0; k < n; k += lanes) {
    const size_t count = std::min(lanes, n - k);
    HWY_ALIGN double bu[HWY_MAX_BYTES / sizeof(double)] = {},
                                        bv[HWY_MAX_BYTES / sizeof(double)] = {};
    for (size_t j = 0; j < count; ++j) bu[j] = u[k + j], bv[j] = v[k + j];
    hn::Vec<decltype(d)> vx, vy, vz;
    DirectionAt(d, hemisphere, hn::Load(d, bu), hn::Load(d, bv), vx, vy, vz);
    const auto mask = hn::FirstN(dt, count);
    hn::BlendedStore(AsT<T>(d, vx), mask, dt, x + k);
    hn::BlendedStore(AsT<T>(d, vy), mask, dt, y + k);
    hn::BlendedStore(AsT<T>(d, vz), mask, dt, z + k);
  }
}

template <typename T>
HWY_INLINE void CandidateDirectionsInterleavedImpl(bool hemisphere, bool hashed, size_t n,
                                                   const uint64_t* HWY_RESTRICT a,
                                                   const uint64_t* HWY_RESTRICT b,
                                                   T* HWY_RESTRICT xyz) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<T, decltype(d)> dt;
  const size_t lanes = hn::Lanes(d);
  ForEachCandidateDirection(
      hemisphere, hashed, n, a, b, [&](auto vx, auto vy, auto vz, size_t k, size_t count) {
        if (count == lanes) {
          hn::StoreInterleaved3(AsT<T>(d, vx), AsT<T>(d, vy), AsT<T>(d, vz), dt, xyz + 3 * k);
          return;
        }
        HWY_ALIGN T bx[HWY_MAX_BYTES / sizeof(double)], by[HWY_MAX_BYTES / sizeof(double)],
            bz[HWY_MAX_BYTES / sizeof(double)];
        hn::Store(AsT<T>(d, vx), dt, bx);
        hn::Store(AsT<T>(d, vy), dt, by);
        hn::Store(AsT<T>(d, vz), dt, bz);
        for (size_t j = 0; j < count; ++j) {
          xyz[3 * (k + j)] = bx[j];
          xyz[3 * (k + j) + 1] = by[j];
          xyz[3 * (k + j) + 2] = bz[j];
        }
      });
}

template <typename T>
HWY_INLINE void InterleaveDirectionsImpl(size_t n, const T* HWY_RESTRICT x, const T* HWY_RESTRICT y,
                                         const T* HWY_RESTRICT z, T* HWY_RESTRICT xyz) {
  const hn::ScalableTag<T> d;
  const size_t lanes = hn::Lanes(d);
  size_t k = 0;
  for (; k + lanes <= n; k += lanes) {
    hn::StoreInterleaved3(hn::LoadU(d, x + k), hn::LoadU(d, y + k), hn::LoadU(d, z + k), d,
                          xyz + 3 * k);
  }
  for (; k < n; ++k) {
    xyz[3 * k] = x[k];
    xyz[3 * k + 1] = y[k];
    xyz[3 * k + 2] = z[k];
  }
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_DIRECTIONS_INL_H_
