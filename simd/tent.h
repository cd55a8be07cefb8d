// Draws of the tent proposal (engine/src/proposal/tent_proposal.cpp): directions in the tents
// of grid nodes, and the tent mixture's density g there, from the candidates' uniforms.
//
// The grid lies in the candidate uniforms (u, v) (direction z = 1 - 2u or 1 - u, phi = 2 pi v):
// rings u_i = i / R, i = 0 .. R, azimuths v_j = j / P. Node i P + j holds values[i P + j].
// A draw of node (i, j) takes its uniforms (w_u, w_v) to triangle variates t = T(w) on [-1, 1]
// (density 1 - |t|, by inversion), reflected into [0, 1] on rings 0 and R, and lands at
// u = (i + t_u) / R, v = (j + t_v) / P (wrapped); g there is the bilinear blend of its cell's
// four nodes.
#pragma once

#include <cstddef>
#include <cstdint>

#include "shs/export.h"

namespace shs::simd {

struct TentGrid {
  const double* values;  // (rings + 1) * azimuths
  int rings;             // R >= 1
  int azimuths;          // P >= 1
};

// n draws of nodes picked[k] from the candidates' words (a, b) (hashed: the counter
// generator's, read as CandidateDirections reads them): directions (x, y, z) and, where g is not
// null, g.
//   Lanes: float, double (computed in double).
//   Error: within 1e-14 (double) / 1e-6 (float) of TentSamplesScalar in the directions, and
//          1e-13 relative in g.
//   Range: picked[k] < (R + 1) P; any words.
template <typename T>
SHS_INTERNAL void TentSamples(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                              const uint32_t* picked, const uint64_t* a, const uint64_t* b, T* x,
                              T* y, T* z, T* g);

// The scalar twin, in double and libm.
SHS_INTERNAL void TentSamplesScalar(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                                    const uint32_t* picked, const uint64_t* a, const uint64_t* b,
                                    double* x, double* y, double* z, double* g);

}  // namespace shs::simd
