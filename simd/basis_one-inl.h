// Per-target SIMD code for one direction at a time, lanes over orders (EvalDensityOne);
// included once per Highway target by basis.cpp. Builds on basis-inl.h's direction mapping,
// zonal recurrence and batch pairs.

#if defined(SHS_SIMD_BASIS_ONE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_BASIS_ONE_INL_H_
#undef SHS_SIMD_BASIS_ONE_INL_H_
#else
#define SHS_SIMD_BASIS_ONE_INL_H_
#endif

#include <algorithm>
#include <cstddef>

#include "hwy/highway.h"
#include "simd/basis-inl.h"
#include "simd/basis.h"
#include "simd/recurrence.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One direction, lanes over orders. Column m of the basis is Q_l^m(t) {Re, Im}(w^m),
// l = m .. L; a vector's lanes hold orders m0 .. m0 + N - 1 and step through l together, so
// the dependency chains are L steps of one FMA each, not the (L + 1)^2 terms of a batch lane.
// Per lane the sums over l of c Q come first and meet w^m, which does not depend on l, once;
// for the lobes' g the positive parts of c Q are summed apart.
//
// Every lane steps x_l = alpha_l x_{l-1} - ab_l x_{l-2} + s_l, its start a source term:
// - orders m >= 1: alpha = a z, s = Q_m^m at l = m (lanes m > l stay zero until then). They
//   step with t = z, not the batch's sign (1 - u): an ulp of t moves Q_l^m by at most l^2 ulp
//   (Markov's inequality), and near the poles, where that bound is reached, |w^m| scales it
//   away;
// - lane 0 of the first vector, the zonal column, in deviation form (VisitZonal's recurrence
//   regrouped): alpha = a (1 - u), s = a u p_{l-1}, and Y_l^0 = sign^l (p_l - x_l).
//
// Coefficient loads of lanes above l read neighbours or the callers' zero padding
// (kOneDirectionPadding), finite either way, times zero. Values are unscaled (the
// hemisphere's sqrt(2) is applied to the sums).
static_assert(HWY_MAX_BYTES / sizeof(double) <= kOneDirectionPadding);

template <typename T>
struct OneDirection {
  const T* HWY_RESTRICT coeffs;
  const T* HWY_RESTRICT proposal;  // the kernel mixture's g (kMixtureG)
  int degree;
  T sign, u, z, wr, wi;
};

// What the one-direction sums compute beside f.
enum class OneG { kNone, kLobes, kMixture };

// A 1 at index 15, zeros around it: the load at kOneHot + 15 - j is 1 in lane j only.
alignas(64) inline constexpr double kOneHot[32] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};

// w^m of orders 0 .. N - 1 by square and multiply per lane (log2 N products deep).
template <class D, class V = hn::Vec<D>>
HWY_INLINE void FirstPowers(D d, hn::TFromD<D> wr, hn::TFromD<D> wi, V& pr, V& pi) {
  using T = hn::TFromD<D>;
  const hn::RebindToSigned<D> di;
  using TI = hn::TFromD<decltype(di)>;
  const auto exponent = hn::Iota(di, 0);
  V br = hn::Set(d, wr), bi = hn::Set(d, wi);
  pr = hn::Set(d, T{1});
  pi = hn::Zero(d);
  for (size_t bit = 1; bit < hn::Lanes(d); bit *= 2) {
    const auto use = hn::RebindMask(d, hn::TestBit(exponent, hn::Set(di, static_cast<TI>(bit))));
    V nr, ni;
    TimesW(pr, pi, br, bi, nr, ni);
    pr = hn::IfThenElse(use, nr, pr);
    pi = hn::IfThenElse(use, ni, pi);
    const V sr = hn::MulSub(br, br, hn::Mul(bi, bi));
    bi = hn::Mul(hn::Add(br, br), bi);
    br = sr;
  }
}

// Orders m0 .. m0 + N - 1 (kZonal: m0 = 0, lane 0 zonal): adds their terms of f and g, times
// (wr, wi) = w^m, to the sums. Rows m0 .. m0 + N - 1 start a lane each (row l lane l - m0,
// from the one-hot load; the zonal lane's start e_0 is 0); the rest only step.
template <OneG kG, bool kZonal, class D, class V = hn::Vec<D>>
HWY_INLINE void OrderBlock(D d, const Recurrence<hn::TFromD<D>>& rec,
                           const OneDirection<hn::TFromD<D>>& w, size_t m0, V wr, V wi, V& sum_f,
                           V& sum_g) {
  using T = hn::TFromD<D>;
  const size_t lanes = hn::Lanes(d), degree = static_cast<size_t>(w.degree);
  const V zero = hn::Zero(d);
  const auto zonal = hn::FirstN(d, kZonal ? 1 : 0);
  const V t = hn::IfThenElse(zonal, hn::Set(d, T{1} - w.u), hn::Set(d, w.z));
  const V zonal_u = hn::IfThenElseZero(zonal, hn::Set(d, w.u));
  V x1 = zero, x2 = zero, fc = zero, fs = zero, gc = zero, gs = zero;
  V parity = hn::Set(d, T{1});  // sign^l
  // Row l's recurrence entries and coefficients of orders m0.. (cos) and -m0.. (sin, reversed).
  const T* ra = rec.a + TriangleIndex(static_cast<int>(m0), 0) + m0;
  const T* rab = rec.ab + (ra - rec.a);
  size_t center = m0 * (m0 + 1);
  const auto step = [&](size_t l, auto starts) SHS_ALWAYS_INLINE {
    const V a = hn::LoadU(d, ra);
    V source = zero;
    if constexpr (decltype(starts)::value) {
      if (!kZonal || l > 0) source = hn::Mul(hn::LoadU(d, kOneHot + 15 - (l - m0)), a);
    }
    if (kZonal && l > 0) {
      source = hn::MulAdd(hn::Mul(a, zonal_u), hn::Set(d, rec.pole[l - 1]), source);
    }
    const V x = hn::MulAdd(hn::Mul(a, t), x1, hn::NegMulAdd(hn::LoadU(d, rab), x2, source));
    x2 = x1;
    x1 = x;
    V q = x;
    if constexpr (kZonal) {
      if (l > 0) parity = hn::Mul(parity, hn::Set(d, w.sign));
      q = hn::IfThenElse(zonal, hn::Mul(parity, hn::Sub(hn::Set(d, rec.pole[l]), x)), x);
    }
    const V cc = hn::LoadU(d, w.coeffs + center + m0);
    const V cs = hn::Reverse(d, hn::LoadU(d, w.coeffs + center - m0 - lanes + 1));
    fc = hn::MulAdd(cc, q, fc);
    fs = hn::MulAdd(cs, q, fs);
    if constexpr (kG == OneG::kLobes) {
      gc = hn::Add(gc, hn::Max(hn::Mul(cc, q), zero));
      gs = hn::Add(gs, hn::Max(hn::Mul(cs, q), zero));
    } else if constexpr (kG == OneG::kMixture) {
      gc = hn::MulAdd(hn::LoadU(d, w.proposal + center + m0), q, gc);
      gs = hn::MulAdd(hn::Reverse(d, hn::LoadU(d, w.proposal + center - m0 - lanes + 1)), q, gs);
    }
    ra += l + 1;
    rab += l + 1;
    center += 2 * (l + 1);
  };
  const size_t started = std::min(degree, m0 + lanes - 1);
  size_t l = m0;
  for (; l <= started; ++l) step(l, std::true_type());
  for (; l <= degree; ++l) step(l, std::false_type());
  // The zonal lane's sin sums meet Im(w^0) = 0.
  sum_f = hn::MulAdd(fc, wr, hn::MulAdd(fs, wi, sum_f));
  if constexpr (kG == OneG::kLobes) {
    // max(c Q w, 0) = w max(c Q, 0) where w > 0, w (c Q - max(c Q, 0)) where w < 0.
    gc = hn::IfThenElse(hn::Gt(wr, zero), gc, hn::Sub(fc, gc));
    gs = hn::IfThenElse(hn::Gt(wi, zero), gs, hn::Sub(fs, gs));
  }
  if constexpr (kG != OneG::kNone) sum_g = hn::MulAdd(gc, wr, hn::MulAdd(gs, wi, sum_g));
}

// The sums of f and g over all orders.
template <OneG kG, class D, class V = hn::Vec<D>>
HWY_INLINE void OneDirectionSums(D d, const Recurrence<hn::TFromD<D>>& rec,
                                 const OneDirection<hn::TFromD<D>>& w, hn::TFromD<D>& f,
                                 hn::TFromD<D>& g) {
  const size_t lanes = hn::Lanes(d);
  V wr, wi;
  FirstPowers(d, w.wr, w.wi, wr, wi);
  // w^N, from one vector of orders to the next: the last lane's power times w.
  const auto last = lanes - 1;
  const auto lr = hn::ExtractLane(wr, last), li = hn::ExtractLane(wi, last);
  const V step_r = hn::Set(d, lr * w.wr - li * w.wi), step_i = hn::Set(d, lr * w.wi + li * w.wr);
  V vf = hn::Zero(d), vg = hn::Zero(d);
  OrderBlock<kG, true>(d, rec, w, 0, wr, wi, vf, vg);
  for (size_t m0 = lanes; m0 <= static_cast<size_t>(w.degree); m0 += lanes) {
    TimesW(wr, wi, step_r, step_i, wr, wi);
    OrderBlock<kG, false>(d, rec, w, m0, wr, wi, vf, vg);
  }
  f = hn::GetLane(hn::SumOfLanes(d, vf));
  if constexpr (kG != OneG::kNone) g = hn::GetLane(hn::SumOfLanes(d, vg));
}

// Degrees below 8 use four lanes: wider vectors would mostly hold orders above the degree.
template <OneG kG, typename T>
HWY_INLINE void OneDirectionDispatch(const Recurrence<T>& rec, const OneDirection<T>& w, T& f,
                                     T& g) {
  const hn::CappedTag<T, 4> narrow;
  const hn::ScalableTag<T> wide;
  if (w.degree < 8) {
    OneDirectionSums<kG>(narrow, rec, w, f, g);
  } else {
    OneDirectionSums<kG>(wide, rec, w, f, g);
  }
}

// Below this degree EvalDensityOne takes one batch lane instead (measured: pdf_bench).
inline constexpr int kOneDirectionByOrders = 4;

// f and g at one direction (`proposal` null: the signed lobes' g, else the kernel mixture's;
// g null: f alone): a batch lane's values up to rounding, in the latency-bound order above.
template <typename T>
HWY_INLINE void EvalDensityOneImpl(bool hemisphere, int degree, const T* HWY_RESTRICT coeffs,
                                   const T* HWY_RESTRICT proposal, T x, T y, T z, T* f, T* g) {
  const hn::CappedTag<T, 1> d1;
  using V1 = hn::Vec<decltype(d1)>;
  const Recurrence<T> rec = RecurrenceFor<T>(degree);
  V1 sign, u, wr, wi;
  PrepareDirections(d1, hemisphere, hn::Set(d1, x), hn::Set(d1, y), hn::Set(d1, z), sign, u, wr,
                    wi);
  // t for the orders m >= 1: z, or the hemisphere's 2z - 1 (z clamped as PrepareDirections).
  const T t = hemisphere ? 2 * std::clamp(z, T{0}, T{1}) - 1 : std::clamp(z, T{-1}, T{1});
  const OneDirection<T> w{coeffs,         proposal, degree,          hn::GetLane(sign),
                          hn::GetLane(u), t,        hn::GetLane(wr), hn::GetLane(wi)};
  if (degree < kOneDirectionByOrders) {
    // Few orders: a batch lane alone, in scalar registers, has the shorter path.
    V1 vf, vg;
    const V1 vx = hn::Set(d1, x), vy = hn::Set(d1, y), vz = hn::Set(d1, z);
    if (proposal == nullptr) {
      DensityProposal(d1, hemisphere, degree, rec, coeffs, vx, vy, vz, vf, vg);
    } else {
      DensityMixture(d1, hemisphere, degree, rec, coeffs, proposal, vx, vy, vz, vf, vg);
    }
    *f = hn::GetLane(vf);
    if (g != nullptr) *g = hn::GetLane(vg);
    return;
  }
  T sum_f, sum_g = 0;
  if (g == nullptr) {
    OneDirectionDispatch<OneG::kNone>(rec, w, sum_f, sum_g);
  } else if (proposal == nullptr) {
    OneDirectionDispatch<OneG::kLobes>(rec, w, sum_f, sum_g);
  } else {
    OneDirectionDispatch<OneG::kMixture>(rec, w, sum_f, sum_g);
  }
  const T scale = HemisphereScale<T>(hemisphere);
  *f = sum_f * scale;
  if (g != nullptr) *g = std::max(sum_g * scale, std::max(*f, T{0}));
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_BASIS_ONE_INL_H_
