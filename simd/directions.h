// Candidate directions from generator words, for replay: u and v in [0, 1) from 64-bit words,
// mapped to the domain as engine/DESIGN.md section 1 says (z = 1 - 2u on the sphere, z = 1 - u
// on the hemisphere, phi = 2 pi v), in double whatever the output type.
#pragma once

#include <cstddef>
#include <cstdint>

#include "shs/export.h"

namespace shs::simd {

// Directions of n candidates: u = UnitDouble(a[k]), v = UnitDouble(b[k]) (shs/rng.h); with
// `hashed`, u and v from Mix64(a[k]) and Mix64(a[k] + kGoldenGamma), the counter generator's
// two outputs at hash input a[k] (b unused, may be null).
//   Lanes: T = float or double (mapped in double, rounded once to T).
//   Error: absolute, per component: double, 2.3e-16 against MapDirectionsScalar<double>
//          (Highway's Sin / Cos against libm's) and 7e-16 against the exact direction; float,
//          that double value rounded to nearest (3e-8 against the exact direction).
//   Range: any words; the outputs are unit vectors, z >= 0 on the hemisphere.
template <typename T>
SHS_INTERNAL void CandidateDirections(bool hemisphere, bool hashed, size_t n, const uint64_t* a,
                                      const uint64_t* b, T* x, T* y, T* z);

// The same directions interleaved: xyz[3k], xyz[3k + 1], xyz[3k + 2] = x, y, z of candidate k,
// bit-identical to CandidateDirections.
template <typename T>
SHS_INTERNAL void CandidateDirectionsInterleaved(bool hemisphere, bool hashed, size_t n,
                                                 const uint64_t* a, const uint64_t* b, T* xyz);

// Structure-of-arrays directions interleaved: xyz[3k], xyz[3k + 1], xyz[3k + 2] = x[k], y[k],
// z[k], for callers that keep directions as (n, 3) arrays (shs::Sampler::Sample's split output).
//   Lanes: float, double. Error: none, a copy. Range: any values; xyz must not overlap x, y, z.
template <typename T>
SHS_INTERNAL void InterleaveDirections(size_t n, const T* x, const T* y, const T* z, T* xyz);
// Its scalar twin.
template <typename T>
SHS_INTERNAL void InterleaveDirectionsScalar(size_t n, const T* x, const T* y, const T* z, T* xyz);

// Directions at uniforms (u, v) in double, as candidates map theirs (z = 1 - 2u or 1 - u,
// phi = 2 pi v), written as T.
//   Lanes: float, double (computed in double).
//   Error: as CandidateDirections against MapDirectionsScalar<double>.
//   Range: u in [0, 1], v in [0, 1).
template <typename T>
SHS_INTERNAL void MapDirections(bool hemisphere, size_t n, const double* u, const double* v, T* x,
                                T* y, T* z);

// The scalar twin of the mapping from (u, v) to directions, in T arithmetic and libm; the
// conversion from words is rng.h's UnitDouble and Mix64.
//   Range: u in [0, 1], v in [0, 1).
template <typename T>
SHS_INTERNAL void MapDirectionsScalar(bool hemisphere, size_t n, const T* u, const T* v, T* x, T* y,
                                      T* z);

}  // namespace shs::simd
