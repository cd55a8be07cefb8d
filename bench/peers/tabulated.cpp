// Tabulate + invert (pbrt-v4's PiecewiseConstant2D, Mitsuba 3's DiscreteDistribution2D):
// f+ at the centre of every cell of an equal-area grid, synthesized ring by ring (the rows'
// Fourier amplitudes, then each row's trigonometric sum: what a renderer that cared would
// write, not the basis at every cell), then either a marginal CDF over rows
// and a conditional CDF per row, each inverted by binary search, or one alias table over all
// cells. A sample is uniform within its cell, so the pdf is the cell's value over the integral
// of the tabulated function: true for the samples, but a step approximation of f+ / Z+.
#include <algorithm>
#include <numbers>
#include <optional>
#include <vector>

#include "peers/grid.h"
#include "proposal/alias_table.h"
#include "proposal/ring_synthesis.h"
#include "shs/error.h"
#include "shs/rng.h"

namespace shs::peers {
namespace {

class TabulatedMethod final : public Method {
 public:
  TabulatedMethod(const MethodOptions& options, bool alias)
      : degree_(options.degree),
        use_alias_(alias),
        grid_{options.domain, options.resolution * (options.degree + 1),
              2 * options.resolution * (options.degree + 1)},
        rng_(options.stream, 7) {
    if (options.resolution < 1 || options.resolution > 64) {
      throw Error(
          ErrorCode::kInvalidArgument,
          "tabulated: resolution " + std::to_string(options.resolution) + " is outside [1, 64]");
    }
    // The cells' centres as rings (heights) and azimuths, for the synthesis ring by ring.
    std::vector<double> u(static_cast<size_t>(grid_.rows)), phi(static_cast<size_t>(grid_.columns));
    const bool hemisphere = grid_.domain == Domain::kHemisphere;
    for (int r = 0; r < grid_.rows; ++r) {
      const double z = 1 - (r + 0.5) * grid_.dz();
      u[r] = hemisphere ? 1 - z : 0.5 * (1 - z);
    }
    for (int c = 0; c < grid_.columns; ++c) phi[c] = (c + 0.5) * grid_.dphi();
    synthesis_.emplace(grid_.domain, degree_, u, phi);
    value_.resize(grid_.cells());
  }

  void SetCoefficients(std::span<const double> coeffs) override {
    CheckCoefficients("tabulated", degree_, coeffs);
    synthesis_->Evaluate(coeffs, value_);
    double total = 0;
    for (double& v : value_) {
      v = std::max(v, 0.0);
      total += v;
    }
    if (!(total > 0)) {
      throw Error(ErrorCode::kInvalidArgument, "tabulated: f is not positive at any grid cell");
    }
    pdf_scale_ = 1 / (total * grid_.cell_area());
    if (use_alias_) {
      table_ = detail::AliasTable(value_);
      return;
    }
    // Prefix sums: per row over columns, and over rows of the row totals.
    const size_t columns = grid_.columns;
    row_cdf_.resize(grid_.cells() + grid_.rows);
    marginal_.assign(grid_.rows + 1, 0.0);
    for (int r = 0; r < grid_.rows; ++r) {
      double* cdf = &row_cdf_[r * (columns + 1)];
      cdf[0] = 0;
      for (size_t c = 0; c < columns; ++c) cdf[c + 1] = cdf[c] + value_[r * columns + c];
      marginal_[r + 1] = marginal_[r] + cdf[columns];
    }
  }

  void Sample(std::span<DirectionSample<float>> out) override {
    FillMapped(hemisphere(), out, [&] { return Draw(); });
  }
  void SampleDirections(std::span<Vector3f> out) override {
    FillMapped(hemisphere(), out, [&] { return Draw(); });
  }

  double PDF(const Vector3d& w) const override {
    return value_[grid_.Cell(w.x, w.y, w.z)] * pdf_scale_;
  }

  std::vector<double> Expected(const DirectionGrid& grid, double total) const override {
    std::vector<double> p(value_.size());
    for (size_t k = 0; k < p.size(); ++k) p[k] = value_[k] * pdf_scale_ * grid_.cell_area();
    return OverlapCounts(grid_, p, grid, total);
  }

  size_t memory_bytes() const override {
    const size_t n = grid_.cells();
    // The values and the synthesis tables, then the CDFs or the alias table.
    const size_t basis = static_cast<size_t>(BasisCount(degree_));
    size_t bytes = n * sizeof(double) +
                   (grid_.rows * basis + grid_.columns * (2 * degree_ + 1)) * sizeof(double);
    if (use_alias_) {
      bytes += n * 2 * sizeof(uint32_t);
    } else {
      bytes += (n + 2 * grid_.rows + 1) * sizeof(double);
    }
    return bytes;
  }

 private:
  // Inverts a prefix sum: the interval i with cdf[i] <= u < cdf[i + 1] (skipping empty ones)
  // and where u falls within it, in [0, 1).
  static size_t Invert(const double* cdf, size_t n, double u, double& fraction) {
    const size_t i = std::min<size_t>(std::upper_bound(cdf, cdf + n + 1, u) - cdf, n) - 1;
    const double width = cdf[i + 1] - cdf[i];
    fraction = width > 0 ? std::clamp((u - cdf[i]) / width, 0.0, std::nextafter(1.0, 0.0)) : 0;
    return i;
  }

  bool hemisphere() const { return grid_.domain == Domain::kHemisphere; }

  // A cell, and a point uniform within it: z = 1 - (r + du) dz, phi = (c + dv) dphi.
  UnitSquareDraw Draw() {
    size_t cell;
    double du, dv;
    size_t r, c;
    if (use_alias_) {
      cell = table_.Sample(rng_.Next());
      const uint64_t bits = rng_.Next();
      du = static_cast<double>(bits >> 32) * 0x1p-32;  // 32 bits each within the cell
      dv = static_cast<double>(bits & 0xFFFFFFFFull) * 0x1p-32;
      r = cell / grid_.columns;
      c = cell % grid_.columns;
    } else {
      const size_t columns = grid_.columns;
      r = Invert(marginal_.data(), grid_.rows, UnitDouble(rng_.Next()) * marginal_.back(), du);
      const double* cdf = &row_cdf_[r * (columns + 1)];
      c = Invert(cdf, columns, UnitDouble(rng_.Next()) * cdf[columns], dv);
      cell = r * columns + c;
    }
    return {(static_cast<double>(r) + du) / grid_.rows,
            (static_cast<double>(c) + dv) / grid_.columns, value_[cell] * pdf_scale_};
  }

  int degree_;
  bool use_alias_;
  DirectionGrid grid_;
  Xorshift64Star rng_;
  std::optional<detail::RingSynthesis> synthesis_;
  std::vector<double> value_;
  double pdf_scale_ = 0;
  std::vector<double> row_cdf_, marginal_;  // (columns + 1) per row; rows + 1
  detail::AliasTable table_;
};

}  // namespace

std::unique_ptr<Method> MakeTabulated(const MethodOptions& options, bool alias) {
  return std::make_unique<TabulatedMethod>(options, alias);
}

}  // namespace shs::peers
