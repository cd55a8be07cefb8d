// Gauss-Legendre quadrature, the workhorse of the lobe integrals and the orthonormality tests.
#pragma once

#include <vector>

namespace shs::detail {

// n-point rule on [-1, 1]: exact for polynomials of degree <= 2n - 1. Nodes ascending.
struct GaussLegendreRule {
  std::vector<double> nodes, weights;
};

GaussLegendreRule GaussLegendre(int n);

}  // namespace shs::detail
