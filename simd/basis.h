// Batch evaluation of real SH / HSH basis functions, and the scalar twins the tests compare
// against. Plain pointer + count interfaces; no Highway type crosses this header. The engine's
// public API (shs/basis.h) validates arguments and calls these.
//
// Layout: directions are structure-of-arrays (x[k], y[k], z[k], unit length); basis values are
// basis-major, out[i * n + k] = Y_i(w_k), with i = l(l+1) + m as in engine/DESIGN.md section 1.
// Below the horizon the hemispherical basis evaluates as on the rim (z is clamped into [0, 1]);
// |z| > 1 by rounding is clamped. Errors of Y_l^m are stated relative to the band scale, the
// band's RMS value sqrt((2l + 1) / area); errors of a sum relative to sum_i |c_i Y_i|.
#pragma once

#include <cstddef>

#include "shs/export.h"
#include "simd/targets.h"

namespace shs::simd {

// All (degree+1)^2 basis values for n directions: out[i * stride + k], stride >= n. Rows
// whose stride is a multiple of 1 KiB map to a few cache sets; pad them at high degree.
//   Lanes: float, double.
//   Error: bit-identical to EvalBasisScalar with DispatchedRounding() (targets.h), measured
//          on every target (the tests allow 1e-6 (float) / 1e-13 (double) of the band scale);
//          against the exact value, 4e-6 (float) / 7e-15 (double) of the band scale, degree
//          <= 32.
//   Range: 0 <= degree <= kMaxDegree<T> (recurrence.h); unit directions.
template <typename T>
SHS_INTERNAL void EvalBasis(bool hemisphere, int degree, size_t n, const T* x, const T* y,
                            const T* z, T* out, size_t stride);

// Fused with its consumer, never storing the basis: per direction,
//   f = sum_i c_i Y_i            (the density, unnormalized, signed)
//   g = sum_i max(0, c_i Y_i)    (the signed-lobe proposal of engine/DESIGN.md section 3),
// with g raised to max(f, 0) so that g >= f+ holds exactly despite rounding.
//   Lanes: float, double.
//   Error: bit-identical to EvalDensityProposalScalar with DispatchedRounding().
//   Range: as EvalBasis; coeffs holds (degree + 1)^2 finite values.
template <typename T>
SHS_INTERNAL void EvalDensityProposal(bool hemisphere, int degree, const T* coeffs, size_t n,
                                      const T* x, const T* y, const T* z, T* f, T* g);

// f = sum_i c_i Y_i alone, for the draws whose g the proposal knows already (the bound's),
// from `columns`, f's coefficients as MakeDensityColumns lays them out once per density: about
// half EvalDensityProposal's work per term, and its f to rounding.
//   Lanes: float, double.
//   Error: bit-identical to EvalDensityScalar with DispatchedRounding(); against the exact sum,
//          as EvalDensityProposal's f.
//   Range: as EvalDensityProposal.
template <typename T>
SHS_INTERNAL void EvalDensity(bool hemisphere, int degree, const T* columns, size_t n, const T* x,
                              const T* y, const T* z, T* f);

// The column form of (degree + 1)^2 coefficients c: two triangles of DensityColumnsSize / 2
// entries, cos (m >= 0) then sin (m < 0), entry TriangleIndex(l, |m|) holding c_l^m times the
// unit-lag scale kappa_l^|m| (recurrence.h; 1 on the zonal column), rounded once from double.
constexpr size_t DensityColumnsSize(int degree) {
  return static_cast<size_t>(degree + 1) * static_cast<size_t>(degree + 2);
}
template <typename T>
SHS_INTERNAL void MakeDensityColumns(int degree, const double* coeffs, T* columns);

// The kernel-mixture proposal's pair, in one pass over the basis: per direction,
//   f = sum_i c_i Y_i            (c padded with zeros to this degree)
//   g = max(sum_i b_i Y_i, f+)   (the mixture's own coefficients b = `proposal`, raised to f+).
//   Lanes: float, double.
//   Error: bit-identical to EvalDensityMixtureScalar with DispatchedRounding().
//   Range: as EvalBasis; coeffs and proposal hold (degree + 1)^2 finite values each.
template <typename T>
SHS_INTERNAL void EvalDensityMixture(bool hemisphere, int degree, const T* coeffs,
                                     const T* proposal, size_t n, const T* x, const T* y,
                                     const T* z, T* f, T* g);

// f and g at one direction, as EvalDensityProposal (`proposal` null) or EvalDensityMixture
// would give them (`g` null: f alone, for less), in an order of its own that shortens the
// dependency chain: lanes over the orders m rather than over directions, at a few times a batch
// lane's cost. Below degree 4 one batch lane, which is shorter there.
//   Lanes: double.
//   Error: within 1e-14 of sum_i |c_i Y_i| (sum_i |b_i Y_i| for a mixture's g) of the batch's,
//          degree <= 64, measured on every target.
//   Range: as EvalBasis. coeffs and proposal are read from kOneDirectionPadding entries before
//          the first to as many after the last: callers pad them with zeros.
inline constexpr size_t kOneDirectionPadding = 16;
SHS_INTERNAL void EvalDensityOne(bool hemisphere, int degree, const double* coeffs,
                                 const double* proposal, double x, double y, double z, double* f,
                                 double* g);

// Index of the first direction that is not finite or whose squared length is off 1 by more
// than `tolerance`, or n when all are fine.
//   Lanes: float, double.
//   Error: exact, but for squared lengths within an ulp of 1 +- tolerance: whole vectors are
//          tested with the squared length rounded as the target's MulAdd, the rest one by one
//          with plain arithmetic.
//   Range: any values (NaN and infinities count as bad), any n.
template <typename T>
SHS_INTERNAL size_t FindBadDirection(size_t n, const T* x, const T* y, const T* z, T tolerance);

// The test FindBadDirection applies one by one, in plain arithmetic: finite, and of squared
// length within `tolerance` of 1. Written so that NaN (and so Inf - Inf) fails.
template <typename T>
inline bool IsUnitDirection(T x, T y, T z, T tolerance) {
  const T norm2 = x * x + y * y + z * z;
  return norm2 - T{1} <= tolerance && T{1} - norm2 <= tolerance;
}

// Scalar twins: the same recurrence, one direction at a time, in plain C++, with a * b + c
// rounded as `rounding` says: with DispatchedRounding() (targets.h) each reproduces its SIMD
// routine bit for bit. out[i * stride] = Y_i(w).
template <typename T>
SHS_INTERNAL void EvalBasisScalar(bool hemisphere, int degree, T x, T y, T z, T* out,
                                  size_t stride = 1, Rounding rounding = Rounding::kSeparate);

template <typename T>
SHS_INTERNAL void EvalDensityScalar(bool hemisphere, int degree, const T* columns, T x, T y, T z,
                                    T* f, Rounding rounding = Rounding::kSeparate);
template <typename T>
SHS_INTERNAL void EvalDensityProposalScalar(bool hemisphere, int degree, const T* coeffs, T x, T y,
                                            T z, T* f, T* g,
                                            Rounding rounding = Rounding::kSeparate);

template <typename T>
SHS_INTERNAL void EvalDensityMixtureScalar(bool hemisphere, int degree, const T* coeffs,
                                           const T* proposal, T x, T y, T z, T* f, T* g,
                                           Rounding rounding = Rounding::kSeparate);

}  // namespace shs::simd
