// Mitsuba 3's continuous Marginal2D on the tent's nodes: f+ at (R + 1) rings x 2R azimuths of
// the candidates' uniforms (u, v), with z = 1 - 2u (sphere) or 1 - u (hemisphere) and
// phi = 2 pi v, interpolated bilinearly in (u, v): the density the tent proposal draws, here
// drawn by inversion as a renderer would with Mitsuba's class. A marginal over rings (piecewise
// linear in u), the rows' cumulative integrals over v, and per sample: a binary search of the
// marginal, the linear density inverted within the ring (a stable quadratic root), a binary
// search of the two adjacent rows' conditional CDFs blended at that u, and the linear density
// inverted within the column. The pdf is the interpolant over its integral: true for the
// samples, an O(h^2) approximation of f+ / Z+ (zero where f+ is positive between nodes only).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "peers/grid.h"
#include "proposal/proposal.h"
#include "proposal/tent_grid.h"
#include "shs/error.h"
#include "shs/rng.h"

namespace shs::peers {
namespace {

// The s in [0, 1) where the integral of (1 - x) a + x b from 0 reaches r (a, b >= 0, r within
// the interval's integral (a + b) / 2): 2r / (a + sqrt(a^2 + 2 (b - a) r)), the root of the
// quadratic that does not cancel.
double InvertLinear(double a, double b, double r) {
  const double root = std::sqrt(std::max(0.0, a * a + 2 * (b - a) * r));
  const double s = a + root > 0 ? 2 * r / (a + root) : 0.5;
  return std::clamp(s, 0.0, std::nextafter(1.0, 0.0));
}

class BilinearMethod final : public Method {
 public:
  explicit BilinearMethod(const MethodOptions& options)
      : degree_(options.degree),
        domain_(options.domain),
        rings_(detail::DefaultTentRings(options.degree)),
        azimuths_(2 * rings_),
        rng_(options.stream, 11) {
    const auto rings = static_cast<size_t>(rings_) + 1, columns = static_cast<size_t>(azimuths_);
    nodes_.resize(rings * columns);
    row_cdf_.resize(rings * (columns + 1));
    row_mass_.resize(rings);
    marginal_.resize(rings);
  }

  void SetCoefficients(std::span<const double> coeffs) override {
    CheckCoefficients("bilinear", degree_, coeffs);
    detail::TentNodeValues(domain_, degree_, rings_, coeffs, nodes_);
    // Per ring the cumulative integral over v (trapezoids of width 1/P, the last one wrapping
    // to azimuth 0); over rings the cumulative integral of the rows' masses (width 1/R).
    const auto columns = static_cast<size_t>(azimuths_);
    for (size_t i = 0; i <= static_cast<size_t>(rings_); ++i) {
      const double* row = &nodes_[i * columns];
      double* cdf = &row_cdf_[i * (columns + 1)];
      cdf[0] = 0;
      for (size_t j = 0; j < columns; ++j) {
        cdf[j + 1] = cdf[j] + 0.5 * (row[j] + row[j + 1 == columns ? 0 : j + 1]) / azimuths_;
      }
      row_mass_[i] = cdf[columns];
    }
    marginal_[0] = 0;
    for (size_t i = 0; i < static_cast<size_t>(rings_); ++i) {
      marginal_[i + 1] = marginal_[i] + 0.5 * (row_mass_[i] + row_mass_[i + 1]) / rings_;
    }
    const double total = marginal_.back();
    if (!(total > 0)) {
      throw Error(ErrorCode::kInvalidArgument, "bilinear: f is not positive at any grid node");
    }
    // Solid angle is J du dv, J = 4 pi (sphere) or 2 pi.
    pdf_scale_ = 1 / (total * (hemisphere() ? 2 : 4) * std::numbers::pi);
  }

  void Sample(std::span<DirectionSample<float>> out) override {
    FillMapped(hemisphere(), out, [&] { return Draw(); });
  }
  void SampleDirections(std::span<Vector3f> out) override {
    FillMapped(hemisphere(), out, [&] { return Draw(); });
  }

  double PDF(const Vector3d& w) const override {
    if (hemisphere() && w.z < 0) return 0;
    double u, v;
    detail::TentUV(hemisphere(), w.x, w.y, w.z, u, v);
    return detail::TentBilinear(nodes_.data(), rings_, azimuths_, u, v) * pdf_scale_;
  }

  size_t memory_bytes() const override {
    const size_t basis = static_cast<size_t>(BasisCount(degree_));
    const size_t rings = static_cast<size_t>(rings_) + 1, columns = static_cast<size_t>(azimuths_);
    return (rings * columns + rings * (columns + 1) + 2 * rings + rings * basis +
            columns * (2 * static_cast<size_t>(degree_) + 1)) *
           sizeof(double);
  }

 private:
  bool hemisphere() const { return domain_ == Domain::kHemisphere; }

  UnitSquareDraw Draw() {
    const auto columns = static_cast<size_t>(azimuths_);
    // The ring interval by the marginal, then s within it.
    const double x = UnitDouble(rng_.Next()) * marginal_.back();
    const size_t i = std::min<size_t>(std::upper_bound(marginal_.begin(), marginal_.end(), x) -
                                          marginal_.begin(),
                                      static_cast<size_t>(rings_)) -
                     1;
    const double s = InvertLinear(row_mass_[i], row_mass_[i + 1], (x - marginal_[i]) * rings_);
    // The column by the conditional at that u: the adjacent rows' CDFs blended, searched.
    const double* lower = &row_cdf_[i * (columns + 1)];
    const double* upper = lower + columns + 1;
    const double y = UnitDouble(rng_.Next()) * ((1 - s) * lower[columns] + s * upper[columns]);
    size_t lo = 0, hi = columns;  // (1 - s) lower[k] + s upper[k] <= y < ... [k + 1]
    while (hi - lo > 1) {
      const size_t mid = (lo + hi) / 2;
      ((1 - s) * lower[mid] + s * upper[mid] <= y ? lo : hi) = mid;
    }
    const size_t j = lo, j1 = j + 1 == columns ? 0 : j + 1;
    const double* row_lo = &nodes_[i * columns];
    const double* row_hi = row_lo + columns;
    const double a = (1 - s) * row_lo[j] + s * row_hi[j], b = (1 - s) * row_lo[j1] + s * row_hi[j1];
    const double base = (1 - s) * lower[j] + s * upper[j];
    const double t = InvertLinear(a, b, (y - base) * azimuths_);
    const double u = (static_cast<double>(i) + s) / rings_;
    const double v = (static_cast<double>(j) + t) / azimuths_;
    return {u, v, ((1 - t) * a + t * b) * pdf_scale_};
  }

  int degree_;
  Domain domain_;
  int rings_, azimuths_;
  Xorshift64Star rng_;
  std::vector<double> nodes_;    // f+ at node (i, j), i * P + j
  std::vector<double> row_cdf_;  // per ring, P + 1 cumulative integrals over v
  std::vector<double> row_mass_, marginal_;
  double pdf_scale_ = 0;
};

}  // namespace

std::unique_ptr<Method> MakeBilinear(const MethodOptions& options) {
  return std::make_unique<BilinearMethod>(options);
}

}  // namespace shs::peers
