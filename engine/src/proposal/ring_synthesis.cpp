#include "proposal/ring_synthesis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "simd/basis.h"
#include "simd/directions.h"
#include "simd/rows.h"

namespace shs::detail {
namespace {

// Rows padded to whole vectors (8 doubles, AVX-512's): the row combinations then have no
// column tail, which they would sum one column at a time.
size_t Padded(size_t n) { return (n + 7) / 8 * 8; }

// d^2/dt^2 of the basis functions of order m >= 0 at azimuth 0, at polar angles t_i
// (cos t_i = 1 - 2 u_i), into values[BasisIndex(l, m) * rings + i]. Along the great circle
// w(s) = (sin s, 0, cos s), s in [0, 2 pi), each SH is a trigonometric polynomial of degree
// l <= L in s that equals the basis at (t, 0) for s = t in [0, pi]; 2L + 2 samples of it give
// its Fourier coefficients exactly, and those its second derivative anywhere. An HSH is sqrt 2
// times the SH at the same t.
void PolarSecondDerivatives(bool hemisphere, int degree, std::span<const double> u,
                            std::vector<double>& values) {
  const auto basis = static_cast<size_t>(BasisCount(degree));
  const size_t samples = 2 * static_cast<size_t>(degree) + 2, rings = u.size();
  std::vector<double> at(basis * samples);
  std::vector<double> row(basis);
  for (size_t k = 0; k < samples; ++k) {
    const double s = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(samples);
    EvalBasisReference<double>(Domain::kSphere, degree, Vector3d{std::sin(s), 0, std::cos(s)}, row);
    for (size_t i = 0; i < basis; ++i) at[i * samples + k] = row[i];
  }
  const double norm = hemisphere ? std::numbers::sqrt2 : 1.0;
  // cos / sin of n s_k and of n t_i, n = 1 .. L, tabulated once.
  const auto orders = static_cast<size_t>(degree);
  std::vector<double> cs(orders * samples), ss(orders * samples), ct(orders * rings),
      st(orders * rings);
  for (size_t n = 1; n <= orders; ++n) {
    for (size_t k = 0; k < samples; ++k) {
      const double s = 2 * std::numbers::pi * static_cast<double>((n * k) % samples) /
                       static_cast<double>(samples);
      cs[(n - 1) * samples + k] = std::cos(s);
      ss[(n - 1) * samples + k] = std::sin(s);
    }
    for (size_t i = 0; i < rings; ++i) {
      const double t = std::acos(std::clamp(1 - 2 * u[i], -1.0, 1.0));
      ct[(n - 1) * rings + i] = std::cos(static_cast<double>(n) * t);
      st[(n - 1) * rings + i] = std::sin(static_cast<double>(n) * t);
    }
  }
  values.assign(basis * rings, 0.0);
  for (int l = 0; l <= degree; ++l) {
    for (int m = 0; m <= l; ++m) {
      const double* y = at.data() + static_cast<size_t>(BasisIndex(l, m)) * samples;
      double* out = values.data() + static_cast<size_t>(BasisIndex(l, m)) * rings;
      for (size_t n = 1; n <= static_cast<size_t>(l); ++n) {
        double a = 0, b = 0;
        for (size_t k = 0; k < samples; ++k) {
          a += y[k] * cs[(n - 1) * samples + k];
          b += y[k] * ss[(n - 1) * samples + k];
        }
        const double scale = -norm * static_cast<double>(n * n) * 2 / static_cast<double>(samples);
        a *= scale;
        b *= scale;
        for (size_t i = 0; i < rings; ++i) {
          out[i] += a * ct[(n - 1) * rings + i] + b * st[(n - 1) * rings + i];
        }
      }
    }
  }
}

}  // namespace

RingSynthesis::RingSynthesis(Domain domain, int degree, std::span<const double> u,
                             std::span<const double> phi, RingRows rows)
    : degree_(degree),
      rings_(u.size()),
      azimuths_(phi.size()),
      ring_stride_(Padded(u.size())),
      azimuth_stride_(Padded(phi.size())) {
  const bool hemisphere = domain == Domain::kHemisphere;
  const auto basis = static_cast<size_t>(BasisCount(degree));
  std::vector<double> values(basis * rings_);
  if (rows == RingRows::kValues) {
    std::vector<double> v(rings_, 0.0), x(rings_), y(rings_), z(rings_);
    simd::MapDirections<double>(hemisphere, rings_, u.data(), v.data(), x.data(), y.data(),
                                z.data());
    simd::EvalBasis<double>(hemisphere, degree, rings_, x.data(), y.data(), z.data(), values.data(),
                            rings_);
  } else {
    PolarSecondDerivatives(hemisphere, degree, u, values);
  }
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
  // Amplitude rows: A_0, then A_m (cos) at 2m - 1 and B_m (sin) at 2m, each over the rings; the
  // two of an order combine the same Legendre rows. The scratch is the thread's own, kept: a
  // fresh vector a call costs as much as a ring.
  const auto orders = 2 * static_cast<size_t>(degree_) + 1;
  const bool padded = azimuth_stride_ != azimuths_;
  thread_local std::vector<double> scratch;
  scratch.resize(orders * ring_stride_ + 2 * (static_cast<size_t>(degree_) + 1) +
                 (padded ? rings_ * azimuth_stride_ : 0));
  double* amplitudes = scratch.data();
  double* weights = amplitudes + orders * ring_stride_;
  double* values = padded ? weights + 2 * (degree_ + 1) : out.data();
  for (int m = 0; m <= degree_; ++m) {
    const auto count = static_cast<size_t>(degree_) - static_cast<size_t>(m) + 1;
    for (int l = m; l <= degree_; ++l) {
      const auto row = 2 * static_cast<size_t>(l - m);
      weights[row] = coeffs[BasisIndex(l, m)];
      weights[row + 1] = coeffs[BasisIndex(l, -m)];
    }
    const size_t first = m == 0 ? 0 : 2 * static_cast<size_t>(m) - 1;
    simd::RowCombinations(m == 0 ? 1 : 2, count, ring_stride_, weights, 2,
                          legendre_.data() + order_start_[m], amplitudes + first * ring_stride_);
  }
  // Every ring's trigonometric sum at once: ring i weighs the table by column i of the
  // amplitudes.
  simd::RowCombinations(rings_, orders, azimuth_stride_, amplitudes, ring_stride_, trig_.data(),
                        values);
  if (!padded) return;
  for (size_t i = 0; i < rings_; ++i) {
    std::copy_n(values + i * azimuth_stride_, azimuths_, out.data() + i * azimuths_);
  }
}

}  // namespace shs::detail
