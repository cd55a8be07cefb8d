// One basis function at candidate points, for baking: a candidate is a point (u, v) of
// [0,1)^2 mapped to the domain as engine/DESIGN.md section 1 says (z = 1 - 2u on the sphere,
// z = 1 - u on the hemisphere, phi = 2 pi v). Both domains then evaluate their Legendre
// functions at t = 1 - 2u (for the hemisphere t = 2z - 1), so 1 - |t| and
// sin t' = 2 sqrt(u (1 - u)) come exactly from u.
#pragma once

#include <cstddef>

namespace shs::simd {

// y[k] = Y_l^m (H_l^m with `hemisphere`) at the direction of candidate (u[k], v[k]).
//   Lanes: double.
//   Error: against EvalLobeScalar, 1e-14 of the band scale sqrt((2l + 1) / area) for l <= 32
//          and 5e-14 for l <= 200 on FMA targets (2e-15 without FMA; Highway's Sin / Cos are
//          within 3 ulp, libm's within 1); against the exact value, 1.3e-14 for l <= 32.
//   Range: 0 <= |m| <= l <= kMaxDegree<double> (recurrence.h); u in [0, 1], v in [0, 1).
void EvalLobe(bool hemisphere, int l, int m, size_t n, const double* u, const double* v, double* y);

// The scalar twin: the same recurrence in plain double arithmetic, with libm's pow, sin, cos.
// The same result on every CPU, whichever target dispatch picks.
void EvalLobeScalar(bool hemisphere, int l, int m, size_t n, const double* u, const double* v,
                    double* y);

}  // namespace shs::simd
