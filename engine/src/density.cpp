// Density: its arguments checked, its coefficients scaled and pruned, its lobes listed and its
// proposal chosen; density_proposal.cpp builds the proposal, density_values.cpp holds the
// values and pdfs.
#include "shs/density.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "proposal/bound_grid.h"
#include "proposal/choice.h"
#include "proposal/kernel_grid.h"
#include "proposal/proposal.h"
#include "shs/error.h"
#include "shs/lobes.h"
#include "shs/positive_part.h"
#include "validate.h"

namespace shs {

namespace {

void CheckArguments(const SequenceSet* set, SampleMode mode, Proposal proposal,
                    double expected_samples, std::span<const double> coeffs) {
  constexpr const char* kWhere = "Density";
  if (set == nullptr) detail::Fail(ErrorCode::kInvalidArgument, kWhere, "no sequence set");
  if (mode != SampleMode::kMixture && mode != SampleMode::kExact && mode != SampleMode::kPaper) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown sample mode");
  }
  if (static_cast<int>(proposal) > static_cast<int>(Proposal::kBound)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown proposal");
  }
  if (proposal == Proposal::kTent && mode != SampleMode::kMixture) {
    detail::Fail(ErrorCode::kUnsupported, kWhere,
                 std::string("the tent proposal is a mixture-mode proposal, not for ") +
                     SampleModeName(mode) + " mode");
  }
  if (proposal == Proposal::kBound && mode != SampleMode::kExact) {
    detail::Fail(ErrorCode::kUnsupported, kWhere,
                 std::string("the bound proposal is an exact-mode proposal, not for ") +
                     SampleModeName(mode) + " mode");
  }
  if (!(expected_samples >= 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "expected sample count " + detail::Format(expected_samples) + " is below 1");
  }
  const int degree = set->degree();
  if (coeffs.size() != static_cast<size_t>(BasisCount(degree))) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 std::to_string(coeffs.size()) + " coefficients given, the set's degree " +
                     std::to_string(degree) + " needs " + std::to_string(BasisCount(degree)));
  }
  detail::CheckCoefficients(kWhere, degree, coeffs);
}

// R: 0 (the default rule) or 2 .. 1024, and only for the tent.
void CheckTentRings(Proposal proposal, int rings) {
  constexpr int kMostRings = 1024;
  if (rings == 0) return;
  if (proposal != Proposal::kTent) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "tent_rings " + std::to_string(rings) + " given for the " +
                     ProposalName(proposal) + " proposal (it is the tent's)");
  }
  if (rings < 2 || rings > kMostRings) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "tent_rings " + std::to_string(rings) + " is outside [2, 1024]");
  }
}

// R: 0 (the default rule), or only for the bound and within its grid's range (CheckBoundGrid).
void CheckBoundRings(Proposal proposal, int rings, int degree) {
  if (rings == 0) return;
  if (proposal != Proposal::kBound) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "bound_rings " + std::to_string(rings) + " given for the " +
                     ProposalName(proposal) + " proposal (it is the bound's)");
  }
  detail::CheckBoundGrid(degree, rings);
}

// A coefficient's lobe Y_i^{sign c_i}, if it has one (not for 0, nor for a negative c_0: Y_0
// is never negative), as a slot 2 i + sign.
int LobeSlot(std::span<const double> coeffs, size_t i) {
  const double c = coeffs[i];
  if (c == 0 || (i == 0 && c < 0)) return -1;
  return static_cast<int>(2 * i + (c > 0 ? 0 : 1));
}

// The weight |c_i| M_i of every coefficient's lobe, from the set or (for lobes it lacks) the
// moments; 0 for coefficients without a lobe.
std::vector<double> LobeWeights(const SequenceSet& set, std::span<const double> coeffs) {
  std::vector<double> weight(coeffs.size(), 0.0);
  for (size_t i = 0; i < coeffs.size(); ++i) {
    const int slot = LobeSlot(coeffs, i);
    if (slot < 0) continue;
    const int stored = set.FindSlot(static_cast<size_t>(slot));
    const int l = BasisDegree(static_cast<int>(i));
    const Sign sign = slot % 2 == 0 ? Sign::kPositive : Sign::kNegative;
    const double mass =
        stored >= 0 ? set.StoredMass(static_cast<size_t>(stored))
                    : GetLobeMoments(set.domain(), l, static_cast<int>(i) - l * (l + 1)).Mass(sign);
    weight[i] = std::fabs(coeffs[i]) * mass;
  }
  return weight;
}

}  // namespace

Density::Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
                 SampleMode mode, double prune, Proposal proposal, double expected_samples)
    : Density(std::move(set), coeffs, DensityOptions{mode, prune, proposal, expected_samples, 0}) {}

Density::Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
                 const DensityOptions& options)
    : set_(std::move(set)), mode_(options.mode) {
  constexpr const char* kWhere = "Density";
  const Proposal proposal = options.proposal;
  const double expected_samples = options.expected_samples;
  CheckArguments(set_.get(), mode_, proposal, expected_samples, coeffs);
  domain_ = set_->domain();
  degree_ = set_->degree();
  CheckTentRings(proposal, options.tent_rings);
  CheckBoundRings(proposal, options.bound_rings, degree_);
  detail::CheckCallerNs(kWhere, options.caller_ns);
  Normalize(coeffs, options.prune);
  std::string missing;
  double lobe_mass = 0;
  const bool lobes_unused =
      proposal == Proposal::kKernels || proposal == Proposal::kTent || proposal == Proposal::kBound;
  std::vector<Lobe> lobes = ListLobes(coeffs, lobes_unused, missing, lobe_mass);
  // With c_0 >= 0, f integrates to c_0 sqrt(area) >= 0 and is not identically 0, so it is
  // positive somewhere; only c_0 < 0 needs the integral to tell. Otherwise Z+ waits for its
  // first use (a pdf): exact mode's draws need only f+ / g, and Z+ can cost milliseconds.
  if (coeffs_[0] <= 0) {
    positive_mass_ = IntegratePositivePart(set_->domain(), degree(), coeffs_);
    if (!(positive_mass_ > 0)) {
      detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                   "the density is nowhere positive (the integral of max(f, 0) is 0)");
    }
  }
  // Until Z+ is known, int f = c_0 sqrt(area) <= Z+ stands in for it (the kernels refine it).
  positive_estimate_ =
      positive_mass_ > 0 ? positive_mass_ : coeffs_[0] * std::sqrt(DomainArea(domain()));
  const detail::ProposalQuery query{
      proposal,         mode_,     set_.get(),          missing.empty(),
      expected_samples, lobe_mass, positive_mass_ >= 0, coeffs_,
      options.caller_ns};
  detail::KernelForecast forecast;
  if (detail::ChooseBound(query, positive_estimate_, forecast)) {
    BuildBound(options.bound_rings > 0 ? options.bound_rings : detail::DefaultBoundRings(degree()));
    return;
  }
  if (detail::ChooseTent(query, positive_estimate_)) {
    BuildTent(options.tent_rings > 0 ? options.tent_rings : detail::DefaultTentRings(degree()));
    return;
  }
  if (detail::ChooseKernels(query, positive_estimate_, forecast)) {
    BuildKernels();
    return;
  }
  if (!missing.empty()) detail::Fail(ErrorCode::kInvalidArgument, kWhere, missing);
  BuildLobes(std::move(lobes), lobe_mass);
}

// max |c| as scaled, and as given: the scaling is exact, so the latter is the caller's own
// value (for messages), and finite.
double Density::NormalizedLargest() const {
  double largest = 0;
  for (double c : coeffs_) largest = std::max(largest, std::fabs(c));
  return largest;
}
double Density::LargestCoefficient() const { return NormalizedLargest() * scale_; }

void Density::Normalize(std::span<const double> coeffs, double prune) {
  constexpr const char* kWhere = "Density";
  // Sampling is invariant to the scale of f, so the coefficients are kept scaled to
  // max |c| in [1, 2): float paths neither overflow for 1e300 nor underflow for 1e-300. The
  // scale is a power of 2, so the scaling is exact and a multiply (a division per coefficient
  // was a tenth of a fresh vector's setup at L = 16), and it is itself a double for any
  // largest |c| (2^(exponent - 1) <= 2^1023).
  double largest = 0;
  for (double c : coeffs) largest = std::max(largest, std::fabs(c));
  if (largest == 0) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "all coefficients are zero: the density is nowhere positive");
  }
  int exponent = 0;
  std::frexp(largest, &exponent);
  // 2^(1 - exponent): one factor, or two where that is past double's range (a subnormal
  // largest, whose coefficients scale up exactly by the first), so nothing rounds twice.
  const int shift = 1 - exponent, first_shift = std::min(shift, 1023);
  const double first = std::ldexp(1.0, first_shift), second = std::ldexp(1.0, shift - first_shift);
  coeffs_.resize(coeffs.size());
  for (size_t i = 0; i < coeffs.size(); ++i) coeffs_[i] = coeffs[i] * first * second;
  scale_ = std::ldexp(1.0, exponent - 1);
  if (!(prune >= 0 && prune < 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "prune threshold " + detail::Format(prune) + " is outside [0, 1)");
  }
  if (prune == 0) return;
  // The coefficients of the lobes below prune W set to zero: from here on f is the pruned
  // density.
  const std::vector<double> weight = LobeWeights(*set_, coeffs_);
  double total = 0, dropped = 0;
  for (double w : weight) total += w;
  for (size_t i = 0; i < coeffs_.size(); ++i) {
    if (weight[i] > 0 && weight[i] < prune * total) {
      dropped += weight[i];
      ++pruned_lobes_;
      coeffs_[i] = 0;
    }
  }
  pruned_fraction_ = total > 0 ? dropped / total : 0;
}

// Not listed when kernels are forced; a lobe the set lacks matters only to the lobe proposal.
std::vector<Density::Lobe> Density::ListLobes(std::span<const double> given, bool kernels_only,
                                              std::string& missing, double& lobe_mass) const {
  std::vector<Lobe> lobes;
  bool any_lobe = false;  // max(0, c_i Y_i) > 0 somewhere
  lobes.reserve(coeffs_.size());
  for (int i = 0; i < static_cast<int>(coeffs_.size()); ++i) {
    const int slot = LobeSlot(coeffs_, static_cast<size_t>(i));
    if (slot < 0) continue;
    any_lobe = true;
    if (kernels_only) continue;
    const double c = coeffs_[i];
    const int stored = set_->FindSlot(static_cast<size_t>(slot));
    if (stored < 0) {
      if (missing.empty()) {
        const LobeId id{i, c > 0 ? Sign::kPositive : Sign::kNegative};
        missing = "coefficient " + std::to_string(i) + " (" + detail::Format(given[i]) +
                  ") needs lobe " + LobeName(id) + ", which the set did not bake";
      }
      continue;
    }
    const auto k = static_cast<size_t>(stored);
    const int l = BasisDegree(i);
    lobes.push_back({static_cast<uint32_t>(stored), std::fabs(c) * set_->StoredMass(k),
                     c > 0 ? 1.0 : -1.0, l, i - l * (l + 1), set_->StoredBound(k)});
    lobe_mass += lobes.back().weight;
  }
  if (!any_lobe) {
    detail::Fail(ErrorCode::kInvalidArgument, "Density",
                 "the density is nowhere positive: no coefficient has a positive lobe");
  }
  return lobes;
}

}  // namespace shs
