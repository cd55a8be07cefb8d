// The tent's grid, which the tent proposal draws and the bilinear peer inverts: nodes in the
// candidates' uniforms (u, v), where direction (u, v) is z = 1 - 2u (sphere) or 1 - u
// (hemisphere) and phi = 2 pi v; R + 1 rings u_i = i / R and P = 2R azimuths v_j = j / P,
// row-major (i P + j), wrapping in v. Its density is the bilinear interpolant of f+ there.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "shs/basis.h"

namespace shs::detail {

// f+ at every node, for the (L + 1)^2 coefficients of degree L; out holds (R + 1) 2R values.
// The synthesis tables are built once per domain, degree and R and kept.
void TentNodeValues(Domain domain, int degree, int rings, std::span<const double> coeffs,
                    std::span<double> out);

// (u, v) of a unit direction (u clamped to [0, 1], v in [0, 1)).
inline void TentUV(bool hemisphere, double x, double y, double z, double& u, double& v) {
  u = std::clamp(hemisphere ? 1 - z : 0.5 * (1 - z), 0.0, 1.0);
  v = std::atan2(y, x) / (2 * std::numbers::pi);
  if (v < 0) v += 1;
}

// The bilinear blend at (u, v) of the node values: its cell, then the cell's four corners.
inline double TentBilinear(const double* values, int rings, int azimuths, double u, double v) {
  const double su = u * rings, sv = v * azimuths;
  const int i = std::min(static_cast<int>(su), rings - 1);
  const int j = std::min(static_cast<int>(sv), azimuths - 1);
  const double s = su - i, t = sv - j;
  const int j1 = j + 1 == azimuths ? 0 : j + 1;
  const double* lower = values + static_cast<size_t>(i) * azimuths;
  const double* upper = lower + azimuths;
  return (1 - s) * ((1 - t) * lower[j] + t * lower[j1]) + s * ((1 - t) * upper[j] + t * upper[j1]);
}

}  // namespace shs::detail
