// Per-target code for lobe.h; included once per Highway target by lobe.cpp.

#if defined(SHS_SIMD_LOBE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_LOBE_INL_H_
#undef SHS_SIMD_LOBE_INL_H_
#else
#define SHS_SIMD_LOBE_INL_H_
#endif

#include <cstdlib>
#include <numbers>

#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"
#include "simd/basis-inl.h"
#include "simd/recurrence.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Y_l^m at candidates (u, v): the column walk of VisitBasis for one (l, |m|), times
// sin^|m| t' and the azimuthal factor.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V LobeAt(D d, bool hemisphere, int l, int m, const Recurrence<double>& rec, V u, V v) {
  const V one = hn::Set(d, 1), two = hn::Set(d, 2);
  const auto upper = hn::Le(u, hn::Set(d, 0.5));  // t = 1 - 2u >= 0
  const V sign = hn::IfThenElse(upper, one, hn::Neg(one));
  const V uu = hn::IfThenElse(upper, hn::Mul(two, u), hn::NegMulAdd(two, u, two));  // 1 - |t|
  const double scale = hemisphere ? std::numbers::sqrt2 : 1.0;
  const int am = std::abs(m);
  if (am == 0) {
    // Deviation form, as the zonal column of VisitBasis.
    V v1 = hn::Set(d, rec.pole[0] * scale), e1 = hn::Zero(d), e2 = e1, parity = one;
    size_t tri = 0;
    for (int k = 1; k <= l; ++k) {
      tri += static_cast<size_t>(k);
      const V e = hn::MulSub(hn::Set(d, rec.a[tri]), hn::MulAdd(uu, v1, e1),
                             hn::Mul(hn::Set(d, rec.ab[tri]), e2));
      e2 = e1;
      e1 = e;
      v1 = hn::Sub(hn::Set(d, rec.pole[k] * scale), e);
      parity = hn::Mul(parity, sign);
    }
    return hn::Mul(parity, v1);
  }
  size_t tri = TriangleIndex(am, am);
  V q1 = hn::Set(d, rec.a[tri] * scale), q2 = hn::Zero(d);
  for (int k = am + 1; k <= l; ++k) {
    tri += static_cast<size_t>(k);
    const V q = RecurrenceStep(d, rec.a[tri], rec.ab[tri], sign, uu, q1, q2);
    q2 = q1;
    q1 = q;
  }
  // sin^|m| t' by squaring, sin t' = 2 sqrt(u (1 - u)).
  const V s = hn::Mul(two, hn::Sqrt(hn::Mul(u, hn::Sub(one, u))));
  V power = one, base = s;
  for (int e = am; e != 0; e >>= 1) {
    if (e & 1) power = hn::Mul(power, base);
    base = hn::Mul(base, base);
  }
  const V angle = hn::Mul(hn::Set(d, 2 * std::numbers::pi * am), v);
  const V trig = m > 0 ? hn::Cos(d, angle) : hn::Sin(d, angle);
  return hn::Mul(hn::Mul(q1, power), trig);
}

HWY_INLINE void EvalLobeImpl(bool hemisphere, int l, int m, size_t n, const double* HWY_RESTRICT u,
                             const double* HWY_RESTRICT v, double* HWY_RESTRICT y) {
  const hn::ScalableTag<double> d;
  const size_t lanes = hn::Lanes(d);
  const Recurrence<double> rec = RecurrenceFor<double>(l);
  size_t k = 0;
  for (; k + lanes <= n; k += lanes) {
    hn::StoreU(LobeAt(d, hemisphere, l, m, rec, hn::LoadU(d, u + k), hn::LoadU(d, v + k)), d,
               y + k);
  }
  if (k < n) {
    HWY_ALIGN double bu[HWY_MAX_BYTES / sizeof(double)] = {};
    HWY_ALIGN double bv[HWY_MAX_BYTES / sizeof(double)] = {};
    for (size_t j = 0; j < n - k; ++j) {
      bu[j] = u[k + j];
      bv[j] = v[k + j];
    }
    const auto value = LobeAt(d, hemisphere, l, m, rec, hn::Load(d, bu), hn::Load(d, bv));
    hn::BlendedStore(value, hn::FirstN(d, n - k), d, y + k);
  }
}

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

// SplitMix64's finalizer, lane by lane.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V Mix64Lanes(D d, V z) {
  z = hn::Mul(hn::Xor(z, hn::ShiftRight<30>(z)), hn::Set(d, 0xBF58476D1CE4E5B9ull));
  z = hn::Mul(hn::Xor(z, hn::ShiftRight<27>(z)), hn::Set(d, 0x94D049BB133111EBull));
  return hn::Xor(z, hn::ShiftRight<31>(z));
}

// Directions of candidates a vector at a time, handed to store(vx, vy, vz, k, count) in
// double lanes.
template <class Store>
HWY_INLINE void ForEachCandidateDirection(bool hemisphere, bool hashed, size_t n,
                                          const uint64_t* HWY_RESTRICT a,
                                          const uint64_t* HWY_RESTRICT b, Store&& store) {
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
      wb = Mix64Lanes(du, hn::Add(wa, hn::Set(du, 0x9E3779B97F4A7C15ull)));
      wa = Mix64Lanes(du, wa);
    }
    hn::Vec<decltype(d)> vx, vy, vz;
    DirectionAt(d, hemisphere, unit(wa), unit(wb), vx, vy, vz);
    store(vx, vy, vz, k, count);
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

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_LOBE_INL_H_
