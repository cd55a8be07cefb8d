#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "proposal/proposal.h"
#include "proposal/tent_grid.h"
#include "shs/error.h"
#include "shs/rng.h"
#include "simd/basis.h"
#include "simd/directions.h"
#include "simd/tent.h"
#include "validate.h"

namespace shs::detail {
namespace {

// W, the alias table's total too: four partial sums, not one chain of dependent adds (that
// chain was a third of the setup at L = 8).
double SumOfMasses(const double* m, size_t n) {
  double s[4] = {0, 0, 0, 0};
  size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    for (size_t i = 0; i < 4; ++i) s[i] += m[k + i];
  }
  for (; k < n; ++k) s[0] += m[k];
  return (s[0] + s[1]) + (s[2] + s[3]);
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
      : degree_(degree), rings_(rings), azimuths_(2 * rings) {
    SetCoefficients(domain, degree, coeffs, coeffs.size());
    NodeValues(domain);
    // Alias entry j is node j, nodes where f+ = 0 included: their weight 0 is never picked,
    // and leaving them in costs less than taking them out (a data-dependent store per node).
    const auto azimuths = static_cast<size_t>(azimuths_);
    // Solid angle is J du dv, J = 4 pi (sphere) or 2 pi: a node's hat covers J / (R P).
    const double jacobian = (hemisphere_ ? 2 : 4) * std::numbers::pi;
    const double cell = jacobian / (static_cast<double>(rings_) * azimuths_);
    // The thread's own scratch, kept between vectors, except for grids too large to keep.
    constexpr size_t kKept = size_t{1} << 16;
    thread_local std::vector<double> kept;
    std::vector<double> large;
    std::vector<double>& masses = values_.size() <= kKept ? kept : large;
    masses.resize(values_.size());
    for (size_t ring = 0; ring <= static_cast<size_t>(rings_); ++ring) {
      const bool edge = ring == 0 || ring == static_cast<size_t>(rings_);
      const double scale = cell * (edge ? 0.5 : 1.0);
      const double* value = values_.data() + ring * azimuths;
      double* mass = masses.data() + ring * azimuths;
      for (size_t j = 0; j < azimuths; ++j) mass[j] = value[j] * scale;
    }
    mass_ = SumOfMasses(masses.data(), masses.size());
    if (!(mass_ > 0)) {
      Fail(ErrorCode::kInvalidArgument, "Density",
           "the tent proposal's " + std::to_string(values_.size()) +
               " nodes all miss the positive part of f (" + std::to_string(rings_) +
               " rings): use more rings");
    }
    SetEntries(
        masses, [&](size_t) { return stored; }, mass_);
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
    simd::EvalDensityProposal<double>(hemisphere_, degree_, f_coeffs_.data(), n, x, y, z, f, g);
    for (size_t i = 0; i < n; ++i) g[i] = Interpolant(x[i], y[i], z[i]);
  }
  void EvaluateFG(const Vector3d& w, double& f, double& g) const override {
    f = EvaluateF(w);
    g = Interpolant(w.x, w.y, w.z);
  }
  double OwnG(const Vector3d& w) const override { return Interpolant(w.x, w.y, w.z); }

 private:
  // f+ at every node, ring by ring.
  void NodeValues(Domain domain) {
    values_.resize((static_cast<size_t>(rings_) + 1) * static_cast<size_t>(azimuths_));
    TentNodeValues(domain, degree_, rings_, f_coeffs_.span(), values_);
  }

  // g at a direction: the bilinear blend of its cell's corners.
  double Interpolant(double x, double y, double z) const {
    if (hemisphere_ && z < 0) return 0;
    double u, v;
    TentUV(hemisphere_, x, y, z, u, v);
    return TentBilinear(values_.data(), rings_, azimuths_, u, v);
  }

  simd::TentGrid Grid() const { return {values_.data(), rings_, azimuths_}; }

  int degree_, rings_, azimuths_;
  std::vector<double> values_;  // f+ at node (i, j), i * P + j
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
