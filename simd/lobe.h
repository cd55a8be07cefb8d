// Kernels of the pre-sample-and-replay sampler: one basis function at candidate points
// (baking), and the uniform-to-direction map (replay). Plain pointer + count interfaces.
//
// A candidate is a point (u, v) of [0,1)^2 mapped to the domain as DESIGN.md section 1 says:
// z = 1 - 2u (sphere) or z = 1 - u (hemisphere), phi = 2 pi v. Both domains then evaluate
// their Legendre functions at the same argument t = 1 - 2u (for the hemisphere
// t = 2z - 1), so 1 - |t| and sin t' = 2 sqrt(u (1 - u)) come exactly from u.
#pragma once

#include <cstddef>
#include <cstdint>

#include "shs/export.h"

namespace shs::simd {

// y[k] = Y_l^m (or H_l^m) at the direction of candidate (u[k], v[k]); double, |m| <= l.
// Agrees with its scalar twin to 1e-13 of the band scale (libm and Highway trigonometry
// differ by a few ulp).
void EvalLobe(bool hemisphere, int l, int m, size_t n, const double* u, const double* v, double* y);
void EvalLobeScalar(bool hemisphere, int l, int m, size_t n, const double* u, const double* v,
                    double* y);

// The scalar map from (u, v) to directions, the twin of CandidateDirections' mapping.
template <typename T>
SHS_INTERNAL void MapDirectionsScalar(bool hemisphere, size_t n, const T* u, const T* v, T* x, T* y,
                                      T* z);

// Directions of n candidates given as 64-bit generator outputs: u from a[k], v from b[k]
// (UnitDouble of each), or, with `hashed`, from Mix64(a[k]) and Mix64(a[k] + golden gamma),
// the counter generator's two outputs at the hash input a[k] (b unused). Mapped in double,
// stored in T.
template <typename T>
SHS_INTERNAL void CandidateDirections(bool hemisphere, bool hashed, size_t n, const uint64_t* a,
                                      const uint64_t* b, T* x, T* y, T* z);

// The same, interleaved: xyz[3k], xyz[3k+1], xyz[3k+2] = x, y, z of candidate k.
template <typename T>
SHS_INTERNAL void CandidateDirectionsInterleaved(bool hemisphere, bool hashed, size_t n,
                                                 const uint64_t* a, const uint64_t* b, T* xyz);

// out[k] = Mix64(in[k]) (shs/rng.h's SplitMix64 finalizer): the counter generator's hash,
// eight or sixteen words at a time. in and out may be the same array.
void Mix64Batch(size_t n, const uint64_t* in, uint64_t* out);

}  // namespace shs::simd
