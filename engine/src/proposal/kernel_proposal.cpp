#include <cmath>

#include "proposal/kernel_grid.h"
#include "proposal/proposal.h"
#include "simd/basis.h"
#include "simd/directions.h"

namespace shs::detail {

KernelProposal::KernelProposal(const KernelTable& table, std::span<const double> coeffs,
                               uint32_t stored)
    : table_(&table), degree_(table.grid.kernel().degree()) {
  const KernelGrid& grid = table.grid;
  weights_.resize(static_cast<size_t>(grid.centre_count()));
  grid.Weights(coeffs, weights_);
  mass_ = grid.ProposalMass(weights_);
  // g's coefficients A |a|, and the alias table over centres by |a_j| int K.
  std::vector<double> entries(weights_.size());
  for (size_t j = 0; j < weights_.size(); ++j) entries[j] = std::fabs(weights_[j]);
  const auto size = static_cast<size_t>(BasisCount(degree_));
  g_coeffs_ = PaddedCoefficients(size);
  grid.Coefficients(entries, g_coeffs_.span());
  SetCoefficients(Domain::kSphere, BasisDegree(static_cast<int>(coeffs.size()) - 1), coeffs, size);
  g_coeffs_float_.assign(g_coeffs_.span().begin(), g_coeffs_.span().end());
  f_coeffs_float_.assign(f_coeffs_.span().begin(), f_coeffs_.span().end());
  const double kernel_mass = grid.kernel().Mass();
  SetEntries(
      entries.size(), [&](size_t j) { return entries[j] * kernel_mass; },
      [&](size_t) { return stored; });
}

double KernelProposal::Peak() const {
  const ZonalKernel& kernel = table_->grid.kernel();
  return mass_ / kernel.Mass() * kernel.Bound();
}

// Samples of the kernel about +z, mapped in double, turned into the frames of the centres.
template <typename T>
void KernelProposal::PlaceIn(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                             const uint64_t* b, T* x, T* y, T* z, const ProposalScratch& s) const {
  simd::CandidateDirections<double>(false, hashed, n, a, b, s.x, s.y, s.z);
  const KernelFrame* frames = table_->frames.data();
  for (size_t i = 0; i < n; ++i) {
    const KernelFrame& f = frames[picked[i]];
    const double u = s.x[i], v = s.y[i], w = s.z[i];
    x[i] = static_cast<T>(u * f.t.x + v * f.b.x + w * f.n.x);
    y[i] = static_cast<T>(u * f.t.y + v * f.b.y + w * f.n.y);
    z[i] = static_cast<T>(u * f.t.z + v * f.b.z + w * f.n.z);
  }
}

void KernelProposal::Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                           const uint64_t* b, float* x, float* y, float* z,
                           const ProposalScratch& scratch) const {
  PlaceIn(hashed, n, picked, a, b, x, y, z, scratch);
}

void KernelProposal::Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                           const uint64_t* b, double* x, double* y, double* z,
                           const ProposalScratch& scratch) const {
  PlaceIn(hashed, n, picked, a, b, x, y, z, scratch);
}

// f and g in one pass over the basis of the kernel's degree (<= 33, in float's range).
void KernelProposal::EvaluateFG(size_t n, const float* x, const float* y, const float* z, float* f,
                                float* g, const ProposalScratch&) const {
  simd::EvalDensityMixture<float>(false, degree_, f_coeffs_float_.data(), g_coeffs_float_.data(), n,
                                  x, y, z, f, g);
}

void KernelProposal::EvaluateFG(size_t n, const double* x, const double* y, const double* z,
                                double* f, double* g, const ProposalScratch&) const {
  simd::EvalDensityMixture<double>(false, degree_, f_coeffs_.data(), g_coeffs_.data(), n, x, y, z,
                                   f, g);
}

}  // namespace shs::detail

namespace shs::detail {

void KernelProposal::EvaluateFG(const Vector3d& w, double& f, double& g) const {
  simd::EvalDensityOne(false, degree_, f_coeffs_.data(), g_coeffs_.data(), w.x, w.y, w.z, &f, &g);
}

}  // namespace shs::detail
