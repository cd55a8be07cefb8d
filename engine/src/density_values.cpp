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

namespace {

// Z+ on the first pdf that needs it (computed, or waited for), its inverse then kept by the
// proposal.
[[gnu::noinline]] double KeepInversePositiveMass(const Density& density) {
  const double z = density.NormalizedPositiveMass();
  density.proposal_density().KeepPositiveMass(z);
  return 1 / z;
}

// 1 / Z+, which the proposal keeps (Density's layout is the 3.x ABI's): a load once known. A
// file-local function, so that it inlines into PDF, where a member of the exported (and so,
// under -fPIC, interposable) Density would stay a call.
double InversePositiveMass(const Density& density) {
  const double known = density.proposal_density().inverse_positive_mass();
  return known >= 0 ? known : KeepInversePositiveMass(density);
}

// The batch pdfs: out[k] = pdf(k), or 0 below a hemisphere's horizon, written after z[k] is
// read (so that `out` may be one of the inputs).
template <class Pdf>
void WritePDFs(Domain domain, std::span<const double> z, std::span<double> out, Pdf pdf) {
  const bool hemisphere = domain == Domain::kHemisphere;
  for (size_t k = 0; k < out.size(); ++k) out[k] = hemisphere && z[k] < 0 ? 0.0 : pdf(k);
}

}  // namespace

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
    return 0.5 * (f + std::fabs(f)) * InversePositiveMass(*this);
  }
  if (mode_ == SampleMode::kPaper) {
    throw Error(ErrorCode::kUnsupported,
                "Density::PDF: the paper's pdf depends on the basis function a sample came "
                "from, not on its direction alone");
  }
  return proposal_density_->EvaluateG(w) * proposal_density_->inverse_mass();
}

void Density::TargetPDF(std::span<const double> x, std::span<const double> y,
                        std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::TargetPDF", "out", out.size(), x.size());
  const double mass = NormalizedPositiveMass();
  // (f + |f|) / 2 equals max(f, 0) and, unlike std::max, is no branch on f's sign (which a
  // density with negative lobes would mispredict).
  WritePDFs(domain(), z, out, [&](size_t k) { return 0.5 * (f[k] + std::fabs(f[k])) / mass; });
}

void Density::ProposalPDF(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::ProposalPDF", "out", out.size(), x.size());
  const double mass = NormalizedProposalMass();
  WritePDFs(domain(), z, out, [&](size_t k) { return g[k] / mass; });
}

}  // namespace shs
