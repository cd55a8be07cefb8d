// Density's values and pdfs, at one direction and in batches, and Z+ on its first use.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <span>
#include <vector>

#include "proposal/proposal.h"
#include "shs/density.h"
#include "shs/positive_part.h"
#include "validate.h"

namespace shs {

double Density::NormalizedProposalMass() const { return proposal_density_->mass(); }

double Density::EstimatedAcceptance() const {
  return std::min(1.0, positive_estimate_ / NormalizedProposalMass());
}

std::span<const Density::Lobe> Density::lobes() const { return proposal_density_->lobes(); }

double Density::NormalizedPositiveMass() const {
  // Read atomically: a pdf per direction must not pay for call_once once Z+ is known.
  const double known = std::atomic_ref<double>(positive_mass_).load(std::memory_order_acquire);
  return known >= 0 ? known : ComputePositiveMass();
}

double Density::ComputePositiveMass() const {
  const std::atomic_ref<double> mass(positive_mass_);
  std::call_once(*positive_once_, [&] {
    if (mass.load(std::memory_order_relaxed) < 0) {
      mass.store(IntegratePositivePart(domain(), degree(), coeffs_), std::memory_order_release);
    }
  });
  return mass.load(std::memory_order_acquire);
}

// 1 / Z+, which the proposal keeps (Density's layout is the 3.x ABI's).
double Density::InversePositiveMass() const {
  const double known = proposal_density_->inverse_positive_mass();
  if (known >= 0) [[likely]] {
    return known;
  }
  const double z = NormalizedPositiveMass();
  proposal_density_->KeepPositiveMass(z);
  return 1 / z;
}

// The coefficients were validated at construction; only the directions are checked here.
void Density::EvaluateFG(std::span<const double> x, std::span<const double> y,
                         std::span<const double> z, std::span<double> f,
                         std::span<double> g) const {
  detail::CheckDirections<double>("Density", {x, y, z});
  proposal_density_->EvaluateFG(x.size(), x.data(), y.data(), z.data(), f.data(), g.data(), {});
}

double Density::Evaluate(const Vector3d& w) const {
  detail::CheckDirection("Density", w);
  return proposal_density_->EvaluateF(w) * scale_;
}

double Density::EvaluateProposal(const Vector3d& w) const {
  detail::CheckDirection("Density", w);
  return proposal_density_->EvaluateG(w) * scale_;
}

double Density::PDF(const Vector3d& w) const {
  detail::CheckDirection("Density", w);
  if (domain_ == Domain::kHemisphere && w.z < 0) return 0;
  if (mode_ == SampleMode::kExact) {
    // f+ without a branch on f's sign, which a density with negative lobes would mispredict
    // (the compiler makes std::max one): (f + |f|) / 2 is exact, f + f cannot overflow for
    // coefficients scaled to [1, 2).
    const double f = proposal_density_->EvaluateF(w);
    const double positive = 0.5 * (f + std::fabs(f));
    // 1 / Z+ is known after the first call: read it inline.
    const double known = proposal_density_->inverse_positive_mass();
    return positive * (known >= 0 ? known : InversePositiveMass());
  }
  if (mode_ == SampleMode::kPaper) {
    throw Error(ErrorCode::kUnsupported,
                "Density::PDF: the paper's pdf depends on the basis function a sample came "
                "from, not on its direction alone");
  }
  return proposal_density_->EvaluateG(w) * proposal_density_->inverse_mass();
}

// The batch pdfs, written once per direction after its z is read (so that `out` may be one of
// the inputs). The positive part is (f + |f|) / 2, which equals max(f, 0) and, unlike
// std::max, is no branch on f's sign (which a density with negative lobes would mispredict).
void Density::TargetPDF(std::span<const double> x, std::span<const double> y,
                        std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::TargetPDF", "out", out.size(), x.size());
  const double mass = NormalizedPositiveMass();
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) {
    const double pdf = 0.5 * (f[k] + std::fabs(f[k])) / mass;
    out[k] = hemisphere && z[k] < 0 ? 0.0 : pdf;
  }
}

void Density::ProposalPDF(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::ProposalPDF", "out", out.size(), x.size());
  const double mass = NormalizedProposalMass();
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) out[k] = hemisphere && z[k] < 0 ? 0.0 : g[k] / mass;
}

}  // namespace shs
