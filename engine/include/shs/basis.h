// Real spherical harmonics (SH) and hemispherical harmonics (HSH): conventions, a double /
// long-double reference, and fast float / double evaluation, one direction or SIMD batches.
//
// Conventions (engine/DESIGN.md section 1): a direction is w = (sin t cos p, sin t sin p, cos t),
// unit length, z up. A coefficient vector of degree L has (L+1)^2 entries, index i = l(l+1) + m for
// 0 <= l <= L, -l <= m <= l. Real SH are orthonormal over the sphere, without the
// Condon-Shortley phase, so Y_1^{-1} = c y, Y_1^0 = c z, Y_1^1 = c x with c = sqrt(3 / 4 pi).
// HSH (Gautron et al. 2004) are orthonormal over z >= 0: the SH formulas at cos t' = 2z - 1,
// normalized by 2 pi instead of 4 pi. Below the horizon an HSH evaluates as on the rim.
//
// Accuracy is measured against band scale: an error e in Y_l^m is reported as
// e / sqrt((2l+1) / area), area = 4 pi (SH) or 2 pi (HSH), the RMS value of the band.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "shs/export.h"

namespace shs {

enum class Domain : uint8_t { kSphere = 0, kHemisphere = 1 };

SHS_API const char* DomainName(Domain domain);  // "sphere" or "hemisphere"
SHS_API double DomainArea(Domain domain);       // 4 pi or 2 pi steradians

template <typename T>
struct Vector3 {
  T x = 0, y = 0, z = 0;
};
using Vector3f = Vector3<float>;
using Vector3d = Vector3<double>;

constexpr int BasisCount(int degree) { return (degree + 1) * (degree + 1); }
constexpr int BasisIndex(int l, int m) { return l * (l + 1) + m; }
// The band l and the order m of index i >= 0: the inverses of BasisIndex.
inline int BasisDegree(int i) {
  int l = static_cast<int>(std::sqrt(static_cast<double>(i)));
  while (l * l > i) --l;  // rounding, never at the sizes used, but cheap to rule out
  while ((l + 1) * (l + 1) <= i) ++l;
  return l;
}
inline int BasisOrder(int i) {
  const int l = BasisDegree(i);
  return i - l * (l + 1);
}

// Largest degree each evaluator accepts. Float and double are limited by the range of the
// Cartesian recurrence (its polynomials reach 1e26 at L = 128 and 1e208 at L = 1000); how
// accurate float still is at a given degree is printed by `shs report`.
template <typename T>
inline constexpr int kMaxDegree = sizeof(T) == 4 ? 128 : 1000;

// Unit-length tolerance on |w|^2 - 1 that the batch evaluators enforce.
template <typename T>
inline constexpr T kUnitTolerance = sizeof(T) == 4 ? T(1e-5) : T(1e-9);

// Reference: all (degree+1)^2 values at (theta, phi), T = double or long double, by the
// fully normalized associated Legendre recurrence in polar form (no factorial is ever
// formed; sectoral terms carry an extended exponent so that nothing underflows before the
// recurrence in l can bring it back). Degree up to kMaxDegree<double>. Slow; for tests,
// tables and accuracy reports.
template <typename T>
SHS_API void EvalBasisReference(Domain domain, int degree, T theta, T phi, std::span<T> out);
template <typename T>
SHS_API void EvalBasisReference(Domain domain, int degree, const Vector3<T>& w, std::span<T> out);

// Fast scalar evaluation at one direction, T = float or double (the scalar twin of the SIMD
// kernels: a Cartesian recurrence, polynomials in z times (x + i y)^m).
template <typename T>
SHS_API void EvalBasis(Domain domain, int degree, const Vector3<T>& w, std::span<T> out);

// A batch of directions, structure-of-arrays: direction k is (x[k], y[k], z[k]).
template <typename T>
struct DirectionBatch {
  std::span<const T> x, y, z;
  size_t size() const { return x.size(); }
};

// SIMD (Highway, dispatched to the best target of this CPU): out[i * stride + k] = Y_i(w_k)
// for the n = w.size() directions, stride >= n (default n). A stride that is a multiple of
// 1 KiB maps every row to the same few cache sets; pad it (n + 16, say) at degree >= 8.
template <typename T>
SHS_API void EvalBasisBatch(Domain domain, int degree, const DirectionBatch<T>& w,
                            std::span<T> out);
template <typename T>
SHS_API void EvalBasisBatch(Domain domain, int degree, const DirectionBatch<T>& w, std::span<T> out,
                            size_t stride);

// SIMD, fused with its reduction so that the basis is never stored: per direction,
//   f[k] = sum_i c_i Y_i(w_k)              the density (unnormalized, may be negative),
//   g[k] = sum_i max(0, c_i Y_i(w_k))      the signed-lobe proposal; g >= max(f, 0) always.
// Coefficients must be finite and small enough that sum |c_i| max|Y_i| fits T (checked), so
// that no sum can overflow.
template <typename T>
SHS_API void EvalDensityProposal(Domain domain, int degree, std::span<const T> coeffs,
                                 const DirectionBatch<T>& w, std::span<T> f, std::span<T> g);

// Name of the SIMD target the batch evaluators dispatch to on this CPU ("AVX3", "AVX2", ...).
SHS_API const char* SimdTargetName();

}  // namespace shs
