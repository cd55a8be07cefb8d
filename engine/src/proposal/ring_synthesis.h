// f on a product grid of rings (heights z_i) and azimuths (phi_j), ring by ring: per ring the
// Fourier amplitudes of f from tabulated normalized Legendre values, then each ring's
// trigonometric sum at every azimuth, both Highway row combinations (simd/rows.h). Per vector
// that is rings (L + 1)^2 + rings azimuths (2L + 1) multiply-adds, against
// rings azimuths (L + 1)^2 for the basis at every point. The tent proposal's nodes and the grid
// peers' cells use it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "shs/basis.h"

namespace shs::detail {

// What the rings' rows hold: the basis (f at the nodes), or its second derivative in the polar
// angle t, where cos t = 1 - 2u in both domains (the hemisphere's HSH are polynomials in
// cos t = 2z - 1): d^2 f / dt^2 at the nodes, for the bound proposal's margins.
enum class RingRows : uint8_t { kValues, kPolarSecondDerivative };

class RingSynthesis {
 public:
  // Rings at uniforms u (z = 1 - 2u on the sphere, 1 - u on the hemisphere), azimuths phi.
  RingSynthesis(Domain domain, int degree, std::span<const double> u, std::span<const double> phi,
                RingRows rows = RingRows::kValues);

  size_t rings() const { return rings_; }
  size_t azimuths() const { return azimuths_; }
  // out[i * azimuths + j] = f at ring i, azimuth j, for the (L + 1)^2 coefficients.
  void Evaluate(std::span<const double> coeffs, std::span<double> out) const;

 private:
  int degree_;
  size_t rings_, azimuths_;
  size_t ring_stride_, azimuth_stride_;  // the rows' lengths, padded with zeros
  // Per order m, rows l = m .. L of ring values Pbar_l^m(z_i) (the basis at azimuth 0), from
  // legendre_[order_start_[m]]; trigonometric rows 1, cos m phi_j, sin m phi_j (m = 1 .. L).
  std::vector<size_t> order_start_;
  std::vector<double> legendre_, trig_;
};

}  // namespace shs::detail
