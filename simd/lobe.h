// Kernels of the pre-sample-and-replay sampler: one basis function at candidate points
// (baking), and the uniform-to-direction map (replay). Plain pointer + count interfaces.
//
// A candidate is a point (u, v) of [0,1)^2 mapped to the domain as DESIGN.md section 1 says:
// z = 1 - 2u (sphere) or z = 1 - u (hemisphere), phi = 2 pi v. Both domains then evaluate
// their Legendre functions at the same argument t = 1 - 2u (for the hemisphere
// t = 2z - 1), so 1 - |t| and sin t' = 2 sqrt(u (1 - u)) come exactly from u.
#pragma once

#include <cstddef>

namespace shs::simd {

// y[k] = Y_l^m (or H_l^m) at the direction of candidate (u[k], v[k]); double, |m| <= l.
// Agrees with its scalar twin to 1e-13 of the band scale (libm and Highway trigonometry
// differ by a few ulp).
void EvalLobe(bool hemisphere, int l, int m, size_t n, const double* u, const double* v, double* y);
void EvalLobeScalar(bool hemisphere, int l, int m, size_t n, const double* u, const double* v,
                    double* y);

// Directions of candidates: x, y, z in T from (u, v) in T.
template <typename T>
void MapDirections(bool hemisphere, size_t n, const T* u, const T* v, T* x, T* y, T* z);
template <typename T>
void MapDirectionsScalar(bool hemisphere, size_t n, const T* u, const T* v, T* x, T* y, T* z);

}  // namespace shs::simd
