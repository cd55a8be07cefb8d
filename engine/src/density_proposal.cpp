// Density's proposal: the signed lobes, the kernels, the tent or the bound, built once the
// constructor (density.cpp) has chosen it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "proposal/kernel_grid.h"
#include "proposal/proposal.h"
#include "shs/density.h"
#include "shs/error.h"
#include "validate.h"

namespace shs {

void Density::BuildLobes(std::vector<Lobe> lobes, double lobe_mass) {
  // W and the largest g, in the caller's scale, must be finite for ProposalMass, Evaluate and
  // EvaluateProposal to be (the samples and pdfs are scale-free and would be anyway).
  double peak = 0;
  for (const Lobe& lobe : lobes)
    peak += std::fabs(coeffs_[BasisIndex(lobe.l, lobe.m)]) * lobe.bound;
  if (!std::isfinite(lobe_mass * scale_) || !std::isfinite(peak * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "coefficients up to " + detail::Format(LargestCoefficient()) +
                     " in magnitude make f overflow double (its bound is " +
                     detail::Format(peak / NormalizedLargest()) + " times that)");
  }
  proposal_density_ = detail::MakeLobeProposal(domain(), degree(), coeffs_, std::move(lobes));
}

void Density::BuildKernels() {
  auto kernels = std::make_shared<const detail::KernelProposal>(
      detail::GetKernelTable(degree()), coeffs_, static_cast<uint32_t>(set_->FindKernel()));
  if (!std::isfinite(kernels->mass() * scale_) || !std::isfinite(kernels->Peak() * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "coefficients up to " + detail::Format(LargestCoefficient()) +
                     " in magnitude make the kernel proposal overflow double");
  }
  proposal_ = Proposal::kKernels;
  proposal_density_ = std::move(kernels);
}

uint32_t Density::UniformLobe(const char* proposal) const {
  const int stored = set_->FindSlot(0);  // Y_0^0+: its candidates are the draws' uniforms
  if (stored < 0) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 std::string("the ") + proposal +
                     " proposal draws its uniforms from lobe Y_0^0+, which the set did not bake");
  }
  return static_cast<uint32_t>(stored);
}

void Density::CheckProposalMass(const char* proposal, double mass) const {
  if (!std::isfinite(mass * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "coefficients up to " + detail::Format(LargestCoefficient()) +
                     " in magnitude make the " + proposal + " proposal overflow double");
  }
}

void Density::BuildTent(int rings) {
  auto tent = detail::MakeTentProposal(domain(), degree(), coeffs_, UniformLobe("tent"), rings);
  CheckProposalMass("tent", tent->mass());
  proposal_ = Proposal::kTent;
  tent_rings_ = rings;
  proposal_density_ = std::move(tent);
}

void Density::BuildBound(int rings) {
  auto bound = detail::MakeBoundProposal(domain(), degree(), coeffs_, UniformLobe("bound"), rings);
  CheckProposalMass("bound", bound->mass());
  // The squeeze's mass is a lower bound of Z+, closer than int f.
  positive_estimate_ = std::max(positive_estimate_, bound->PositiveLowerBound());
  proposal_ = Proposal::kBound;
  bound_rings_ = rings;
  proposal_density_ = std::move(bound);
}

}  // namespace shs
