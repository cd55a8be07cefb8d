// Per-target SIMD code for basis evaluation; included once per Highway target by basis.cpp.
//
// One recurrence (VisitBasis) serves every routine: it walks the basis in column order
// (m outer, l inner) and hands each value to the consumer, so a consumer that reduces (the
// f/g pair) never stores the (L+1)^2 values. Cost per value: three vector ops for the
// l-recurrence (shared by the cos/sin pair) plus one multiply; no sqrt, no trigonometry.

#if defined(SHS_SIMD_BASIS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_BASIS_INL_H_
#undef SHS_SIMD_BASIS_INL_H_
#else
#define SHS_SIMD_BASIS_INL_H_
#endif

#include <algorithm>
#include <cstddef>
#include <numbers>
#include <type_traits>

#include "hwy/highway.h"
#include "simd/basis.h"
#include "simd/recurrence.h"

#ifndef SHS_ALWAYS_INLINE
// For lambdas in the kernels: past a size GCC stops inlining them, and a call per step costs
// more than the step.
#if defined(__GNUC__) || defined(__clang__)
#define SHS_ALWAYS_INLINE __attribute__((always_inline))
#else
#define SHS_ALWAYS_INLINE
#endif
#endif

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Maps unit directions to the recurrence argument t = sign (1 - u) and the complex step
// w = (x + i y) s. Sphere: t = z, s = 1. Hemisphere: t = 2z - 1 and s = sqrt(4z / (1 + z)),
// the ratio of sin(theta') (cos(theta') = 2z - 1) to sin(theta), so that w^m carries
// sin^m(theta').
//
// Why u = 1 - |t| is carried apart: near a pole the input's z and x^2 + y^2 disagree by an
// ulp, and the Legendre functions at |t| ~ 1 turn that into l^2 ulp. Taking 1 - |z| from
// x^2 + y^2 there, (x^2 + y^2) / (1 + |z|), makes t consistent with w, and the recurrence
// t q = sign (q - u q) uses it without rounding t itself. Elsewhere 1 - |t| is exact.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void PrepareDirections(D d, bool hemisphere, V x, V y, V z, V& sign, V& u, V& wr,
                                  V& wi) {
  const V one = hn::Set(d, 1), half = hn::Set(d, 0.5);
  const V rho2 = hn::MulAdd(x, x, hn::Mul(y, y));
  if (hemisphere) {
    const V zc = hn::Min(hn::Max(z, hn::Zero(d)), one);
    const V two = hn::Set(d, 2);
    sign = hn::IfThenElse(hn::Lt(zc, half), hn::Neg(one), one);
    // 1 - |2z - 1|: 2z below z = 1/2, 2 - 2z up to 3/4, 2 (1 - z) from x^2 + y^2 above.
    const V near_pole = hn::Div(hn::Mul(two, rho2), hn::Add(one, zc));
    u = hn::IfThenElse(
        hn::Lt(zc, half), hn::Mul(two, zc),
        hn::IfThenElse(hn::Lt(zc, hn::Set(d, 0.75)), hn::NegMulAdd(two, zc, two), near_pole));
    const V s = hn::Sqrt(hn::Div(hn::Mul(hn::Set(d, 4), zc), hn::Add(one, zc)));
    wr = hn::Mul(x, s);
    wi = hn::Mul(y, s);
  } else {
    const V az = hn::Abs(z);
    sign = hn::IfThenElse(hn::Lt(z, hn::Zero(d)), hn::Neg(one), one);
    u = hn::IfThenElse(hn::Gt(az, half), hn::Div(rho2, hn::Add(one, az)), hn::Sub(one, az));
    wr = x;
    wi = y;
  }
}

// (pr + i pi) (wr + i wi): the next power of w.
template <class V>
HWY_INLINE void TimesW(V pr, V pi, V wr, V wi, V& out_r, V& out_i) {
  out_r = hn::MulSub(pr, wr, hn::Mul(pi, wi));
  out_i = hn::MulAdd(pr, wi, hn::Mul(pi, wr));
}

// One step of the l-recurrence for m >= 1, q_l = a t q_{l-1} - ab q_{l-2}, with
// t q = sign (q - u q).
// The products with `sign` and with q_{l-2} do not depend on q_{l-1}: the chain from one l to
// the next is two FMAs.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V RecurrenceStep(D d, hn::TFromD<D> a, hn::TFromD<D> ab, V sign, V u, V q1, V q2) {
  return hn::MulSub(hn::Mul(hn::Set(d, a), sign), hn::NegMulAdd(u, q1, q1),
                    hn::Mul(hn::Set(d, ab), q2));
}

// Calls emit(i, Y_i) for the zonal column, i = l (l + 1), l <= `degree`.
//
// Deviation form: Y_l^0 = sign^l (p_l - e_l), p_l its value at the pole and
// e_l = a (e_{l-1} + u v_{l-1}) - ab e_{l-2} (v = p - e, the value at |t|), which follows from
// the recurrence at |t| and at 1. Near a pole the value differs from p_l by l^2 u / 2
// relative, below an ulp per step: carried in e it keeps full precision.
template <class D, class Emit, class V = hn::Vec<D>>
HWY_INLINE void VisitZonal(D d, int degree, const Recurrence<hn::TFromD<D>>& rec,
                           hn::TFromD<D> scale, V sign, V u, Emit&& emit) {
  const V zero = hn::Zero(d);
  V v1 = hn::Set(d, rec.pole[0] * scale), e1 = zero, e2 = zero, parity = hn::Set(d, 1);
  emit(size_t{0}, v1);
  size_t tri = 0, center = 0;
  for (int l = 1; l <= degree; ++l) {
    tri += static_cast<size_t>(l);
    center += 2 * static_cast<size_t>(l);
    const V e = hn::MulSub(hn::Set(d, rec.a[tri]), hn::MulAdd(u, v1, e1),
                           hn::Mul(hn::Set(d, rec.ab[tri]), e2));
    e2 = e1;
    e1 = e;
    v1 = hn::Sub(hn::Set(d, rec.pole[l] * scale), e);
    parity = hn::Mul(parity, sign);
    emit(center, hn::Mul(parity, v1));
  }
}

// Calls emit_cos(i, Y_i) for m >= 0 and emit_sin(i, Y_i) for m < 0, for every basis index i
// of degree <= `degree`. `scale` multiplies every value (sqrt(2) for the hemisphere).
template <class D, class EmitCos, class EmitSin, class V = hn::Vec<D>>
HWY_INLINE void VisitBasis(D d, int degree, const Recurrence<hn::TFromD<D>>& rec,
                           hn::TFromD<D> scale, V sign, V u, V wr, V wi, EmitCos&& emit_cos,
                           EmitSin&& emit_sin) {
  VisitZonal(d, degree, rec, scale, sign, u, emit_cos);
  // Columns m >= 1: Y_l^{+m} = Q_l^m Re(w^m), Y_l^{-m} = Q_l^m Im(w^m). Two columns, m and
  // m + 1, advance together through l: their recurrences are independent, so the core runs
  // two dependency chains at once instead of waiting on one.
  const auto emit_pair = [&](size_t center, size_t m, V q, V pr, V pi) {
    emit_cos(center + m, hn::Mul(q, pr));
    emit_sin(center - m, hn::Mul(q, pi));
  };
  V pr = wr, pi = wi;  // w^m
  for (int m = 1; m <= degree; m += 2) {
    const size_t um = static_cast<size_t>(m);
    V pr_next, pi_next;  // w^(m+1)
    TimesW(pr, pi, wr, wi, pr_next, pi_next);
    size_t tri = TriangleIndex(m, m);
    size_t center = um * (um + 1);
    V q1 = hn::Set(d, rec.a[tri] * scale), q2 = hn::Zero(d);  // column m
    emit_pair(center, um, q1, pr, pi);
    V r1 = q2, r2 = q2;  // column m + 1
    if (m + 1 <= degree) {
      tri += um + 1;
      center += 2 * (um + 1);
      const V q = RecurrenceStep(d, rec.a[tri], rec.ab[tri], sign, u, q1, q2);
      q2 = q1;
      q1 = q;
      emit_pair(center, um, q, pr, pi);
      r1 = hn::Set(d, rec.a[tri + 1] * scale);  // TriangleIndex(m+1, m+1) = tri + 1
      emit_pair(center, um + 1, r1, pr_next, pi_next);
    }
    for (int l = m + 2; l <= degree; ++l) {
      tri += static_cast<size_t>(l);
      center += 2 * static_cast<size_t>(l);
      const V q = RecurrenceStep(d, rec.a[tri], rec.ab[tri], sign, u, q1, q2);
      const V r = RecurrenceStep(d, rec.a[tri + 1], rec.ab[tri + 1], sign, u, r1, r2);
      q2 = q1;
      q1 = q;
      r2 = r1;
      r1 = r;
      emit_pair(center, um, q, pr, pi);
      emit_pair(center, um + 1, r, pr_next, pi_next);
    }
    TimesW(pr_next, pi_next, wr, wi, pr, pi);  // w^(m+2)
  }
}

template <typename T>
constexpr T HemisphereScale(bool hemisphere) {
  return hemisphere ? std::numbers::sqrt2_v<T> : T{1};
}

// Loads the tail of a batch, padding the missing lanes with the pole (0, 0, 1).
template <class D, class V = hn::Vec<D>>
HWY_INLINE void LoadTail(D d, size_t count, const hn::TFromD<D>* HWY_RESTRICT x,
                         const hn::TFromD<D>* HWY_RESTRICT y, const hn::TFromD<D>* HWY_RESTRICT z,
                         V& vx, V& vy, V& vz) {
  using T = hn::TFromD<D>;
  HWY_ALIGN T bx[HWY_MAX_BYTES / sizeof(T)] = {};
  HWY_ALIGN T by[HWY_MAX_BYTES / sizeof(T)] = {};
  HWY_ALIGN T bz[HWY_MAX_BYTES / sizeof(T)];
  for (size_t k = 0; k < hn::Lanes(d); ++k) {
    bz[k] = T{1};
  }
  for (size_t k = 0; k < count; ++k) {
    bx[k] = x[k];
    by[k] = y[k];
    bz[k] = z[k];
  }
  vx = hn::Load(d, bx);
  vy = hn::Load(d, by);
  vz = hn::Load(d, bz);
}

template <typename T>
HWY_INLINE void EvalBasisImpl(bool hemisphere, int degree, size_t n, const T* HWY_RESTRICT x,
                              const T* HWY_RESTRICT y, const T* HWY_RESTRICT z, T* HWY_RESTRICT out,
                              size_t stride) {
  using D = hn::ScalableTag<T>;
  using V = hn::Vec<D>;
  const D d;
  const size_t lanes = hn::Lanes(d);
  const Recurrence<T> rec = RecurrenceFor<T>(degree);
  const T scale = HemisphereScale<T>(hemisphere);
  V sign, u, wr, wi;
  size_t k = 0;
  for (; k + lanes <= n; k += lanes) {
    PrepareDirections(d, hemisphere, hn::LoadU(d, x + k), hn::LoadU(d, y + k), hn::LoadU(d, z + k),
                      sign, u, wr, wi);
    const auto store = [&](size_t i, V v) { hn::StoreU(v, d, out + i * stride + k); };
    VisitBasis(d, degree, rec, scale, sign, u, wr, wi, store, store);
  }
  if (k < n) {
    V vx, vy, vz;
    LoadTail(d, n - k, x + k, y + k, z + k, vx, vy, vz);
    PrepareDirections(d, hemisphere, vx, vy, vz, sign, u, wr, wi);
    const auto mask = hn::FirstN(d, n - k);
    const auto store = [&](size_t i, V v) { hn::BlendedStore(v, mask, d, out + i * stride + k); };
    VisitBasis(d, degree, rec, scale, sign, u, wr, wi, store, store);
  }
}

// f and g for one vector of directions. Cos and sin terms feed separate accumulators to
// halve the length of the dependent add chains. g is raised to max(f, 0) so that the
// acceptance ratio f+/g of the exact sampler is <= 1 despite rounding.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void DensityProposal(D d, bool hemisphere, int degree,
                                const Recurrence<hn::TFromD<D>>& rec,
                                const hn::TFromD<D>* HWY_RESTRICT coeffs, V x, V y, V z, V& f,
                                V& g) {
  using T = hn::TFromD<D>;
  V sign, u, wr, wi;
  PrepareDirections(d, hemisphere, x, y, z, sign, u, wr, wi);
  const V zero = hn::Zero(d);
  V f_cos = zero, f_sin = zero, g_cos = zero, g_sin = zero;
  const auto add_cos = [&](size_t i, V v) {
    const V term = hn::Mul(hn::Set(d, coeffs[i]), v);
    f_cos = hn::Add(f_cos, term);
    g_cos = hn::Add(g_cos, hn::Max(term, zero));
  };
  const auto add_sin = [&](size_t i, V v) {
    const V term = hn::Mul(hn::Set(d, coeffs[i]), v);
    f_sin = hn::Add(f_sin, term);
    g_sin = hn::Add(g_sin, hn::Max(term, zero));
  };
  VisitBasis(d, degree, rec, HemisphereScale<T>(hemisphere), sign, u, wr, wi, add_cos, add_sin);
  f = hn::Add(f_cos, f_sin);
  g = hn::Max(hn::Add(g_cos, g_sin), hn::Max(f, zero));
}

// f and g of the kernel-mixture proposal for one vector of directions: two coefficient
// vectors over one pass of the basis.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void DensityMixture(D d, bool hemisphere, int degree,
                               const Recurrence<hn::TFromD<D>>& rec,
                               const hn::TFromD<D>* HWY_RESTRICT coeffs,
                               const hn::TFromD<D>* HWY_RESTRICT proposal, V x, V y, V z, V& f,
                               V& g) {
  using T = hn::TFromD<D>;
  V sign, u, wr, wi;
  PrepareDirections(d, hemisphere, x, y, z, sign, u, wr, wi);
  const V zero = hn::Zero(d);
  V f_cos = zero, f_sin = zero, g_cos = zero, g_sin = zero;
  const auto add_cos = [&](size_t i, V v) {
    f_cos = hn::MulAdd(hn::Set(d, coeffs[i]), v, f_cos);
    g_cos = hn::MulAdd(hn::Set(d, proposal[i]), v, g_cos);
  };
  const auto add_sin = [&](size_t i, V v) {
    f_sin = hn::MulAdd(hn::Set(d, coeffs[i]), v, f_sin);
    g_sin = hn::MulAdd(hn::Set(d, proposal[i]), v, g_sin);
  };
  VisitBasis(d, degree, rec, HemisphereScale<T>(hemisphere), sign, u, wr, wi, add_cos, add_sin);
  f = hn::Add(f_cos, f_sin);
  g = hn::Max(hn::Add(g_cos, g_sin), hn::Max(f, zero));
}

// f alone from its columns (MakeDensityColumns): the zonal column as VisitZonal; each column
// m >= 1 in the unit-lag form (recurrence.h), its sums over l of c~ Q~, cos and sin apart,
// meeting w^m once. A step is one multiply (ua t, off the chain) and one multiply-add, a
// term one multiply-add: four operations per (l, m) pair where VisitBasis's consumers take
// eight. The columns step with t = sign (1 - u) rounded once, as EvalDensityOne's: an ulp
// of t moves Q_l^m by at most l^2 ulp, and near the poles |w^m| scales that away.
// N vectors of directions at once (x[0 .. N), f[0 .. N)), each rounded as alone.
template <size_t N, class D, class V = hn::Vec<D>>
HWY_INLINE void DensityOnly(D d, bool hemisphere, int degree, const Recurrence<hn::TFromD<D>>& rec,
                            const hn::TFromD<D>* HWY_RESTRICT columns, const V* x, const V* y,
                            const V* z, V* f) {
  using T = hn::TFromD<D>;
  const T* HWY_RESTRICT cc = columns;
  const T* HWY_RESTRICT cs = columns + DensityColumnsSize(degree) / 2;
  const T scale = HemisphereScale<T>(hemisphere);
  const V zero = hn::Zero(d);
  V t[N], wr[N], wi[N], f_cos[N], f_sin[N], pr[N], pi[N];
  for (size_t v = 0; v < N; ++v) {
    V sign, u;
    PrepareDirections(d, hemisphere, x[v], y[v], z[v], sign, u, wr[v], wi[v]);
    t[v] = hn::Mul(sign, hn::Sub(hn::Set(d, 1), u));
    f_cos[v] = zero;
    f_sin[v] = zero;
    // Index i = l (l + 1) of Y_l^0 is twice its TriangleIndex(l, 0).
    VisitZonal(d, degree, rec, scale, sign, u, [&](size_t i, V value) SHS_ALWAYS_INLINE {
      f_cos[v] = hn::MulAdd(hn::Set(d, cc[i / 2]), value, f_cos[v]);
    });
    pr[v] = wr[v];
    pi[v] = wi[v];
  }
  for (int m = 1; m <= degree; m += 2) {
    const size_t um = static_cast<size_t>(m);
    size_t tri = TriangleIndex(m, m);
    V q1[N], q2[N], qc[N], qs[N], r1[N], r2[N], rc[N], rs[N];
    for (size_t v = 0; v < N; ++v) {
      q1[v] = hn::Set(d, rec.ua[tri] * scale);
      q2[v] = zero;
      qc[v] = hn::Mul(hn::Set(d, cc[tri]), q1[v]);
      qs[v] = hn::Mul(hn::Set(d, cs[tri]), q1[v]);
      r1[v] = r2[v] = rc[v] = rs[v] = zero;
    }
    if (m + 1 <= degree) {
      tri += um + 1;
      for (size_t v = 0; v < N; ++v) {
        const V q = hn::MulSub(hn::Mul(hn::Set(d, rec.ua[tri]), t[v]), q1[v], q2[v]);
        q2[v] = q1[v];
        q1[v] = q;
        qc[v] = hn::MulAdd(hn::Set(d, cc[tri]), q, qc[v]);
        qs[v] = hn::MulAdd(hn::Set(d, cs[tri]), q, qs[v]);
        r1[v] = hn::Set(d, rec.ua[tri + 1] * scale);
        rc[v] = hn::Mul(hn::Set(d, cc[tri + 1]), r1[v]);
        rs[v] = hn::Mul(hn::Set(d, cs[tri + 1]), r1[v]);
      }
    }
    for (int l = m + 2; l <= degree; ++l) {
      tri += static_cast<size_t>(l);
      const V ua = hn::Set(d, rec.ua[tri]), ub = hn::Set(d, rec.ua[tri + 1]);
      const V ac = hn::Set(d, cc[tri]), as = hn::Set(d, cs[tri]);
      const V bc = hn::Set(d, cc[tri + 1]), bs = hn::Set(d, cs[tri + 1]);
      for (size_t v = 0; v < N; ++v) {
        const V q = hn::MulSub(hn::Mul(ua, t[v]), q1[v], q2[v]);
        const V r = hn::MulSub(hn::Mul(ub, t[v]), r1[v], r2[v]);
        q2[v] = q1[v];
        q1[v] = q;
        r2[v] = r1[v];
        r1[v] = r;
        qc[v] = hn::MulAdd(ac, q, qc[v]);
        qs[v] = hn::MulAdd(as, q, qs[v]);
        rc[v] = hn::MulAdd(bc, r, rc[v]);
        rs[v] = hn::MulAdd(bs, r, rs[v]);
      }
    }
    for (size_t v = 0; v < N; ++v) {
      V pr_next, pi_next;  // w^(m+1)
      TimesW(pr[v], pi[v], wr[v], wi[v], pr_next, pi_next);
      f_cos[v] = hn::MulAdd(qc[v], pr[v], f_cos[v]);
      f_sin[v] = hn::MulAdd(qs[v], pi[v], f_sin[v]);
      f_cos[v] = hn::MulAdd(rc[v], pr_next, f_cos[v]);
      f_sin[v] = hn::MulAdd(rs[v], pi_next, f_sin[v]);
      TimesW(pr_next, pi_next, wr[v], wi[v], pr[v], pi[v]);  // w^(m+2)
    }
  }
  for (size_t v = 0; v < N; ++v) f[v] = hn::Add(f_cos[v], f_sin[v]);
}

template <typename T>
HWY_INLINE void EvalDensityImpl(bool hemisphere, int degree, const T* HWY_RESTRICT columns,
                                size_t n, const T* HWY_RESTRICT x, const T* HWY_RESTRICT y,
                                const T* HWY_RESTRICT z, T* HWY_RESTRICT f) {
  using D = hn::ScalableTag<T>;
  using V = hn::Vec<D>;
  const D d;
  const Recurrence<T> rec = RecurrenceFor<T>(degree);
  const size_t lanes = hn::Lanes(d);
  size_t k = 0;
  // Two vectors at a time from L = 24, where their independent chains keep both FMA pipes busy
  // (float, L = 32: 40 against 37 M directions/s); below, the loop's overhead outweighs that.
  constexpr int kPairedDegree = 24;
  for (; degree >= kPairedDegree && k + 2 * lanes <= n; k += 2 * lanes) {
    const V vx[2] = {hn::LoadU(d, x + k), hn::LoadU(d, x + k + lanes)};
    const V vy[2] = {hn::LoadU(d, y + k), hn::LoadU(d, y + k + lanes)};
    const V vz[2] = {hn::LoadU(d, z + k), hn::LoadU(d, z + k + lanes)};
    V vf[2];
    DensityOnly<2>(d, hemisphere, degree, rec, columns, vx, vy, vz, vf);
    hn::StoreU(vf[0], d, f + k);
    hn::StoreU(vf[1], d, f + k + lanes);
  }
  for (; k + lanes <= n; k += lanes) {
    const V vx = hn::LoadU(d, x + k), vy = hn::LoadU(d, y + k), vz = hn::LoadU(d, z + k);
    V vf;
    DensityOnly<1>(d, hemisphere, degree, rec, columns, &vx, &vy, &vz, &vf);
    hn::StoreU(vf, d, f + k);
  }
  if (k < n) {
    V vx, vy, vz, vf;
    LoadTail(d, n - k, x + k, y + k, z + k, vx, vy, vz);
    DensityOnly<1>(d, hemisphere, degree, rec, columns, &vx, &vy, &vz, &vf);
    hn::BlendedStore(vf, hn::FirstN(d, n - k), d, f + k);
  }
}

// f and g at n directions, a vector at a time (the tail masked): pair(x, y, z, f, g) computes
// one vector's.
template <typename T, class Pair>
HWY_INLINE void EvalPairs(size_t n, const T* HWY_RESTRICT x, const T* HWY_RESTRICT y,
                          const T* HWY_RESTRICT z, T* HWY_RESTRICT f, T* HWY_RESTRICT g,
                          Pair&& pair) {
  using D = hn::ScalableTag<T>;
  using V = hn::Vec<D>;
  const D d;
  const size_t lanes = hn::Lanes(d);
  V vf, vg;
  size_t k = 0;
  for (; k + lanes <= n; k += lanes) {
    pair(hn::LoadU(d, x + k), hn::LoadU(d, y + k), hn::LoadU(d, z + k), vf, vg);
    hn::StoreU(vf, d, f + k);
    hn::StoreU(vg, d, g + k);
  }
  if (k < n) {
    V vx, vy, vz;
    LoadTail(d, n - k, x + k, y + k, z + k, vx, vy, vz);
    pair(vx, vy, vz, vf, vg);
    const auto mask = hn::FirstN(d, n - k);
    hn::BlendedStore(vf, mask, d, f + k);
    hn::BlendedStore(vg, mask, d, g + k);
  }
}

template <typename T>
HWY_INLINE void EvalDensityMixtureImpl(bool hemisphere, int degree, const T* HWY_RESTRICT coeffs,
                                       const T* HWY_RESTRICT proposal, size_t n,
                                       const T* HWY_RESTRICT x, const T* HWY_RESTRICT y,
                                       const T* HWY_RESTRICT z, T* HWY_RESTRICT f,
                                       T* HWY_RESTRICT g) {
  using V = hn::Vec<hn::ScalableTag<T>>;
  const hn::ScalableTag<T> d;
  const Recurrence<T> rec = RecurrenceFor<T>(degree);
  EvalPairs(n, x, y, z, f, g, [&](V vx, V vy, V vz, V& vf, V& vg) {
    DensityMixture(d, hemisphere, degree, rec, coeffs, proposal, vx, vy, vz, vf, vg);
  });
}

template <typename T>
HWY_INLINE void EvalDensityProposalImpl(bool hemisphere, int degree, const T* HWY_RESTRICT coeffs,
                                        size_t n, const T* HWY_RESTRICT x, const T* HWY_RESTRICT y,
                                        const T* HWY_RESTRICT z, T* HWY_RESTRICT f,
                                        T* HWY_RESTRICT g) {
  using V = hn::Vec<hn::ScalableTag<T>>;
  const hn::ScalableTag<T> d;
  const Recurrence<T> rec = RecurrenceFor<T>(degree);
  EvalPairs(n, x, y, z, f, g, [&](V vx, V vy, V vz, V& vf, V& vg) {
    DensityProposal(d, hemisphere, degree, rec, coeffs, vx, vy, vz, vf, vg);
  });
}

template <typename T>
HWY_INLINE size_t FindBadDirectionImpl(size_t n, const T* HWY_RESTRICT x, const T* HWY_RESTRICT y,
                                       const T* HWY_RESTRICT z, T tolerance) {
  using D = hn::ScalableTag<T>;
  using V = hn::Vec<D>;
  const D d;
  const size_t lanes = hn::Lanes(d);
  const V one = hn::Set(d, 1), tol = hn::Set(d, tolerance);
  size_t k = 0;
  for (; k + lanes <= n; k += lanes) {
    const V vx = hn::LoadU(d, x + k), vy = hn::LoadU(d, y + k), vz = hn::LoadU(d, z + k);
    const V norm2 = hn::MulAdd(vx, vx, hn::MulAdd(vy, vy, hn::Mul(vz, vz)));
    if (!hn::AllTrue(d, hn::Le(hn::Abs(hn::Sub(norm2, one)), tol))) break;
  }
  // The failing vector, if any, and the tail: scalar.
  for (; k < n; ++k) {
    if (!IsUnitDirection(x[k], y[k], z[k], tolerance)) return k;
  }
  return n;
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_BASIS_INL_H_
