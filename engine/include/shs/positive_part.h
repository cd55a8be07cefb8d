// Z+ = integral of f+ = max(f, 0) over the domain: the normalizer of exact mode's pdf f+ / Z+
// (engine/DESIGN.md section 10).
#pragma once

#include <span>

#include "shs/basis.h"
#include "shs/export.h"

namespace shs {

// Z+ for f = sum_i coeffs[i] Y_i of the given degree on the domain, in coeffs' scale (0 when
// all are 0). Throws shs::Error (kInvalidArgument) for a degree outside [0, kMaxDegree<double>],
// a coefficient count other than (degree + 1)^2, or a coefficient that is not finite.
//
// How: on each circle theta = const, f is a trigonometric polynomial of degree L in phi; its
// roots are bracketed on 8 (L+1) points (pairs between two points found through a cubic Hermite
// bound) and its positive part F(theta) is integrated in closed form between them. F is
// analytic but at kinks, where the positive set on the circle changes (a root pair is born or
// dies, or the whole circle changes sign): there F - smooth ~ |dtheta|^(3/2) or |dtheta|.
// Neighbouring circles that differ bracket a kink, located to ~1e-14 where an extremum of f in
// phi crosses zero; near-zero extrema that do not pair up between circles reveal the kinks of
// small caps and islands, and the poles (the rim) are circles too. Gauss rules on 8 (L+1)
// panels in theta are cut at the kinks and mapped theta = theta* + c t^2 towards them, which
// makes F analytic again, and halved where their Legendre coefficients decay too slowly; the
// refinement aims at 1e-12 of Z+. Arcs on which f is within rounding of zero (where f touches
// zero, as a squared polynomial does) are no roots, so that rounding makes no kinks. The work is
// bounded: 40 rounds, and 16 times the first layout's circles; past that the last layout's rule
// stands (still a Gauss rule in theta at least as fine as the first).
//
// Accuracy (tests/density_integral_test.cpp): single basis functions up to L = 64 agree
// with their exact lobe masses to 4e-15 relative (measured; tested to 1e-10), squared densities
// touching zero and their shifts by 1e-9 of the peak with exact or 1-D values to 1e-12, rotated
// zonal densities with their 1-D integral, and random densities (L <= 12) with their rotations,
// to 1e-10; caps narrower than the circles' spacing to 1e-9.
//
// Cost O(L^3), more the more kinks (about L^2). CPU time on a 2-core AMD EPYC VM (AVX-512,
// shared): about 3 ms for a random vector at L = 8, 13 ms at L = 16, 1.6 ms for a sharp lobe at
// L = 8 (its near-zero minima are followed), 30 ms for Y_64^0 and 0.3 s for Y_64^37.
SHS_API double IntegratePositivePart(Domain domain, int degree, std::span<const double> coeffs);

}  // namespace shs
