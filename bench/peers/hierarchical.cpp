// Hierarchical sample warping (Jarosz, Carr and Jensen 2009, "Importance Sampling Spherical
// Harmonics"): a quadtree over (cos theta, phi), depth D. Every node's integral of every basis
// function is tabulated once per degree; for a coefficient vector the integral of f over a
// node is then a dot product, and a sample descends from the root choosing among four children
// in proportion to their integrals, negatives clamped to zero, ending uniform in a leaf.
//
// The basis integrals separate: Y_l^m = Theta_l^|m|(z) trig_m(phi), so a node's integral is a
// band integral in z times an interval integral in phi (the engine's cell integrals). Per level a
// sample costs two sums over the coefficients (one per child row) and four short dot products over
// m: O(D (L+1)^2), and nothing per vector. Where the four clamped integrals are all zero it picks
// uniformly.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "numerics/cell_integrals.h"
#include "peers/grid.h"
#include "shs/error.h"
#include "shs/rng.h"

namespace shs::peers {
namespace {

class HierarchicalMethod final : public Method {
 public:
  explicit HierarchicalMethod(const MethodOptions& options)
      : domain_(options.domain), degree_(options.degree), rng_(options.stream, 11) {
    depth_ = options.depth;
    if (depth_ == 0) {
      while ((1 << depth_) < 4 * (degree_ + 1)) ++depth_;
    }
    if (depth_ < 1 || depth_ > 12) {
      throw Error(ErrorCode::kInvalidArgument,
                  "hierarchical: depth " + std::to_string(depth_) + " is outside [1, 12]");
    }
    leaves_ = {domain_, 1 << depth_, 1 << depth_};
    // Basis functions grouped by m (m = -L..L, l = |m|..L), so that a row's sums per m are
    // contiguous dot products.
    const int n = BasisCount(degree_), terms = 2 * degree_ + 1;
    begin_.push_back(0);
    for (int m = -degree_; m <= degree_; ++m) {
      for (int l = std::abs(m); l <= degree_; ++l) order_.push_back(BasisIndex(l, m));
      begin_.push_back(static_cast<int>(order_.size()));
    }
    band_.resize(depth_ + 1);
    interval_.resize(depth_ + 1);
    for (int k = 0; k <= depth_; ++k) {
      band_[k].assign(static_cast<size_t>(n) << k, 0.0);
      interval_[k].assign(static_cast<size_t>(terms) << k, 0.0);
    }
    TabulateLeaves();
    for (int k = depth_ - 1; k >= 0; --k) {
      for (size_t j = 0; j < band_[k].size(); ++j) {
        const size_t row = j / n, i = j % n;
        band_[k][j] = band_[k + 1][2 * row * n + i] + band_[k + 1][(2 * row + 1) * n + i];
      }
      for (size_t j = 0; j < interval_[k].size(); ++j) {
        const size_t column = j / terms, t = j % terms;
        interval_[k][j] = interval_[k + 1][2 * column * terms + t] +
                          interval_[k + 1][(2 * column + 1) * terms + t];
      }
    }
  }

  void SetCoefficients(std::span<const double> coeffs) override {
    CheckCoefficients("hierarchical", degree_, coeffs);
    coeffs_.resize(order_.size());
    for (size_t j = 0; j < order_.size(); ++j) coeffs_[j] = coeffs[order_[j]];
  }

  void Sample(std::span<DirectionSample<float>> out) override {
    FillSamples(out, [&] { return Draw(); });
  }
  void SampleDirections(std::span<Vector3f> out) override {
    FillDirections(out, [&] { return Draw(); });
  }

  double PDF(const Vector3d& w) const override {
    const size_t leaf = leaves_.Cell(w.x, w.y, w.z);
    const int row = static_cast<int>(leaf / leaves_.columns);
    const int column = static_cast<int>(leaf % leaves_.columns);
    double p = 1;
    for (int k = 1; k <= depth_; ++k) {
      double child[4];
      const int shift = depth_ - k;
      Children(k, (row >> shift) / 2, (column >> shift) / 2, child);
      const int j = 2 * ((row >> shift) & 1) + ((column >> shift) & 1);
      p *= child[j];
    }
    return p / leaves_.cell_area();
  }

  std::vector<double> Expected(const DirectionGrid& grid, double total) const override {
    // Leaf probabilities, level by level from the root.
    std::vector<double> p(1, 1.0);
    for (int k = 1; k <= depth_; ++k) {
      const int side = 1 << k;
      std::vector<double> next(static_cast<size_t>(side) * side, 0.0);
      for (int r = 0; r < side / 2; ++r) {
        for (int c = 0; c < side / 2; ++c) {
          const double parent = p[static_cast<size_t>(r) * (side / 2) + c];
          if (parent == 0) continue;
          double child[4];
          Children(k, r, c, child);
          for (int j = 0; j < 4; ++j) {
            next[static_cast<size_t>(2 * r + j / 2) * side + 2 * c + j % 2] = parent * child[j];
          }
        }
      }
      p = std::move(next);
    }
    return OverlapCounts(leaves_, p, grid, total);
  }

  size_t memory_bytes() const override {
    size_t values = coeffs_.size();
    for (int k = 0; k <= depth_; ++k) values += band_[k].size() + interval_[k].size();
    return values * sizeof(double) + order_.size() * sizeof(int);
  }

 private:
  void TabulateLeaves() {
    const int n = BasisCount(degree_), terms = 2 * degree_ + 1, side = 1 << depth_;
    // The engine's separable cell integrals (engine/src/numerics/cell_integrals.h), band by band
    // and interval by interval; tests/peers_test.cpp checks them against brute force.
    std::vector<double> band(static_cast<size_t>(n));
    for (int r = 0; r < side; ++r) {
      detail::PolarBandIntegrals(domain_, degree_, 1 - (r + 1) * leaves_.dz(), 1 - r * leaves_.dz(),
                                 band);
      double* out = &band_[depth_][static_cast<size_t>(r) * n];
      for (size_t j = 0; j < order_.size(); ++j) out[j] = band[order_[j]];
    }
    for (int c = 0; c < side; ++c) {
      detail::AzimuthIntegrals(
          degree_, c * leaves_.dphi(), (c + 1) * leaves_.dphi(),
          {&interval_[depth_][static_cast<size_t>(c) * terms], static_cast<size_t>(terms)});
    }
  }

  // The four children of node (row, column) of level k - 1, as probabilities: row-major
  // (upper row first), clamped integrals normalized, uniform if all are zero.
  void Children(int k, int row, int column, double child[4]) const {
    const size_t n = order_.size(), terms = 2 * degree_ + 1;
    const double* upper = &band_[k][2 * row * n];
    const double* lower = upper + n;
    const double* left = &interval_[k][2 * column * terms];
    const double* right = left + terms;
    double sum[4] = {0, 0, 0, 0};
    for (size_t t = 0; t < terms; ++t) {
      double a = 0, b = 0;
      for (int j = begin_[t]; j < begin_[t + 1]; ++j) {
        a += coeffs_[j] * upper[j];
        b += coeffs_[j] * lower[j];
      }
      sum[0] += a * left[t];
      sum[1] += a * right[t];
      sum[2] += b * left[t];
      sum[3] += b * right[t];
    }
    double total = 0;
    for (double& s : sum) total += (s = std::max(s, 0.0));
    for (int j = 0; j < 4; ++j) child[j] = total > 0 ? sum[j] / total : 0.25;
  }

  DirectionSample<double> Draw() {
    int row = 0, column = 0;
    double p = 1;
    for (int k = 1; k <= depth_; ++k) {
      double child[4];
      Children(k, row, column, child);
      const double u = UnitDouble(rng_.Next());
      int j = 0;
      for (double c = child[0]; j < 3 && u >= c;) c += child[++j];
      while (child[j] == 0) --j;  // rounding past the last non-empty child
      p *= child[j];
      row = 2 * row + j / 2;
      column = 2 * column + j % 2;
    }
    const uint64_t bits = rng_.Next();
    const double du = static_cast<double>(bits >> 32) * 0x1p-32;
    const double dv = static_cast<double>(bits & 0xFFFFFFFFull) * 0x1p-32;
    const Vector3d w = Direction(1 - (row + du) * leaves_.dz(), (column + dv) * leaves_.dphi());
    return {w.x, w.y, w.z, p / leaves_.cell_area()};
  }

  Domain domain_;
  int degree_, depth_ = 0;
  DirectionGrid leaves_;
  Xorshift64Star rng_;
  std::vector<int> order_, begin_;             // basis indices by m; segment starts
  std::vector<std::vector<double>> band_;      // [k][row * n + j]: z integral of order_[j]
  std::vector<std::vector<double>> interval_;  // [k][column * terms + m + L]
  std::vector<double> coeffs_;                 // in order_
};

}  // namespace

std::unique_ptr<Method> MakeHierarchical(const MethodOptions& options) {
  return std::make_unique<HierarchicalMethod>(options);
}

}  // namespace shs::peers
