#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "proposal/bound_grid.h"
#include "proposal/proposal.h"
#include "shs/error.h"
#include "shs/rng.h"
#include "simd/basis.h"
#include "simd/directions.h"
#include "simd/hash.h"
#include "validate.h"

namespace shs::detail {
namespace {

// Exact mode's certified bound (bound_grid.h): entry i P + j is cell (i, j), weighted by its
// bound B times its solid angle; a draw is uniform in solid angle over the cell (u between the
// rings' uniforms, phi across the cell), from the uniforms of stored lobe `stored` (Y_0^0+,
// whose candidates are all accepted). g is B on each cell.
class BoundProposal final : public ProposalDensity {
 public:
  BoundProposal(Domain domain, int degree, std::span<const double> coeffs, uint32_t stored,
                int rings, double margin_scale)
      : degree_(degree),
        columns_float_(Columns<float>(degree, coeffs)),
        columns_(Columns<double>(degree, coeffs)),
        cells_(MakeBoundCells(domain, degree, rings, coeffs, margin_scale)) {
    SetCoefficients(domain, degree, coeffs, coeffs.size());
    const auto r = static_cast<size_t>(cells_.rings), p = static_cast<size_t>(cells_.azimuths);
    const double width = 2 * std::numbers::pi / static_cast<double>(p) * (hemisphere_ ? 1 : 2);
    // The thread's own scratch, kept between vectors, except for grids too large to keep.
    constexpr size_t kKept = size_t{1} << 18;
    thread_local std::vector<double> kept;
    std::vector<double> large;
    std::vector<double>& masses = r * p <= kKept ? kept : large;
    masses.resize(r * p);
    double mass = 0, squeeze = 0;
    for (size_t i = 0; i < r; ++i) {
      const double area = (cells_.u[i + 1] - cells_.u[i]) * width;
      for (size_t j = 0; j < p; ++j) {
        masses[i * p + j] = cells_.upper[i * p + j] * area;
        mass += masses[i * p + j];
        squeeze += std::max(cells_.lower[i * p + j], 0.0f) * area;
      }
    }
    mass_ = mass;
    squeeze_mass_ = squeeze;
    if (!(mass_ > 0)) {
      Fail(ErrorCode::kInvalidArgument, "Density",
           "the bound proposal's cells all miss the positive part of f");
    }
    SetEntries(
        masses, [&](size_t) { return stored; }, mass_);
    inv_azimuths_ = 1 / static_cast<double>(p);
  }

  Proposal kind() const override { return Proposal::kBound; }
  bool places_in_lobe_frame() const override { return false; }
  double PositiveLowerBound() const override { return squeeze_mass_; }

  void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
             float* x, float* y, float* z, const ProposalScratch& s) const override {
    PlaceIn<float>(hashed, n, picked, a, b, x, y, z, nullptr, nullptr, s);
  }
  void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
             double* x, double* y, double* z, const ProposalScratch& s) const override {
    PlaceIn<double>(hashed, n, picked, a, b, x, y, z, nullptr, nullptr, s);
  }
  bool PlaceWithBounds(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                       const uint64_t* b, float* x, float* y, float* z, float* g, float* squeeze,
                       const ProposalScratch& s) const override {
    PlaceIn<float>(hashed, n, picked, a, b, x, y, z, g, squeeze, s);
    return true;
  }
  bool PlaceWithBounds(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                       const uint64_t* b, double* x, double* y, double* z, double* g,
                       double* squeeze, const ProposalScratch& s) const override {
    PlaceIn<double>(hashed, n, picked, a, b, x, y, z, g, squeeze, s);
    return true;
  }

  void EvaluateFOnly(size_t n, const float* x, const float* y, const float* z,
                     float* f) const override {
    static_assert(kMaxBoundDegree <= kMaxDegree<float>);  // float's recurrence covers it
    simd::EvalDensity<float>(hemisphere_, degree_, columns_float_.data(), n, x, y, z, f);
  }
  void EvaluateFOnly(size_t n, const double* x, const double* y, const double* z,
                     double* f) const override {
    simd::EvalDensity<double>(hemisphere_, degree_, columns_.data(), n, x, y, z, f);
  }

  void EvaluateFG(size_t n, const float* x, const float* y, const float* z, float* f, float* g,
                  const ProposalScratch&) const override {
    EvaluateFOnly(n, x, y, z, f);
    for (size_t i = 0; i < n; ++i) g[i] = static_cast<float>(Bound(x[i], y[i], z[i]));
  }
  void EvaluateFG(size_t n, const double* x, const double* y, const double* z, double* f, double* g,
                  const ProposalScratch&) const override {
    EvaluateFOnly(n, x, y, z, f);
    for (size_t i = 0; i < n; ++i) g[i] = Bound(x[i], y[i], z[i]);
  }
  void EvaluateFG(const Vector3d& w, double& f, double& g) const override {
    f = EvaluateF(w);
    g = Bound(w.x, w.y, w.z);
  }
  double OwnG(const Vector3d& w) const override { return Bound(w.x, w.y, w.z); }

 private:
  template <typename T>
  static std::vector<T> Columns(int degree, std::span<const double> coeffs) {
    std::vector<T> columns(simd::DensityColumnsSize(degree));
    simd::MakeDensityColumns<T>(degree, coeffs.data(), columns.data());
    return columns;
  }

  // The cell of a direction: its ring from u by bisection of the rings' uniforms (the
  // sampler's own boundaries), its azimuth from phi.
  size_t CellOf(double x, double y, double z) const {
    const double u = std::clamp(hemisphere_ ? 1 - z : 0.5 * (1 - z), 0.0, 1.0);
    const auto ring = static_cast<size_t>(
        std::upper_bound(cells_.u.begin() + 1, cells_.u.end() - 1, u) - (cells_.u.begin() + 1));
    double v = std::atan2(y, x) / (2 * std::numbers::pi);
    if (v < 0) v += 1;
    const auto p = static_cast<size_t>(cells_.azimuths);
    const size_t j = std::min(static_cast<size_t>(v * static_cast<double>(p)), p - 1);
    return ring * p + j;
  }
  double Bound(double x, double y, double z) const {
    if (hemisphere_ && z < 0) return 0;
    return cells_.upper[CellOf(x, y, z)];
  }

  // Uniform in each picked cell: u between its rings' uniforms, v across its azimuths, mapped
  // as candidates are (simd::MapDirections); g and the squeeze from the cell when asked.
  template <typename T>
  void PlaceIn(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
               T* x, T* y, T* z, T* g, T* squeeze, const ProposalScratch& s) const {
    const auto p = static_cast<uint32_t>(cells_.azimuths);
    const double* rings = cells_.u.data();
    // The counter generator's uniforms hashed in lanes: Mix64 of a and of a + golden gamma.
    const uint64_t *first = a, *second = b;
    if (hashed) {
      uint64_t* h = s.words;
      for (size_t k = 0; k < n; ++k) h[n + k] = a[k] + kGoldenGamma;
      simd::Mix64Batch(n, a, h);
      simd::Mix64Batch(n, h + n, h + n);
      first = h;
      second = h + n;
    }
    for (size_t k = 0; k < n; ++k) {
      const uint32_t cell = picked[k];
      // cell / P by a multiply: (cell + 1/2) / P lies at least 1 / (2P) from an integer.
      const auto ring = static_cast<uint32_t>((cell + 0.5) * inv_azimuths_);
      const uint32_t j = cell - ring * p;
      const double du = UnitDouble(first[k]), dv = UnitDouble(second[k]);
      s.u[k] = rings[ring] + du * (rings[ring + 1] - rings[ring]);
      s.v[k] = (j + dv) * inv_azimuths_;
    }
    if (g != nullptr) {
      for (size_t k = 0; k < n; ++k) {
        g[k] = static_cast<T>(cells_.upper[picked[k]]);
        squeeze[k] = static_cast<T>(cells_.lower[picked[k]]);
      }
    }
    simd::MapDirections<T>(hemisphere_, n, s.u, s.v, x, y, z);
  }

  int degree_;
  std::vector<float> columns_float_;  // f's coefficients in simd::EvalDensity's column form
  std::vector<double> columns_;
  BoundCells cells_;
  double inv_azimuths_ = 0, squeeze_mass_ = 0;
};

}  // namespace

std::shared_ptr<const ProposalDensity> MakeBoundProposal(Domain domain, int degree,
                                                         std::span<const double> coeffs,
                                                         uint32_t stored, int rings,
                                                         double margin_scale) {
  return std::make_shared<const BoundProposal>(domain, degree, coeffs, stored, rings, margin_scale);
}

}  // namespace shs::detail
