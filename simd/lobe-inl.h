// Per-target code for lobe.h; included once per Highway target by lobe.cpp.

#if defined(SHS_SIMD_LOBE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_LOBE_INL_H_
#undef SHS_SIMD_LOBE_INL_H_
#else
#define SHS_SIMD_LOBE_INL_H_
#endif

#include <cstddef>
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
    // Deviation form: the zonal column of VisitBasis, its last value.
    V value = hn::Zero(d);
    VisitZonal(d, l, rec, scale, sign, uu, [&](size_t, V y) { value = y; });
    return value;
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

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_LOBE_INL_H_
