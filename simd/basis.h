// Batch evaluation of real SH / HSH basis functions with Highway SIMD kernels, and the scalar
// twins they are tested against. Plain pointer + count interfaces; no Highway type crosses
// this header. The engine's public API (shs/basis.h) validates arguments and calls these.
//
// Layout: directions are structure-of-arrays (x[k], y[k], z[k], unit length); basis values
// are basis-major, out[i * n + k] = Y_i(w_k), with i = l(l+1) + m as in DESIGN.md section 1.
// Range: 0 <= degree <= kMaxDegree<T> (recurrence.h). Below the horizon the hemispherical
// basis evaluates as on the rim (z is clamped into [0, 1]); |z| > 1 by rounding is clamped.
// Accuracy (measured by `shs report` and tests/basis_simd_test.cpp): a kernel agrees with its
// scalar twin to 1e-6 (float) / 1e-13 (double) of the band's RMS value sqrt((2l+1)/area).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "shs/export.h"

namespace shs::simd {

// All (degree+1)^2 basis values for n directions: out[i * stride + k], stride >= n. Rows
// whose stride is a multiple of 1 KiB map to a few cache sets; pad them at high degree.
template <typename T>
SHS_INTERNAL void EvalBasis(bool hemisphere, int degree, size_t n, const T* x, const T* y,
                            const T* z, T* out, size_t stride);

// Fused with its consumer, never storing the basis: per direction,
//   f = sum_i c_i Y_i            (the density, unnormalized, signed)
//   g = sum_i max(0, c_i Y_i)    (the signed-lobe proposal of DESIGN.md section 3, g >= f+).
template <typename T>
SHS_INTERNAL void EvalDensityProposal(bool hemisphere, int degree, const T* coeffs, size_t n,
                                      const T* x, const T* y, const T* z, T* f, T* g);

// The kernel-mixture proposal's pair (issue 8), in one pass over the basis: per direction,
//   f = sum_i c_i Y_i            (c padded with zeros to this degree)
//   g = max(sum_i b_i Y_i, f+)   (the mixture's own coefficients, raised to f+ as above).
template <typename T>
SHS_INTERNAL void EvalDensityMixture(bool hemisphere, int degree, const T* coeffs,
                                     const T* proposal, size_t n, const T* x, const T* y,
                                     const T* z, T* f, T* g);

// f and g at one direction, bit for bit a batch lane's (EvalDensityProposal with `proposal`
// null, else EvalDensityMixture), at about the cost of one lane rather than a vector's.
SHS_INTERNAL void EvalDensityOne(bool hemisphere, int degree, const double* coeffs,
                                 const double* proposal, double x, double y, double z, double* f,
                                 double* g);

// Index of the first direction that is not finite or whose squared length is off 1 by more
// than `tolerance`, or n when all are fine.
template <typename T>
SHS_INTERNAL size_t FindBadDirection(size_t n, const T* x, const T* y, const T* z, T tolerance);

// How a scalar twin rounds a*b + c: separately (fast on any CPU), or once, as the kernels
// do on targets with native FMA; with the dispatched target's rounding a twin reproduces
// its kernel bit for bit.
enum class Rounding { kSeparate, kFused };

// Scalar twins: the same recurrence, one direction at a time, in plain C++:
// out[i * stride] = Y_i(w).
template <typename T>
SHS_INTERNAL void EvalBasisScalar(bool hemisphere, int degree, T x, T y, T z, T* out,
                                  size_t stride = 1, Rounding rounding = Rounding::kSeparate);

template <typename T>
SHS_INTERNAL void EvalDensityProposalScalar(bool hemisphere, int degree, const T* coeffs, T x, T y,
                                            T z, T* f, T* g,
                                            Rounding rounding = Rounding::kSeparate);

template <typename T>
SHS_INTERNAL void EvalDensityMixtureScalar(bool hemisphere, int degree, const T* coeffs,
                                           const T* proposal, T x, T y, T z, T* f, T* g,
                                           Rounding rounding = Rounding::kSeparate);

// The Highway targets compiled into this build, best first, that this CPU supports; and the
// name of the one dispatch currently picks.
std::vector<int64_t> SupportedTargets();
const char* DispatchedTargetName();
Rounding DispatchedRounding();

}  // namespace shs::simd
