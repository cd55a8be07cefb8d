#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <tuple>

#include "proposal/proposal.h"
#include "shs/error.h"
#include "shs/rng.h"
#include "simd/basis.h"
#include "simd/directions.h"
#include "simd/rows.h"
#include "simd/tent.h"
#include "validate.h"

namespace shs::detail {
namespace {

// What the nodes' f needs besides the coefficients, per domain, degree and ring count: on each
// ring the normalized Legendre values Pbar_l^m (the basis at azimuth 0, m >= 0), stored per
// order m as rows l = m .. L of ring values; and per azimuth the trigonometric rows 1,
// cos(m phi_j), sin(m phi_j) (m = 1 .. L). f at node (i, j) is then
// sum_m (A_m cos m phi_j + B_m sin m phi_j), A_m = sum_l c_{l,m} Pbar_l^m(z_i) and B_m the same
// with c_{l,-m}: (R + 1) (L + 1)^2 + (R + 1) P (2L + 1) multiply-adds.
struct TentTables {
  TentTables(bool hemisphere, int degree, int rings) {
    const auto count = static_cast<size_t>(rings) + 1,
               basis = static_cast<size_t>(BasisCount(degree));
    std::vector<double> u(count), v(count, 0.0), x(count), y(count), z(count),
        values(basis * count);
    for (size_t i = 0; i < count; ++i) u[i] = static_cast<double>(i) / rings;
    simd::MapDirections<double>(hemisphere, count, u.data(), v.data(), x.data(), y.data(),
                                z.data());
    simd::EvalBasis<double>(hemisphere, degree, count, x.data(), y.data(), z.data(), values.data(),
                            count);
    for (int m = 0; m <= degree; ++m) {
      order_start.push_back(legendre.size());
      for (int l = m; l <= degree; ++l) {
        const double* row = values.data() + static_cast<size_t>(BasisIndex(l, m)) * count;
        legendre.insert(legendre.end(), row, row + count);
      }
    }
    const auto azimuths = 2 * static_cast<size_t>(rings);
    trig.assign((2 * static_cast<size_t>(degree) + 1) * azimuths, 1.0);
    for (int m = 1; m <= degree; ++m) {
      for (size_t j = 0; j < azimuths; ++j) {
        const double phi = 2 * std::numbers::pi * static_cast<double>(j) / azimuths * m;
        trig[(2 * static_cast<size_t>(m) - 1) * azimuths + j] = std::cos(phi);
        trig[2 * static_cast<size_t>(m) * azimuths + j] = std::sin(phi);
      }
    }
  }
  std::vector<size_t> order_start;  // order m's rows begin at legendre[order_start[m]]
  std::vector<double> legendre, trig;
};

const TentTables& GetTentTables(bool hemisphere, int degree, int rings) {
  static std::mutex mutex;
  static std::map<std::tuple<bool, int, int>, std::unique_ptr<const TentTables>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[{hemisphere, degree, rings}];
  if (!entry) entry = std::make_unique<const TentTables>(hemisphere, degree, rings);
  return *entry;
}

// The tent mixture. The grid lies in the candidates' uniforms (u, v), where direction (u, v) is
// z = 1 - 2u (sphere) or 1 - u (hemisphere) and phi = 2 pi v, so that solid angle is
// J du dv with J = 4 pi or 2 pi: rings u_i = i / R, i = 0 .. R (the pole, then the other pole
// or the rim), azimuths v_j = j / P, P = 2R. Node (i, j) holds f+ there; g is the bilinear
// interpolant of the nodes, the sum over nodes of f+_ij hat_i(u) hat_j(v), so a draw picks node
// (i, j) by its mass J f+_ij w_i / (R P) (w_i = 1/2 on the edge rings, whose hat is halved)
// and samples its tent, reflected into [0, 1] on the edge rings.
class TentProposal final : public ProposalDensity {
 public:
  TentProposal(Domain domain, int degree, std::span<const double> coeffs, uint32_t stored,
               int rings)
      : degree_(degree), rings_(rings), azimuths_(2 * rings), coeffs_(coeffs, coeffs.size()) {
    hemisphere_ = domain == Domain::kHemisphere;
    jacobian_ = (hemisphere_ ? 2 : 4) * std::numbers::pi;
    NodeValues();
    // The entries are the nodes where f+ > 0 (the others would never be drawn), by mass.
    const auto azimuths = static_cast<size_t>(azimuths_);
    const double cell = jacobian_ / (static_cast<double>(rings_) * azimuths_);
    std::vector<double> masses(values_.size());
    nodes_.resize(values_.size());
    size_t entries = 0;
    double mass = 0;
    for (size_t ring = 0, node = 0; ring <= static_cast<size_t>(rings_); ++ring) {
      const bool edge = ring == 0 || ring == static_cast<size_t>(rings_);
      const double scale = cell * (edge ? 0.5 : 1.0);
      for (size_t j = 0; j < azimuths; ++j, ++node) {
        // Branch-free: every node is written, the next slot taken only where f+ > 0.
        masses[entries] = values_[node] * scale;
        nodes_[entries] = static_cast<uint32_t>(node);
        mass += masses[entries];
        entries += values_[node] > 0;
      }
    }
    mass_ = mass;
    masses.resize(entries);
    nodes_.resize(entries);
    if (!(mass_ > 0)) {
      Fail(ErrorCode::kInvalidArgument, "Density",
           "the tent proposal's " + std::to_string(values_.size()) +
               " nodes all miss the positive part of f (" + std::to_string(rings_) +
               " rings): use more rings");
    }
    SetEntries(
        masses.size(), [&](size_t j) { return masses[j]; },
        std::vector<uint32_t>(masses.size(), stored));
  }

  Proposal kind() const override { return Proposal::kTent; }
  bool places_in_lobe_frame() const override { return false; }

  void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
             float* x, float* y, float* z, const ProposalScratch&) const override {
    simd::TentSamples<float>(hemisphere_, hashed, Grid(), n, picked, a, b, x, y, z, nullptr);
  }
  void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
             double* x, double* y, double* z, const ProposalScratch&) const override {
    simd::TentSamples<double>(hemisphere_, hashed, Grid(), n, picked, a, b, x, y, z, nullptr);
  }
  // The draw knows its cell: g without atan2.
  bool PlaceWithG(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                  const uint64_t* b, float* x, float* y, float* z, float* g,
                  const ProposalScratch&) const override {
    simd::TentSamples<float>(hemisphere_, hashed, Grid(), n, picked, a, b, x, y, z, g);
    return true;
  }
  bool PlaceWithG(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                  const uint64_t* b, double* x, double* y, double* z, double* g,
                  const ProposalScratch&) const override {
    simd::TentSamples<double>(hemisphere_, hashed, Grid(), n, picked, a, b, x, y, z, g);
    return true;
  }

  void EvaluateFG(size_t n, const float* x, const float* y, const float* z, float* f, float* g,
                  const ProposalScratch& s) const override {
    EvaluateFGInDouble(n, x, y, z, f, g, s);
  }
  void EvaluateFG(size_t n, const double* x, const double* y, const double* z, double* f, double* g,
                  const ProposalScratch&) const override {
    simd::EvalDensityProposal<double>(hemisphere_, degree_, coeffs_.data(), n, x, y, z, f, g);
    for (size_t i = 0; i < n; ++i) g[i] = Interpolant(x[i], y[i], z[i]);
  }
  void EvaluateFG(const Vector3d& w, double& f, double& g) const override {
    double lobes;
    simd::EvalDensityOne(hemisphere_, degree_, coeffs_.data(), nullptr, w.x, w.y, w.z, &f, &lobes);
    g = Interpolant(w.x, w.y, w.z);
  }

 private:
  // f+ at every node, ring by ring: the rings' Fourier amplitudes (2L + 1 row combinations
  // over the rings), then each ring's trigonometric sum at all azimuths (one more).
  void NodeValues() {
    const TentTables& tables = GetTentTables(hemisphere_, degree_, rings_);
    const auto rings = static_cast<size_t>(rings_) + 1, azimuths = static_cast<size_t>(azimuths_);
    const auto orders = 2 * static_cast<size_t>(degree_) + 1;
    std::vector<double> amplitudes(orders * rings), weights(static_cast<size_t>(degree_) + 1),
        ring_amplitudes(orders);
    for (int m = 0; m <= degree_; ++m) {
      const double* rows = tables.legendre.data() + tables.order_start[m];
      const auto count = static_cast<size_t>(degree_) - static_cast<size_t>(m) + 1;
      for (int sign = m == 0 ? 1 : -1; sign <= 1; sign += 2) {
        for (int l = m; l <= degree_; ++l) weights[l - m] = coeffs_.data()[BasisIndex(l, sign * m)];
        const size_t row = m == 0 ? 0 : 2 * static_cast<size_t>(m) - (sign > 0 ? 1 : 0);
        simd::RowCombination(count, rings, weights.data(), rows, amplitudes.data() + row * rings);
      }
    }
    values_.resize(rings * azimuths);
    for (size_t i = 0; i < rings; ++i) {
      for (size_t r = 0; r < orders; ++r) ring_amplitudes[r] = amplitudes[r * rings + i];
      simd::RowCombination(orders, azimuths, ring_amplitudes.data(), tables.trig.data(),
                           values_.data() + i * azimuths);
    }
    for (double& value : values_) value = std::max(value, 0.0);
  }

  // g at a direction: its (u, v), its cell, the bilinear blend of the cell's corners.
  double Interpolant(double x, double y, double z) const {
    if (hemisphere_ && z < 0) return 0;
    const double u = std::clamp(hemisphere_ ? 1 - z : 0.5 * (1 - z), 0.0, 1.0);
    double v = std::atan2(y, x) / (2 * std::numbers::pi);
    if (v < 0) v += 1;
    const double su = u * rings_, sv = v * azimuths_;
    const int i = std::min(static_cast<int>(su), rings_ - 1);
    const int j = std::min(static_cast<int>(sv), azimuths_ - 1);
    const double s = su - i, t = sv - j;
    const int j1 = j + 1 == azimuths_ ? 0 : j + 1;
    const double* lower = values_.data() + static_cast<size_t>(i) * azimuths_;
    const double* upper = lower + azimuths_;
    return (1 - s) * ((1 - t) * lower[j] + t * lower[j1]) +
           s * ((1 - t) * upper[j] + t * upper[j1]);
  }

  simd::TentGrid Grid() const { return {values_.data(), nodes_.data(), rings_, azimuths_}; }

  int degree_, rings_, azimuths_;
  double jacobian_ = 0;
  PaddedCoefficients coeffs_;
  std::vector<double> values_;   // f+ at node (i, j), i * P + j
  std::vector<uint32_t> nodes_;  // the node of each entry
};

}  // namespace

int DefaultTentRings(int degree) {
  return std::max(10, static_cast<int>(std::ceil(1.25 * (degree + 1))));
}

std::shared_ptr<const ProposalDensity> MakeTentProposal(Domain domain, int degree,
                                                        std::span<const double> coeffs,
                                                        uint32_t stored, int rings) {
  return std::make_shared<const TentProposal>(domain, degree, coeffs, stored, rings);
}

}  // namespace shs::detail
