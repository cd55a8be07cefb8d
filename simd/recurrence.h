// Coefficients of the Cartesian recurrence for real SH, shared by the SIMD routines and their
// scalar twins so that both round the same constants.
//
// For band l and order m >= 0, Y_l^{+-m}(w) = Q_l^m(z) * {Re, Im}((x + i y)^m), where the
// polynomial Q_l^m = P_l^m / sin^m(theta), fully normalized (4 pi, no Condon-Shortley phase,
// and the sqrt(2) of m > 0 folded in), obeys, for l >= m + 1,
//   Q_l^m = a_l^m * t * Q_{l-1}^m - (a_l^m b_l^m) * Q_{l-2}^m,   t = z,
// starting from the constant Q_m^m. The hemispherical basis uses the same polynomials at
// t = 2z - 1, times sqrt(2), with (x + i y) scaled by sqrt(4z / (1 + z)) (see basis-inl.h).
#pragma once

#include <cstddef>

#include "shs/basis.h"
#include "shs/export.h"

namespace shs::simd {

// The degrees the Cartesian recurrence represents without overflow: shs::kMaxDegree<T>
// (shs/basis.h), the largest |Q_l^m| reaching 1e26 at L = 128 and 1e208 at L = 1000.
using shs::kMaxDegree;

// Index of (l, m), m >= 0, in triangular order: independent of the degree of the table.
constexpr size_t TriangleIndex(int l, int m) {
  return static_cast<size_t>(l) * (l + 1) / 2 + static_cast<size_t>(m);
}

// Per (l, m): `a` is the multiplier of t * Q_{l-1} (for l = m it is the start value Q_m^m),
// `ab` the multiplier of Q_{l-2} (zero for l <= m + 1). Per l: `pole`, the zonal value at the
// pole, Q_l^0(1) = sqrt((2l+1) / 4 pi), correctly rounded.
//
// The unit-lag form, for m >= 1: Q_l^m = kappa_l^m Q~_l^m with kappa = 1 at l = m, m + 1 and
// kappa_l = ab_l kappa_{l-2} after, so that Q~_l = ua_l t Q~_{l-1} - Q~_{l-2}, ua_l = a_l
// kappa_{l-1} / kappa_l (ua = a where kappa = 1). One multiply and one multiply-add a step;
// kappa, folded into the coefficients once per density, stays in [0.39, 1] up to L = 128.
template <typename T>
struct Recurrence {
  const T* a;
  const T* ab;
  const T* pole;
  const T* ua;
  const T* kappa;
};

// Tables covering at least `degree` (<= kMaxDegree<T>); built once, immutable, thread-safe.
template <typename T>
SHS_INTERNAL Recurrence<T> RecurrenceFor(int degree);

}  // namespace shs::simd
