#include "proposal/ring_synthesis.h"

#include <algorithm>
#include <cmath>

#include "simd/basis.h"
#include "simd/directions.h"
#include "simd/rows.h"

namespace shs::detail {
namespace {

// Rows padded to whole vectors (8 doubles, AVX-512's): the row combinations then have no
// column tail, which they would sum one column at a time.
size_t Padded(size_t n) { return (n + 7) / 8 * 8; }

}  // namespace

RingSynthesis::RingSynthesis(Domain domain, int degree, std::span<const double> u,
                             std::span<const double> phi)
    : degree_(degree),
      rings_(u.size()),
      azimuths_(phi.size()),
      ring_stride_(Padded(u.size())),
      azimuth_stride_(Padded(phi.size())) {
  const bool hemisphere = domain == Domain::kHemisphere;
  const auto basis = static_cast<size_t>(BasisCount(degree));
  std::vector<double> v(rings_, 0.0), x(rings_), y(rings_), z(rings_), values(basis * rings_);
  simd::MapDirections<double>(hemisphere, rings_, u.data(), v.data(), x.data(), y.data(), z.data());
  simd::EvalBasis<double>(hemisphere, degree, rings_, x.data(), y.data(), z.data(), values.data(),
                          rings_);
  for (int m = 0; m <= degree; ++m) {
    order_start_.push_back(legendre_.size());
    for (int l = m; l <= degree; ++l) {
      const double* row = values.data() + static_cast<size_t>(BasisIndex(l, m)) * rings_;
      legendre_.insert(legendre_.end(), row, row + rings_);
      legendre_.resize(legendre_.size() + ring_stride_ - rings_, 0.0);
    }
  }
  trig_.assign((2 * static_cast<size_t>(degree) + 1) * azimuth_stride_, 0.0);
  std::fill_n(trig_.begin(), azimuths_, 1.0);
  for (int m = 1; m <= degree; ++m) {
    for (size_t j = 0; j < azimuths_; ++j) {
      trig_[(2 * static_cast<size_t>(m) - 1) * azimuth_stride_ + j] = std::cos(m * phi[j]);
      trig_[2 * static_cast<size_t>(m) * azimuth_stride_ + j] = std::sin(m * phi[j]);
    }
  }
}

void RingSynthesis::Evaluate(std::span<const double> coeffs, std::span<double> out) const {
  // Amplitude rows: A_0, then A_m (cos) at 2m - 1 and B_m (sin) at 2m, each over the rings.
  // The scratch is the thread's own, kept: a fresh vector a call costs as much as a ring.
  const auto orders = 2 * static_cast<size_t>(degree_) + 1;
  thread_local std::vector<double> scratch;
  scratch.resize(orders * ring_stride_ + static_cast<size_t>(degree_) + 1 + orders +
                 azimuth_stride_);
  double* amplitudes = scratch.data();
  double* weights = amplitudes + orders * ring_stride_;
  double* ring_amplitudes = weights + degree_ + 1;
  double* row = ring_amplitudes + orders;
  for (int m = 0; m <= degree_; ++m) {
    const auto count = static_cast<size_t>(degree_) - static_cast<size_t>(m) + 1;
    for (int sign = m == 0 ? 1 : -1; sign <= 1; sign += 2) {
      for (int l = m; l <= degree_; ++l) weights[l - m] = coeffs[BasisIndex(l, sign * m)];
      const size_t r = m == 0 ? 0 : 2 * static_cast<size_t>(m) - (sign > 0 ? 1 : 0);
      simd::RowCombination(count, ring_stride_, weights, legendre_.data() + order_start_[m],
                           amplitudes + r * ring_stride_);
    }
  }
  for (size_t i = 0; i < rings_; ++i) {
    for (size_t r = 0; r < orders; ++r) ring_amplitudes[r] = amplitudes[r * ring_stride_ + i];
    simd::RowCombination(orders, azimuth_stride_, ring_amplitudes, trig_.data(), row);
    std::copy_n(row, azimuths_, out.data() + i * azimuths_);
  }
}

}  // namespace shs::detail
