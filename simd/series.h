// f = sum_i c_i Y_i at one direction, for the one-direction pdf and value of a density: per
// order m, the sums over l of c_l^{+-m} Q_l^m(t) (recurrence.h) as Chebyshev series in t,
// built once per coefficient vector, so that a direction costs one Clenshaw recurrence per
// order, with no recurrence constants, square roots or divisions (on the sphere).
//
// f(w) = sum_m C_m(t) Re(w^m) + S_m(t) Im(w^m), w = x + i y (the hemisphere's scaled as
// recurrence.h says), C_m and S_m of degree L - m in t, stored as Chebyshev coefficients.
// Series j = 2m is C_m and j = 2m + 1 is S_m (S_0 = 0), eight series to a block, so block b
// holds orders 4b .. 4b + 3 and has degree L - 4b; its rows run from the top coefficient down
// to T_0, eight values (one per series) each, as Clenshaw's recurrence reads them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "shs/export.h"
#include "simd/targets.h"

namespace shs::simd {

// Up to this degree the series are as accurate as the recurrence (at L = 16, 2e-14 of
// sum_i |c_i Y_i|; the Chebyshev coefficients of Q_l^m / sin^m grow with m, and at L = 32 the
// error is 1e-11).
inline constexpr int kMaxSeriesDegree = 16;
inline constexpr size_t kSeriesLanes = 8;

// The number of doubles MakeOrderSeries writes for `degree` (<= kMaxSeriesDegree).
SHS_INTERNAL size_t OrderSeriesSize(int degree);

// The series of coefficients `coeffs` ((degree + 1)^2 finite values), the hemisphere's
// sqrt(2) included, into `series` (OrderSeriesSize(degree) values). O(L^3), in plain C++.
SHS_INTERNAL void MakeOrderSeries(bool hemisphere, int degree, const double* coeffs,
                                  double* series);

// f at one finite unit direction from MakeOrderSeries' series.
//   Lanes: double.
//   Error: within 4e-16 (L + 1) of sum_m |C_m Re(w^m)| + |S_m Im(w^m)| of
//          EvalOrderSeriesScalar, and, with the series' own error, within 2e-14 of
//          sum_i |c_i Y_i| of EvalDensityOne, degree <= kMaxSeriesDegree, on every target.
//   Range: as EvalBasis; z is clamped to [-1, 1] ([0, 1] on the hemisphere).
SHS_INTERNAL double EvalOrderSeries(bool hemisphere, int degree, const double* series, double x,
                                    double y, double z);

// EvalOrderSeries of the target dispatch picks now, for callers that keep it (a call through it
// skips the per-call dispatch).
using OrderSeriesFunction = double (*)(bool, int, const double*, double, double, double);
SHS_INTERNAL OrderSeriesFunction DispatchedOrderSeries();

// The scalar twin: the same series, one at a time, in plain C++.
SHS_INTERNAL double EvalOrderSeriesScalar(bool hemisphere, int degree, const double* series,
                                          double x, double y, double z,
                                          Rounding rounding = Rounding::kSeparate);

// The signed lobes' pair at one direction, f and g = max(sum_i max(c_i Y_i, 0), f+), by lanes
// over orders as EvalDensityOne, from a layout built once per coefficient vector: per block of
// eight orders m = 8b + i and step k (l = m + k), rows of the recurrence's multipliers and the
// coefficients c and |c| (the hemisphere's sqrt(2) included), so that a step is contiguous
// loads and five multiply-adds, and g = (f + sum_i |c_i Y_i|) / 2.
SHS_INTERNAL size_t OrderLobesSize(int degree);
SHS_INTERNAL void MakeOrderLobes(bool hemisphere, int degree, const double* coeffs, double* lobes);
//   Lanes: double.
//   Error: within 2e-14 of sum_i |c_i Y_i| of EvalDensityOne's f and g, degree <=
//          kMaxSeriesDegree, on every target; g >= max(f, 0) exactly.
//   Range: as EvalOrderSeries.
SHS_INTERNAL void EvalOrderLobes(bool hemisphere, int degree, const double* lobes, double x,
                                 double y, double z, double* f, double* g);
using OrderLobesFunction = void (*)(bool, int, const double*, double, double, double, double*,
                                    double*);
SHS_INTERNAL OrderLobesFunction DispatchedOrderLobes();
SHS_INTERNAL void EvalOrderLobesScalar(bool hemisphere, int degree, const double* lobes, double x,
                                       double y, double z, double* f, double* g,
                                       Rounding rounding = Rounding::kSeparate);

// Below degree 3 a direction has at most nine terms, fewer operations than a call into a
// dispatched kernel costs: f and the lobes' g are summed inline from ten constants, each term a
// product of its coefficient's constant and a monomial of (t, w):
//   k0 | k1 t, k2 Re w, k3 Im w | k4 t^2 + k5, k6 t Re w, k7 t Im w, k8 Re w^2, k9 Im w^2.
inline constexpr int kMaxLowDegree = 2;
inline constexpr size_t kLowDegreeSize = 10;
SHS_INTERNAL void MakeLowDegree(bool hemisphere, int degree, const double* coeffs, double* k);

// t and w = x + i y of a direction (the hemisphere's scaled, recurrence.h), z clamped.
inline void SeriesArguments(bool hemisphere, double x, double y, double z, double& t, double& wr,
                            double& wi) {
  if (hemisphere) {
    const double zc = std::clamp(z, 0.0, 1.0), s = std::sqrt(4 * zc / (1 + zc));
    t = 2 * zc - 1, wr = x * s, wi = y * s;
  } else {
    t = std::clamp(z, -1.0, 1.0), wr = x, wi = y;
  }
}

// f, and where g is not null the lobes' g, at degree <= kMaxLowDegree from MakeLowDegree's k.
//   Error: within 1e-15 of sum_i |c_i Y_i| of EvalDensityOne's, g >= max(f, 0) exactly.
inline double EvalLowDegree(bool hemisphere, int degree, const double* k, double x, double y,
                            double z, double* g) {
  double t, wr, wi;
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
  const auto plus = [](double v) { return std::max(v, 0.0); };
  double f = k[0], positive = plus(k[0]);
  if (degree >= 1) {
    const double a = k[1] * t, b = k[2] * wr, c = k[3] * wi;
    f += (a + b) + c;
    positive += (plus(a) + plus(b)) + plus(c);
  }
  if (degree >= 2) {
    const double a = k[4] * (t * t) + k[5], b = k[6] * (t * wr), c = k[7] * (t * wi);
    const double d = k[8] * (wr * wr - wi * wi), e = k[9] * (2 * wr * wi);
    f += ((a + b) + (c + d)) + e;
    positive += ((plus(a) + plus(b)) + (plus(c) + plus(d))) + plus(e);
  }
  if (g != nullptr) *g = std::max(positive, plus(f));
  return f;
}

}  // namespace shs::simd
