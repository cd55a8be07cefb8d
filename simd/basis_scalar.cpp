// Scalar twins of the basis routines: the recurrence of basis-inl.h, one direction at a time.
// Kept line for line parallel to VisitBasis, operation for operation, so that with the
// target's rounding a twin reproduces its SIMD routine exactly and any difference is a bug.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "simd/basis.h"
#include "simd/recurrence.h"

namespace shs::simd {
namespace {

// a * b - c and a * b + c, rounded as the SIMD MulSub / MulAdd of a target with or without
// native FMA.
template <bool kFused, typename T>
T MulSub(T a, T b, T c) {
  if constexpr (kFused) return std::fma(a, b, -c);
  return a * b - c;
}
template <bool kFused, typename T>
T MulAdd(T a, T b, T c) {
  if constexpr (kFused) return std::fma(a, b, c);
  return a * b + c;
}

// TimesW: (pr + i pi) (wr + i wi), the next power of w.
template <bool kFused, typename T>
void TimesW(T pr, T pi, T wr, T wi, T& out_r, T& out_i) {
  out_r = MulSub<kFused>(pr, wr, pi * wi);
  out_i = MulAdd<kFused>(pr, wi, pi * wr);
}

// PrepareDirections and the hemisphere's scale, for one direction.
template <bool kFused, typename T>
void PrepareDirection(bool hemisphere, T x, T y, T z, T& sign, T& u, T& wr, T& wi, T& scale) {
  const T rho2 = MulAdd<kFused>(x, x, y * y);
  scale = 1;
  if (hemisphere) {
    const T zc = std::clamp(z, T{0}, T{1});
    sign = zc < T(0.5) ? T{-1} : T{1};
    u = zc < T(0.5)    ? 2 * zc
        : zc < T(0.75) ? MulSub<kFused>(-T{2}, zc, -T{2})
                       : 2 * rho2 / (1 + zc);
    const T s = std::sqrt(4 * zc / (1 + zc));
    wr = x * s;
    wi = y * s;
    scale = std::numbers::sqrt2_v<T>;
  } else {
    const T az = std::fabs(z);
    sign = z < 0 ? T{-1} : T{1};
    u = az > T(0.5) ? rho2 / (1 + az) : 1 - az;
    wr = x;
    wi = y;
  }
}

// VisitZonal's deviation form: emit(i, Y_i) for i = l (l + 1), l = 0 .. degree.
template <bool kFused, typename T, class Emit>
void VisitZonalScalar(int degree, const Recurrence<T>& rec, T scale, T sign, T u, Emit&& emit) {
  T v1 = rec.pole[0] * scale, e1 = 0, e2 = 0, parity = 1;
  emit(size_t{0}, v1);
  size_t tri = 0;
  for (int l = 1; l <= degree; ++l) {
    tri += static_cast<size_t>(l);
    const T e = MulSub<kFused>(rec.a[tri], MulAdd<kFused>(u, v1, e1), rec.ab[tri] * e2);
    e2 = e1;
    e1 = e;
    v1 = rec.pole[l] * scale - e;
    parity *= sign;
    emit(2 * tri, parity * v1);  // TriangleIndex(l, 0) = l (l + 1) / 2
  }
}

template <bool kFused, typename T, class EmitCos, class EmitSin>
void VisitBasisScalar(bool hemisphere, int degree, T x, T y, T z, EmitCos&& emit_cos,
                      EmitSin&& emit_sin) {
  const Recurrence<T> rec = RecurrenceFor<T>(degree);
  T sign, u, wr, wi, scale;
  PrepareDirection<kFused>(hemisphere, x, y, z, sign, u, wr, wi, scale);
  // q_l = a t q_{l-1} - ab q_{l-2} with t q = sign (q - u q), as RecurrenceStep.
  const auto step = [&](size_t tri, T q1, T q2) {
    return MulSub<kFused>(rec.a[tri] * sign, MulSub<kFused>(-u, q1, -q1), rec.ab[tri] * q2);
  };
  VisitZonalScalar<kFused>(degree, rec, scale, sign, u, emit_cos);
  const auto emit_pair = [&](size_t center, size_t m, T q, T pr, T pi) {
    emit_cos(center + m, q * pr);
    emit_sin(center - m, q * pi);
  };
  T pr = wr, pi = wi;
  for (int m = 1; m <= degree; m += 2) {
    const size_t um = static_cast<size_t>(m);
    T pr_next, pi_next;
    TimesW<kFused>(pr, pi, wr, wi, pr_next, pi_next);
    size_t tri = TriangleIndex(m, m);
    size_t center = um * (um + 1);
    T q1 = rec.a[tri] * scale, q2 = 0;
    emit_pair(center, um, q1, pr, pi);
    T r1 = 0, r2 = 0;
    if (m + 1 <= degree) {
      tri += um + 1;
      center += 2 * (um + 1);
      const T q = step(tri, q1, q2);
      q2 = q1;
      q1 = q;
      emit_pair(center, um, q, pr, pi);
      r1 = rec.a[tri + 1] * scale;
      emit_pair(center, um + 1, r1, pr_next, pi_next);
    }
    for (int l = m + 2; l <= degree; ++l) {
      tri += static_cast<size_t>(l);
      center += 2 * static_cast<size_t>(l);
      const T q = step(tri, q1, q2);
      const T r = step(tri + 1, r1, r2);
      q2 = q1;
      q1 = q;
      r2 = r1;
      r1 = r;
      emit_pair(center, um, q, pr, pi);
      emit_pair(center, um + 1, r, pr_next, pi_next);
    }
    TimesW<kFused>(pr_next, pi_next, wr, wi, pr, pi);
  }
}

template <bool kFused, typename T>
void DensityProposalScalar(bool hemisphere, int degree, const T* coeffs, T x, T y, T z, T* f,
                           T* g) {
  T f_cos = 0, f_sin = 0, g_cos = 0, g_sin = 0;
  const auto add_cos = [&](size_t i, T v) {
    const T term = coeffs[i] * v;
    f_cos += term;
    g_cos += std::max(term, T{0});
  };
  const auto add_sin = [&](size_t i, T v) {
    const T term = coeffs[i] * v;
    f_sin += term;
    g_sin += std::max(term, T{0});
  };
  VisitBasisScalar<kFused>(hemisphere, degree, x, y, z, add_cos, add_sin);
  *f = f_cos + f_sin;
  *g = std::max(g_cos + g_sin, std::max(*f, T{0}));
}

// DensityOnly of basis-inl.h: the zonal column, then column pairs in the unit-lag form.
template <bool kFused, typename T>
void DensityScalar(bool hemisphere, int degree, const T* columns, T x, T y, T z, T* f) {
  const Recurrence<T> rec = RecurrenceFor<T>(degree);
  const T* cc = columns;
  const T* cs = columns + DensityColumnsSize(degree) / 2;
  T sign, u, wr, wi, scale;
  PrepareDirection<kFused>(hemisphere, x, y, z, sign, u, wr, wi, scale);
  const T t = sign * (1 - u);
  T f_cos = 0, f_sin = 0;
  VisitZonalScalar<kFused>(degree, rec, scale, sign, u,
                           [&](size_t i, T v) { f_cos = MulAdd<kFused>(cc[i / 2], v, f_cos); });
  const auto step = [&](size_t tri, T q1, T q2) { return MulSub<kFused>(rec.ua[tri] * t, q1, q2); };
  T pr = wr, pi = wi;
  for (int m = 1; m <= degree; m += 2) {
    const size_t um = static_cast<size_t>(m);
    T pr_next, pi_next;
    TimesW<kFused>(pr, pi, wr, wi, pr_next, pi_next);
    size_t tri = TriangleIndex(m, m);
    T q1 = rec.ua[tri] * scale, q2 = 0;
    T qc = cc[tri] * q1, qs = cs[tri] * q1;
    T r1 = 0, r2 = 0, rc = 0, rs = 0;
    if (m + 1 <= degree) {
      tri += um + 1;
      const T q = step(tri, q1, q2);
      q2 = q1;
      q1 = q;
      qc = MulAdd<kFused>(cc[tri], q, qc);
      qs = MulAdd<kFused>(cs[tri], q, qs);
      r1 = rec.ua[tri + 1] * scale;
      rc = cc[tri + 1] * r1;
      rs = cs[tri + 1] * r1;
    }
    for (int l = m + 2; l <= degree; ++l) {
      tri += static_cast<size_t>(l);
      const T q = step(tri, q1, q2);
      const T r = step(tri + 1, r1, r2);
      q2 = q1;
      q1 = q;
      r2 = r1;
      r1 = r;
      qc = MulAdd<kFused>(cc[tri], q, qc);
      qs = MulAdd<kFused>(cs[tri], q, qs);
      rc = MulAdd<kFused>(cc[tri + 1], r, rc);
      rs = MulAdd<kFused>(cs[tri + 1], r, rs);
    }
    f_cos = MulAdd<kFused>(qc, pr, f_cos);
    f_sin = MulAdd<kFused>(qs, pi, f_sin);
    f_cos = MulAdd<kFused>(rc, pr_next, f_cos);
    f_sin = MulAdd<kFused>(rs, pi_next, f_sin);
    TimesW<kFused>(pr_next, pi_next, wr, wi, pr, pi);
  }
  *f = f_cos + f_sin;
}

template <bool kFused, typename T>
void DensityMixtureScalar(bool hemisphere, int degree, const T* coeffs, const T* proposal, T x, T y,
                          T z, T* f, T* g) {
  T f_cos = 0, f_sin = 0, g_cos = 0, g_sin = 0;
  const auto add_cos = [&](size_t i, T v) {
    f_cos = MulAdd<kFused>(coeffs[i], v, f_cos);
    g_cos = MulAdd<kFused>(proposal[i], v, g_cos);
  };
  const auto add_sin = [&](size_t i, T v) {
    f_sin = MulAdd<kFused>(coeffs[i], v, f_sin);
    g_sin = MulAdd<kFused>(proposal[i], v, g_sin);
  };
  VisitBasisScalar<kFused>(hemisphere, degree, x, y, z, add_cos, add_sin);
  *f = f_cos + f_sin;
  *g = std::max(g_cos + g_sin, std::max(*f, T{0}));
}

}  // namespace

template <typename T>
void EvalBasisScalar(bool hemisphere, int degree, T x, T y, T z, T* out, size_t stride,
                     Rounding rounding) {
  const auto store = [&](size_t i, T v) { out[i * stride] = v; };
  if (rounding == Rounding::kFused) {
    VisitBasisScalar<true>(hemisphere, degree, x, y, z, store, store);
  } else {
    VisitBasisScalar<false>(hemisphere, degree, x, y, z, store, store);
  }
}

template <typename T>
void EvalDensityProposalScalar(bool hemisphere, int degree, const T* coeffs, T x, T y, T z, T* f,
                               T* g, Rounding rounding) {
  if (rounding == Rounding::kFused) {
    DensityProposalScalar<true>(hemisphere, degree, coeffs, x, y, z, f, g);
  } else {
    DensityProposalScalar<false>(hemisphere, degree, coeffs, x, y, z, f, g);
  }
}

template <typename T>
void EvalDensityScalar(bool hemisphere, int degree, const T* columns, T x, T y, T z, T* f,
                       Rounding rounding) {
  if (rounding == Rounding::kFused) {
    DensityScalar<true>(hemisphere, degree, columns, x, y, z, f);
  } else {
    DensityScalar<false>(hemisphere, degree, columns, x, y, z, f);
  }
}

template <typename T>
void EvalDensityMixtureScalar(bool hemisphere, int degree, const T* coeffs, const T* proposal, T x,
                              T y, T z, T* f, T* g, Rounding rounding) {
  if (rounding == Rounding::kFused) {
    DensityMixtureScalar<true>(hemisphere, degree, coeffs, proposal, x, y, z, f, g);
  } else {
    DensityMixtureScalar<false>(hemisphere, degree, coeffs, proposal, x, y, z, f, g);
  }
}

template void EvalBasisScalar<float>(bool, int, float, float, float, float*, size_t, Rounding);
template void EvalBasisScalar<double>(bool, int, double, double, double, double*, size_t, Rounding);
template void EvalDensityScalar<float>(bool, int, const float*, float, float, float, float*,
                                       Rounding);
template void EvalDensityScalar<double>(bool, int, const double*, double, double, double, double*,
                                        Rounding);
template void EvalDensityProposalScalar<float>(bool, int, const float*, float, float, float, float*,
                                               float*, Rounding);
template void EvalDensityProposalScalar<double>(bool, int, const double*, double, double, double,
                                                double*, double*, Rounding);
template void EvalDensityMixtureScalar<float>(bool, int, const float*, const float*, float, float,
                                              float, float*, float*, Rounding);
template void EvalDensityMixtureScalar<double>(bool, int, const double*, const double*, double,
                                               double, double, double*, double*, Rounding);

}  // namespace shs::simd
