// f = sum_i c_i Y_i at one direction, for the one-direction pdf and value of a density: per
// order m, the sums over l of c_l^{+-m} Q_l^m(t) (recurrence.h), built once per coefficient
// vector, so that a direction costs a few short polynomial evaluations per order, with no
// recurrence constants, square roots or divisions (on the sphere).
//
// f(w) = sum_m C_m(t) Re(w^m) + S_m(t) Im(w^m), w = x + i y (the hemisphere's scaled as
// recurrence.h says), C_m and S_m of degree L - m in t. Series j = 2m is C_m and j = 2m + 1 is
// S_m (S_0 = 0), eight series to a block, so block b holds orders 4b .. 4b + 3 and has degree
// L - 4b; it holds L - 4b + 1 rows of eight values (one per series), in one of two forms:
//   - up to kMaxPowerDegree, the power form C_m = E(u) + t O(u), u = t^2 (Q_l^m has the parity
//     of l - m): rows E_{top/2} .. E_0, then O_{(top-1)/2} .. O_0, as Horner's rule reads them;
//   - above, Chebyshev series in t, rows from the top coefficient down to T_0, as Clenshaw's
//     recurrence reads them.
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
// Up to this degree both tables hold the power form: two short Horner chains in u in place of
// one recurrence of L steps. The sum of |power coefficients| of Q_l^m, over its largest value,
// is 41 at L = 6 and grows about 2.2x a degree (208 at L = 8): the measured error at L <= 6 is
// 8e-16 of sum_i |c_i Y_i|, as the recurrence's.
inline constexpr int kMaxPowerDegree = 6;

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

// The entry of EvalOrderSeries for `degree` of the target dispatch picks now, for callers that
// keep it: a call through it skips the per-call dispatch, and up to kMaxPowerDegree the
// degree's own code (the degree argument is then ignored).
using OrderSeriesFunction = double (*)(bool, int, const double*, double, double, double);
SHS_INTERNAL OrderSeriesFunction DispatchedOrderSeries(int degree);

// The scalar twin: the same series, one at a time, in plain C++.
SHS_INTERNAL double EvalOrderSeriesScalar(bool hemisphere, int degree, const double* series,
                                          double x, double y, double z,
                                          Rounding rounding = Rounding::kSeparate);

// The signed lobes' pair at one direction, f and g = max(sum_i max(c_i Y_i, 0), f+), with
// g = (f + sum_i |c_i Y_i|) / 2, from a layout built once per coefficient vector (the
// hemisphere's sqrt(2) included):
//   - up to kMaxPowerDegree, the series' blocks of four orders, and per step k (l = m + k) the
//     term c Q_l^m / t^(k mod 2) as a polynomial in u, k / 2 + 1 rows from its top power down:
//     each term is its own short Horner chain, added to f and its magnitude to the sum;
//   - above, by lanes over orders as EvalDensityOne: per block of eight orders m = 8b + i and
//     step k, rows of the recurrence's multipliers and the coefficients c and |c|, so that a
//     step is contiguous loads and five multiply-adds.
SHS_INTERNAL size_t OrderLobesSize(int degree);
SHS_INTERNAL void MakeOrderLobes(bool hemisphere, int degree, const double* coeffs, double* lobes);

// The rows of a power-form lobes block of degree `top`: k / 2 + 1 for each step k = 0 .. top,
// that is (n + 1)^2 for top = 2n and n (n + 1) for top = 2n - 1 (0 for top = -1).
constexpr size_t PowerStepRows(int top) {
  const auto n = static_cast<size_t>((top + 1) / 2);
  return top % 2 == 0 ? (n + 1) * (n + 1) : n * (n + 1);
}

// Returned in two registers, not through memory: a store and a load fewer on a pdf's path.
struct LobesFG {
  double f, g;
};

// The lobes' g from f and m = sum_i |c_i Y_i|: max((f + m) / 2, f+) as (f + max(m, |f|)) / 2,
// the same value with no branch on f's sign.
inline double LobesGFromSums(double f, double m) { return 0.5 * (f + std::max(m, std::fabs(f))); }

// The signed lobes' pair at a direction from MakeOrderLobes' layout.
//   Lanes: double.
//   Error: within 2e-14 of sum_i |c_i Y_i| of EvalDensityOne's f and g, degree <=
//          kMaxSeriesDegree, on every target; g >= max(f, 0) exactly.
//   Range: as EvalOrderSeries.
SHS_INTERNAL LobesFG EvalOrderLobes(bool hemisphere, int degree, const double* lobes, double x,
                                    double y, double z);
// As DispatchedOrderSeries.
using OrderLobesFunction = LobesFG (*)(bool, int, const double*, double, double, double);
SHS_INTERNAL OrderLobesFunction DispatchedOrderLobes(int degree);
SHS_INTERNAL LobesFG EvalOrderLobesScalar(bool hemisphere, int degree, const double* lobes,
                                          double x, double y, double z,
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
//   Range: as EvalOrderSeries, and |terms| below DBL_MAX / 2 (a density's coefficients are
//          scaled to [1, 2)).
inline double EvalLowDegree(bool hemisphere, int degree, const double* k, double x, double y,
                            double z, double* g) {
  double t, wr, wi;
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
  // Twice max(v, 0), exactly and without a branch on v's sign (which the terms of a density
  // with negative lobes would mispredict): v + |v|, for |v| below DBL_MAX / 2.
  const auto twice_plus = [](double v) { return v + std::fabs(v); };
  double f = k[0], twice = twice_plus(k[0]);
  if (degree >= 1) {
    const double a = k[1] * t, b = k[2] * wr, c = k[3] * wi;
    f += (a + b) + c;
    twice += (twice_plus(a) + twice_plus(b)) + twice_plus(c);
  }
  if (degree >= 2) {
    const double a = k[4] * (t * t) + k[5], b = k[6] * (t * wr), c = k[7] * (t * wi);
    const double d = k[8] * (wr * wr - wi * wi), e = k[9] * (2 * wr * wi);
    f += ((a + b) + (c + d)) + e;
    twice += ((twice_plus(a) + twice_plus(b)) + (twice_plus(c) + twice_plus(d))) + twice_plus(e);
  }
  if (g != nullptr) *g = 0.5 * std::max(twice, twice_plus(f));
  return f;
}

}  // namespace shs::simd
