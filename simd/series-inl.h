// Per-target code for series.h; included once per Highway target by series.cpp. Lanes over the
// series of a block: each vector runs Clenshaw's recurrence for its series together, and meets
// its lanes' Re(w^m) (even lanes) and Im(w^m) (odd lanes) once.

#if defined(SHS_SIMD_SERIES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHS_SIMD_SERIES_INL_H_
#undef SHS_SIMD_SERIES_INL_H_
#else
#define SHS_SIMD_SERIES_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "hwy/highway.h"
#include "simd/series.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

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
    const V nr = hn::MulSub(pr, br, hn::Mul(pi, bi)), ni = hn::MulAdd(pr, bi, hn::Mul(pi, br));
    pr = hn::IfThenElse(use, nr, pr);
    pi = hn::IfThenElse(use, ni, pi);
    const V sr = hn::MulSub(br, br, hn::Mul(bi, bi));
    bi = hn::Mul(hn::Add(br, br), bi);
    br = sr;
  }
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
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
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
      const V nr = hn::MulSub(pr, br, hn::Mul(pi, bi));
      pi = hn::MulAdd(pr, bi, hn::Mul(pi, br));
      pr = nr;
    }
    block += (top + 1) * kSeriesLanes;
  }
  return hn::GetLane(hn::SumOfLanes(d, acc));
}

// Vectors no wider than the orders: at low degree a narrow one has the shorter reduction. kMax
// bounds the degree for the compiler, which then unrolls the short loops of low degrees.
HWY_INLINE double EvalOrderSeriesImpl(bool hemisphere, int degree,
                                      const double* HWY_RESTRICT series, double x, double y,
                                      double z) {
  const hn::CappedTag<double, 2> two;
  const hn::CappedTag<double, 4> four;
  const hn::CappedTag<double, kSeriesLanes> eight;
  if (degree == 0) return OrderSeriesIn<0>(two, hemisphere, degree, series, x, y, z);
  if (degree <= 3) return OrderSeriesIn<3>(four, hemisphere, degree, series, x, y, z);
  if (degree <= 8) return OrderSeriesIn<8>(eight, hemisphere, degree, series, x, y, z);
  return OrderSeriesIn<kMaxSeriesDegree>(eight, hemisphere, degree, series, x, y, z);
}

template <int kMax, class D>
HWY_INLINE void OrderLobesIn(D d, bool hemisphere, int given, const double* HWY_RESTRICT lobes,
                             double x, double y, double z, double* f, double* g) {
  using V = hn::Vec<D>;
  const int degree = std::min(given, kMax);
  const size_t lanes = hn::Lanes(d);
  double t, wr, wi;
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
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
      const V nr = hn::MulSub(pr, br, hn::Mul(pi, bi));
      pi = hn::MulAdd(pr, bi, hn::Mul(pi, br));
      pr = nr;
    }
    block += steps * kRow;
  }
  const double vf = hn::GetLane(hn::SumOfLanes(d, sum_f));
  const double va = hn::GetLane(hn::SumOfLanes(d, sum_abs));
  *f = vf;
  *g = std::max(0.5 * (vf + va), std::max(vf, 0.0));
}

// Vectors of four orders up to degree 8 (measured: basis_bench BM_OrderLobes): each runs only
// the steps of its lowest order, where eight would run the lowest of eight. kMax bounds the
// degree for the compiler, which then unrolls the short loops of low degrees.
HWY_INLINE void EvalOrderLobesImpl(bool hemisphere, int degree, const double* HWY_RESTRICT lobes,
                                   double x, double y, double z, double* f, double* g) {
  const hn::CappedTag<double, 2> two;
  const hn::CappedTag<double, 4> four;
  const hn::CappedTag<double, kSeriesLanes> eight;
  if (degree <= 1) {
    OrderLobesIn<1>(two, hemisphere, degree, lobes, x, y, z, f, g);
  } else if (degree <= 3) {
    OrderLobesIn<3>(four, hemisphere, degree, lobes, x, y, z, f, g);
  } else if (degree <= 8) {
    OrderLobesIn<8>(four, hemisphere, degree, lobes, x, y, z, f, g);
  } else {
    OrderLobesIn<kMaxSeriesDegree>(eight, hemisphere, degree, lobes, x, y, z, f, g);
  }
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // SHS_SIMD_SERIES_INL_H_
