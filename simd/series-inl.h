// Per-target code for series.h; included once per Highway target by series.cpp. Lanes over the
// series of a block: each vector evaluates its series together (Horner's rule in the power
// form, Clenshaw's recurrence above it), and meets its lanes' Re(w^m) (even lanes) and Im(w^m)
// (odd lanes) once.

#if defined(SHS_SIMD_SERIES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_SERIES_INL_H_
#undef SHS_SIMD_SERIES_INL_H_
#else
#define SHS_SIMD_SERIES_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "hwy/highway.h"
#include "simd/series.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// SeriesArguments with the hemisphere's square root in a lane: std::sqrt's errno path (a
// library call for negative arguments, which cannot occur here) would give every kernel a
// frame and spills.
HWY_INLINE void Arguments(bool hemisphere, double x, double y, double z, double& t, double& wr,
                          double& wi) {
  if (hemisphere) {
    const hn::CappedTag<double, 1> d1;
    const double zc = std::clamp(z, 0.0, 1.0);
    const double s = hn::GetLane(hn::Sqrt(hn::Set(d1, 4 * zc / (1 + zc))));
    t = 2 * zc - 1, wr = x * s, wi = y * s;
  } else {
    t = std::clamp(z, -1.0, 1.0), wr = x, wi = y;
  }
}

// w^(i >> shift) in lane i by square and multiply over the exponents' bits; the running
// square (br, bi) ends at w^(N >> shift).
template <class D, class V = hn::Vec<D>>
HWY_INLINE void LanePowers(D d, int shift, double wr, double wi, V& pr, V& pi, V& br, V& bi) {
  const hn::RebindToSigned<D> di;
  const auto exponent = hn::ShiftRightSame(hn::Iota(di, 0), shift);
  pr = hn::Set(d, 1.0), pi = hn::Zero(d), br = hn::Set(d, wr), bi = hn::Set(d, wi);
  for (size_t bit = 1; bit < (hn::Lanes(d) >> shift); bit *= 2) {
    const auto use =
        hn::RebindMask(d, hn::TestBit(exponent, hn::Set(di, static_cast<int64_t>(bit))));
    if (bit == 1) {
      // The product of 1 by w is w: a select, no multiply.
      pr = hn::IfThenElse(use, br, pr);
      pi = hn::IfThenElseZero(use, bi);
    } else {
      const V nr = hn::MulSub(pr, br, hn::Mul(pi, bi)), ni = hn::MulAdd(pr, bi, hn::Mul(pi, br));
      pr = hn::IfThenElse(use, nr, pr);
      pi = hn::IfThenElse(use, ni, pi);
    }
    const V sr = hn::MulSub(br, br, hn::Mul(bi, bi));
    bi = hn::Mul(hn::Add(br, br), bi);
    br = sr;
  }
}

// (pr, pi) times (br, bi): the powers of the next vector.
template <class V>
HWY_INLINE void NextPowers(V& pr, V& pi, V br, V bi) {
  const V nr = hn::MulSub(pr, br, hn::Mul(pi, bi));
  pi = hn::MulAdd(pr, bi, hn::Mul(pi, br));
  pr = nr;
}

template <int kMax, class D>
HWY_INLINE double OrderSeriesIn(D d, bool hemisphere, int given, const double* HWY_RESTRICT series,
                                double x, double y, double z) {
  using V = hn::Vec<D>;
  const int degree = std::min(given, kMax);
  const size_t lanes = hn::Lanes(d);
  // One lane holds no pair of Re and Im.
  if constexpr (HWY_TARGET == HWY_SCALAR) {
    return EvalOrderSeriesScalar(hemisphere, degree, series, x, y, z);
  }
  double t, wr, wi;
  Arguments(hemisphere, x, y, z, t, wr, wi);
  // Lane i of the first vector needs w^(i / 2); the running square ends at w^(lanes / 2), the
  // step from one vector to the next.
  V pr, pi, br, bi;
  LanePowers(d, 1, wr, wi, pr, pi, br, bi);
  const V t1 = hn::Set(d, t), t2 = hn::Set(d, 2 * t);
  V acc = hn::Zero(d);
  const double* block = series;
  for (int b = 0; 4 * b <= degree; ++b) {
    const auto top = static_cast<size_t>(degree - 4 * b);
    for (size_t s = 0; s < kSeriesLanes && (8 * b + s) / 2 <= static_cast<size_t>(degree);
         s += lanes) {
      const double* rows = block + s;
      V b1 = hn::Zero(d), b2 = hn::Zero(d);
      // Rows above this vector's highest degree, L - (its lowest order), are zero.
      const size_t skip = (8 * static_cast<size_t>(b) + s) / 2 - 4 * static_cast<size_t>(b);
      for (size_t r = skip; r < top; ++r) {
        const V next = hn::MulAdd(t2, b1, hn::Sub(hn::LoadU(d, rows + r * kSeriesLanes), b2));
        b2 = b1;
        b1 = next;
      }
      const V p = hn::MulAdd(t1, b1, hn::Sub(hn::LoadU(d, rows + top * kSeriesLanes), b2));
      acc = hn::MulAdd(p, hn::OddEven(pi, pr), acc);
      NextPowers(pr, pi, br, bi);
    }
    block += (top + 1) * kSeriesLanes;
  }
  return hn::GetLane(hn::SumOfLanes(d, acc));
}

// A direction's arguments for the power form: t, u = t^2 and |t| in every lane, and w's
// powers (LanePowers, two lanes per order).
template <class D, class V = hn::Vec<D>>
struct PowerArguments {
  PowerArguments(D d, bool hemisphere, double x, double y, double z) {
    double scalar_t;
    Arguments(hemisphere, x, y, z, scalar_t, wr, wi);
    LanePowers(d, 1, wr, wi, pr, pi, br, bi);
    t = hn::Set(d, scalar_t), u = hn::Set(d, scalar_t * scalar_t);
    abs_t = hn::Set(d, std::fabs(scalar_t));
  }
  double wr, wi;
  V t, u, abs_t, pr, pi, br, bi;
};

// Re(w^m) and Im(w^m) of the lanes' orders. A vector whose only order is the last block's
// first, 4 (kDegree / 4) (alone: the lanes after it are zero rows), takes that power by
// squaring instead, in every pair of lanes: no product with the vectors before.
template <int kDegree, class D, class V = hn::Vec<D>>
HWY_INLINE V PairPowers(D d, bool alone, const PowerArguments<D>& a) {
  if (!alone) return hn::OddEven(a.pi, a.pr);
  V r = hn::Set(d, a.wr), i = hn::Set(d, a.wi);
  for (int e = 1; e < 4 * (kDegree / 4); e *= 2) {
    const V sr = hn::MulSub(r, r, hn::Mul(i, i));
    i = hn::Mul(hn::Add(r, r), i);
    r = sr;
  }
  return hn::OddEven(i, r);
}

// One vector's terms of the lobes' power form, steps 0 .. own from `row`: the sums of the even
// and odd steps' terms (fe, fo) and of their magnitudes (ae, ao).
template <class D, class V = hn::Vec<D>>
HWY_INLINE void PowerTerms(D d, const double* HWY_RESTRICT row, int own, V vu, V& fe, V& fo, V& ae,
                           V& ao) {
  fo = ao = hn::Zero(d);
  for (int k = 0; k <= own; ++k) {
    V q = hn::LoadU(d, row);
    row += kSeriesLanes;
    for (int j = 1; j <= k / 2; ++j, row += kSeriesLanes) q = hn::MulAdd(q, vu, hn::LoadU(d, row));
    // Steps 0 and 1 start the sums (an addition to zero is not free in IEEE arithmetic).
    V& sum = k % 2 == 0 ? fe : fo;
    V& magnitude = k % 2 == 0 ? ae : ao;
    sum = k < 2 ? q : hn::Add(sum, q);
    magnitude = k < 2 ? hn::Abs(q) : hn::Add(magnitude, hn::Abs(q));
  }
}

// Calls vector(rows, top, own, power) for each vector of a power-form table, block by block:
// rows its lanes' first row, top its block's degree L - 4b, own its own highest degree
// (L - its lowest order; rows above are zero for it) and power its lanes' Re(w^m), Im(w^m). A
// block holds block_rows(top) rows.
template <int kDegree, class D, class BlockRows, class Vector>
HWY_INLINE void ForEachPowerVector(D d, PowerArguments<D>& a, const double* HWY_RESTRICT table,
                                   const BlockRows& block_rows, const Vector& vector) {
  for (int b = 0; 4 * b <= kDegree; ++b) {
    const int top = kDegree - 4 * b;
    for (size_t s = 0; s < kSeriesLanes && static_cast<int>(8 * b + s) / 2 <= kDegree;
         s += hn::Lanes(d)) {
      const int own = top - static_cast<int>(s / 2);
      vector(table + s, top, own, PairPowers<kDegree>(d, own == 0 && b > 0 && s == 0, a));
      NextPowers(a.pr, a.pi, a.br, a.bi);
    }
    table += block_rows(top) * kSeriesLanes;
  }
}

// The power form (degree kDegree <= kMaxPowerDegree): each vector's even and odd parts by
// Horner's rule in u = t^2, two short chains instead of one of L steps.
template <int kDegree, class D>
HWY_INLINE double PowerSeriesIn(D d, bool hemisphere, const double* HWY_RESTRICT series, double x,
                                double y, double z) {
  using V = hn::Vec<D>;
  PowerArguments<D> a(d, hemisphere, x, y, z);
  V acc = hn::Zero(d);
  const auto row = [&](const double* rows, int r) {
    return hn::LoadU(d, rows + static_cast<size_t>(r) * kSeriesLanes);
  };
  ForEachPowerVector<kDegree>(
      d, a, series, [](int top) { return static_cast<size_t>(top) + 1; },
      [&](const double* rows, int top, int own, V power) {
        V even = row(rows, top / 2 - own / 2);
        for (int r = top / 2 - own / 2 + 1; r <= top / 2; ++r) {
          even = hn::MulAdd(even, a.u, row(rows, r));
        }
        // The odd part starts at its top row, or is zero (own = 0).
        V odd = hn::Zero(d);
        for (int r = top + 1 - (own + 1) / 2; r <= top; ++r) {
          odd = r == top + 1 - (own + 1) / 2 ? row(rows, r) : hn::MulAdd(odd, a.u, row(rows, r));
        }
        acc = hn::MulAdd(hn::MulAdd(a.t, odd, even), power, acc);
      });
  return hn::GetLane(hn::SumOfLanes(d, acc));
}

// Two lanes per order, up to eight.
constexpr size_t PowerLanes(int degree) { return degree == 0 ? 2 : degree == 1 ? 4 : 8; }
template <int kDegree>
using PowerTag = hn::CappedTag<double, PowerLanes(kDegree)>;

// fn(std::integral_constant<int, degree>()) for a run-time degree <= kMaxPowerDegree.
template <int kDegree = 0, class Fn>
HWY_INLINE auto WithPowerDegree(int degree, const Fn& fn) {
  if constexpr (kDegree < kMaxPowerDegree) {
    if (degree > kDegree) return WithPowerDegree<kDegree + 1>(degree, fn);
  }
  return fn(std::integral_constant<int, kDegree>());
}

template <int kDegree>
HWY_INLINE double PowerSeries(bool hemisphere, const double* HWY_RESTRICT series, double x,
                              double y, double z) {
  const PowerTag<kDegree> d;
  if constexpr (HWY_TARGET == HWY_SCALAR) {
    return EvalOrderSeriesScalar(hemisphere, kDegree, series, x, y, z);
  } else {
    return PowerSeriesIn<kDegree>(d, hemisphere, series, x, y, z);
  }
}

// The power form up to kMaxPowerDegree, then Clenshaw's recurrence in vectors of eight series.
// kMax bounds the degree for the compiler, which then unrolls the short loops of low degrees.
HWY_INLINE double EvalOrderSeriesImpl(bool hemisphere, int degree,
                                      const double* HWY_RESTRICT series, double x, double y,
                                      double z) {
  const hn::CappedTag<double, kSeriesLanes> eight;
  if (degree <= kMaxPowerDegree) {
    return WithPowerDegree(degree, [&](auto k) {
      return PowerSeries<decltype(k)::value>(hemisphere, series, x, y, z);
    });
  }
  if (degree <= 8) return OrderSeriesIn<8>(eight, hemisphere, degree, series, x, y, z);
  return OrderSeriesIn<kMaxSeriesDegree>(eight, hemisphere, degree, series, x, y, z);
}

template <int kMax, class D>
HWY_INLINE LobesFG OrderLobesIn(D d, bool hemisphere, int given, const double* HWY_RESTRICT lobes,
                                double x, double y, double z) {
  using V = hn::Vec<D>;
  const int degree = std::min(given, kMax);
  const size_t lanes = hn::Lanes(d);
  double t, wr, wi;
  Arguments(hemisphere, x, y, z, t, wr, wi);
  V pr, pi, br, bi;
  LanePowers(d, 0, wr, wi, pr, pi, br, bi);
  const V vt = hn::Set(d, t);
  V sum_f = hn::Zero(d), sum_abs = hn::Zero(d);
  constexpr size_t kRow = 6 * kSeriesLanes;
  const double* block = lobes;
  for (int b = 0; 8 * b <= degree; ++b) {
    const size_t steps = static_cast<size_t>(degree) - 8 * static_cast<size_t>(b) + 1;
    for (size_t s = 0;
         s < kSeriesLanes && 8 * static_cast<size_t>(b) + s <= static_cast<size_t>(degree);
         s += lanes) {
      const double* row = block + s;
      V x1 = hn::LoadU(d, row), x2 = hn::Zero(d);
      const V ax1 = hn::Abs(x1);
      V fc = hn::Mul(hn::LoadU(d, row + 2 * kSeriesLanes), x1);
      V fs = hn::Mul(hn::LoadU(d, row + 3 * kSeriesLanes), x1);
      V gc = hn::Mul(hn::LoadU(d, row + 4 * kSeriesLanes), ax1);
      V gs = hn::Mul(hn::LoadU(d, row + 5 * kSeriesLanes), ax1);
      // This vector's lowest order has the most steps.
      const size_t own = steps - s;
      for (size_t k = 1; k < own; ++k) {
        row += kRow;
        const V q = hn::MulSub(hn::Mul(hn::LoadU(d, row), vt), x1,
                               hn::Mul(hn::LoadU(d, row + kSeriesLanes), x2));
        x2 = x1;
        x1 = q;
        const V aq = hn::Abs(q);
        fc = hn::MulAdd(hn::LoadU(d, row + 2 * kSeriesLanes), q, fc);
        fs = hn::MulAdd(hn::LoadU(d, row + 3 * kSeriesLanes), q, fs);
        gc = hn::MulAdd(hn::LoadU(d, row + 4 * kSeriesLanes), aq, gc);
        gs = hn::MulAdd(hn::LoadU(d, row + 5 * kSeriesLanes), aq, gs);
      }
      sum_f = hn::MulAdd(fc, pr, hn::MulAdd(fs, pi, sum_f));
      sum_abs = hn::MulAdd(gc, hn::Abs(pr), hn::MulAdd(gs, hn::Abs(pi), sum_abs));
      NextPowers(pr, pi, br, bi);
    }
    block += steps * kRow;
  }
  const double vf = hn::GetLane(hn::SumOfLanes(d, sum_f));
  const double va = hn::GetLane(hn::SumOfLanes(d, sum_abs));
  return {vf, LobesGFromSums(vf, va)};
}

#if HWY_TARGET != HWY_SCALAR  // (one lane holds no pair)
// The sum of a vector's 128-bit blocks (pairs of lanes): one reduction for two sums whose
// lanes were interleaved.
template <class D>
HWY_INLINE auto SumPairs(D d, hn::Vec<D> v) {
  if constexpr (hn::MaxLanes(d) <= 2) {
    return v;
  } else {
    const hn::Half<D> dh;
    return SumPairs(dh, hn::Add(hn::LowerHalf(dh, v), hn::UpperHalf(dh, v)));
  }
}

// The power form of the lobes (degree kDegree <= kMaxPowerDegree): per step, one term per lane
// by Horner's rule in u, its value added to f's and its magnitude to the sum of |c_i Y_i|, even
// and odd steps apart so that t and |t| multiply once.
template <int kDegree, class D>
HWY_INLINE LobesFG PowerLobesIn(D d, bool hemisphere, const double* HWY_RESTRICT lobes, double x,
                                double y, double z) {
  using V = hn::Vec<D>;
  PowerArguments<D> a(d, hemisphere, x, y, z);
  V sum_f = hn::Zero(d), sum_abs = hn::Zero(d);
  ForEachPowerVector<kDegree>(
      d, a, lobes, PowerStepRows, [&](const double* rows, int /*top*/, int own, V power) {
        V fe, fo, ae, ao;
        PowerTerms(d, rows, own, a.u, fe, fo, ae, ao);
        sum_f = hn::MulAdd(hn::MulAdd(a.t, fo, fe), power, sum_f);
        sum_abs = hn::MulAdd(hn::MulAdd(a.abs_t, ao, ae), hn::Abs(power), sum_abs);
      });
  const auto pair = SumPairs(
      d, hn::Add(hn::InterleaveLower(d, sum_f, sum_abs), hn::InterleaveUpper(d, sum_f, sum_abs)));
  const double vf = hn::GetLane(pair),
               va = hn::GetLane(hn::Reverse2(hn::DFromV<decltype(pair)>(), pair));
  return {vf, LobesGFromSums(vf, va)};
}

#endif  // HWY_TARGET != HWY_SCALAR

template <int kDegree>
HWY_INLINE LobesFG PowerLobes(bool hemisphere, const double* HWY_RESTRICT lobes, double x, double y,
                              double z) {
  const PowerTag<kDegree> d;
  if constexpr (HWY_TARGET == HWY_SCALAR) {
    return EvalOrderLobesScalar(hemisphere, kDegree, lobes, x, y, z);
  } else {
    return PowerLobesIn<kDegree>(d, hemisphere, lobes, x, y, z);
  }
}

// The power form up to kMaxPowerDegree, then the recurrence in vectors of four orders up to
// degree 8 (measured: basis_bench BM_OrderLobes; each runs only the steps of its lowest order,
// where eight would run the lowest of eight) and eight above. kMax bounds the degree for the
// compiler, which then unrolls the short loops.
HWY_INLINE LobesFG EvalOrderLobesImpl(bool hemisphere, int degree, const double* HWY_RESTRICT lobes,
                                      double x, double y, double z) {
  const hn::CappedTag<double, 4> four;
  const hn::CappedTag<double, kSeriesLanes> eight;
  if (degree <= kMaxPowerDegree) {
    return WithPowerDegree(
        degree, [&](auto k) { return PowerLobes<decltype(k)::value>(hemisphere, lobes, x, y, z); });
  }
  if (degree <= 8) return OrderLobesIn<8>(four, hemisphere, degree, lobes, x, y, z);
  return OrderLobesIn<kMaxSeriesDegree>(eight, hemisphere, degree, lobes, x, y, z);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_SERIES_INL_H_
