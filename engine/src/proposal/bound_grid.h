// The bound proposal's cells: a certified upper bound B >= f+ and a lower bound (the squeeze)
// S <= f on every cell of a grid in the polar angle t and the azimuth phi.
//
// Grid. R rings of cells t in [t_i, t_i+1], t_i = i pi / R, and P = 2R azimuths
// phi in [phi_j, phi_j+1], phi_j = j pi / R: square cells of side h = pi / R in (t, phi). On
// the sphere z = cos t; on the hemisphere z = (1 + cos t) / 2, since an HSH is an SH at
// cos t = 2z - 1. Both give u = (1 - cos t) / 2 as the candidates' uniform (z = 1 - 2u,
// z = 1 - u), so the rings' u are the same in both domains; only the solid angle differs
// (dOmega = 2 du dphi on the sphere, du dphi on the hemisphere).
//
// Why a trigonometric bound holds. For fixed phi, t -> f(t, phi) continued to t in [0, 2 pi)
// is f on the great circle through the poles at azimuths phi and phi + pi: a trigonometric
// polynomial of degree <= L whose values are f's, so |f| <= M there, M = max |f| over the
// domain. For fixed t, phi -> f(t, phi) is one of degree <= L too. Bernstein's inequality
// (||p'|| <= L ||p|| for such p) then bounds every derivative, applied once per order:
//   |f_tt|, |f_pp| <= L^2 M,   |f_tttt|, |f_ttpp|, |f_pppp| <= L^4 M
// (f_tt is of degree <= L in phi with sup <= L^2 M, so |f_ttpp| <= L^4 M; likewise the rest).
//
// The margin. On a cell, bilinear interpolation I of the corner values has
//   |f - I f| <= h^2 / 8 (sup_cell |f_tt| + sup_cell |f_pp|)
// (linear interpolation in t, then in phi between the two t-edges). The same applies to f_tt
// itself: |f_tt - I f_tt| <= h^2 / 8 (|f_tttt| + |f_ttpp|) <= h^2 L^4 M / 4, and I f_tt lies
// within the corners' values, so sup_cell |f_tt| <= max_corners |f_tt| + h^2 L^4 M / 4, and the
// same for f_pp. With A_tt, A_pp the corners' largest |f_tt|, |f_pp|:
//   eps = h^2 / 8 (A_tt + A_pp + h^2 L^4 M / 2) + rounding
// bounds |f - I f| on the cell, and I f lies between the corners' smallest and largest f, so
//   S = min_corners f - eps <= f <= max_corners f + eps,  B = max(0, max_corners f + eps) >= f+.
// M is bounded from the nodes: every cell has |f| <= max_nodes |f| + h^2 L^2 M / 4 (the global
// margin, with L^2 M for both second derivatives), so M <= max_nodes |f| / (1 - h^2 L^2 / 4),
// which needs h L < 2; the grids here keep h L <= 1. `rounding` is (1e-6 + 1e-7 L) M: the node
// values are summed in double (1e-15 of M), float samples compare f evaluated in float (1e-6 of
// the band scale) against B, at a direction rounded to float (6e-8, where |grad f| <= L M).
//
// The nodes' f, f_tt and f_pp come from three ring syntheses (ring_synthesis.h): the values,
// their second derivative in t (a second Legendre table) and the coefficients times -m^2.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "shs/basis.h"

namespace shs::detail {

struct BoundCells {
  int rings = 0, azimuths = 0;  // R and P = 2R
  std::vector<double> u;        // the R + 1 rings' uniforms, (1 - cos t_i) / 2
  // Per cell i P + j: B and S, in the coefficients' scale, rounded outwards to float (the
  // draws read them at random: half the bytes, half the cache misses).
  std::vector<float> upper, lower;
  double largest = 0;  // M's bound, max_nodes |f| / (1 - h^2 L^2 / 4)
};

// The cells of f = sum c_i Y_i at degree L over R rings. `margin_scale` multiplies eps: 1 but in
// the test that shows a thinner margin fails. Throws kInvalidArgument when h L > 1 (too few
// rings for the degree).
BoundCells MakeBoundCells(Domain domain, int degree, int rings, std::span<const double> coeffs,
                          double margin_scale = 1);

// The smallest R with h L <= 1, the most rings the proposal allows (2 R^2 <= 2^22 cells), and
// the default, 10 (L + 1) up to L = 16 and 12 (L + 1) above. Degrees up to 64: the nodes' two
// Legendre tables hold (L + 1)^2 (R + 1) doubles each, 53 MB together at L = 64, and would
// pass 100 MB soon above.
int MinBoundRings(int degree);
inline constexpr int kMostBoundRings = 1448;
inline constexpr int kMaxBoundDegree = 64;
int DefaultBoundRings(int degree);
// Throws kUnsupported above kMaxBoundDegree, kInvalidArgument for rings outside
// [MinBoundRings, kMostBoundRings]; both naming the value.
void CheckBoundGrid(int degree, int rings);

}  // namespace shs::detail
