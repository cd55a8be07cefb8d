// Integrals of the basis over cells of (z, phi), which separate: Y_l^m = Theta_l^|m|(z) times
// 1, cos(m phi) or sin(|m| phi). For map projection (project.cpp) and the hierarchical peer
// (bench/peers/hierarchical.cpp).
#pragma once

#include <span>

#include "shs/basis.h"

namespace shs::detail {

// out[l(l+1) + m] = integral over z0 <= z <= z1 of Theta_l^|m|(z) dz, every m (the sine terms
// share their |m|'s), out of (L+1)^2. Integrated in the angle a with cos a = z (SH) or
// 2z - 1 (HSH), where the polar parts are smooth (no square-root end point as in z), by
// L / 2 + 8 Gauss-Legendre points: double precision for bands of the widths used.
void PolarBandIntegrals(Domain domain, int degree, double z0, double z1, std::span<double> out);

// out[m + L] = integral over [phi0, phi1] of 1 (m = 0), cos(m phi) (m > 0) or sin(|m| phi)
// (m < 0), out of 2L + 1, in closed form.
void AzimuthIntegrals(int degree, double phi0, double phi1, std::span<double> out);

}  // namespace shs::detail
