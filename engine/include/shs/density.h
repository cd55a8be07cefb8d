// A density to sample: a coefficient vector over a baked sequence set (DESIGN.md section 3).
//
// For coefficients c, f(w) = sum_i c_i Y_i(w) and the target is p(w) = f+(w) / Z+,
// f+ = max(f, 0), Z+ = integral of f+. Each non-zero c_i selects the lobe Y_i^{sign c_i} with
// weight w_i = |c_i| M_i; the proposal g = sum_i |c_i| Y_i^{sign c_i} = sum_i max(0, c_i Y_i)
// has mass W = sum_i w_i and g >= f+. Picking a lobe by weight (an alias table) and taking
// its next stored sample draws exactly from g / W.
//
// The kernel-mixture proposal (issue 8, sphere only, degree <= 32, a set baked with
// BakeOptions::kernel_candidates): f = sum_j a_j K(w . mu_j) exactly, with one non-negative
// zonal kernel K about J ~ 2 (L + 1)^2 fixed centres on a quadrature grid, whose weights
// a_j = q_j h(mu_j), h = sum c_lm / lambda_l Y_l^m, reproduce f exactly (engine/src/kernels.h);
// g = sum_j |a_j| K(w . mu_j) >= |f| >= f+, W = int K sum_j |a_j|.
// Picking centre j by |a_j| (an alias table), taking the next stored sample of the kernel
// about +z and rotating it into centre j's frame draws exactly from g / W. g is far closer to
// f+ than the signed lobes' at high degree (exact mode's acceptance Z+ / W 32% against 2.7% for
// a sharp lobe at L = 24), at the cost of a per-vector setup of O(L^3) (about 0.1 ms at L = 24).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "shs/basis.h"
#include "shs/export.h"
#include "shs/positive_part.h"  // IntegratePositivePart, which Z+ uses
#include "shs/sequence.h"

namespace shs {

enum class SampleMode : uint8_t {
  kMixture,  // a draw from g / W, returned with pdf g(w) / W: cheapest, and a true pdf
  kExact,    // a draw from g / W accepted with probability f+(w) / g(w): pdf f+(w) / Z+
  kPaper,    // the seed paper's formula, to reproduce it: its "pdf" is not the samples' density
};

SHS_API const char* SampleModeName(SampleMode mode);

enum class Proposal : uint8_t {
  kLobes,    // signed lobes of the basis functions (DESIGN.md section 3)
  kKernels,  // the kernel mixture of issue 8 (see above); mixture and exact modes only
  kAuto,     // whichever the cost model predicts cheaper per sample for this vector: kernels
             // where the set has them and they are expected to pay for their setup
};

SHS_API const char* ProposalName(Proposal proposal);

namespace detail {
struct KernelTable;
}

class SHS_API Density {
 public:
  // Validates the coefficients: (degree+1)^2 of them for the set's degree, finite, not all
  // zero, every lobe they need baked, and f > 0 somewhere. Z+ (see IntegratePositivePart,
  // milliseconds at high degree) waits for its first use, a pdf of exact mode's samples or
  // the target's, unless c_0 <= 0, when only Z+ tells whether f is positive anywhere: exact
  // mode's directions alone never need it.
  //
  // Pruning (prune in [0, 1)): lobes whose weight |c_i| M_i is below prune W are dropped
  // before anything else, their coefficients set to zero; they need not be baked. Everything
  // after, f, g, W, Z+, the samples and their pdfs, is then of the pruned density, so what is
  // sampled and what is returned stay consistent; pruned_fraction() tells how much proposal
  // mass was dropped.
  //
  // Proposal: kLobes needs the lobes of the coefficients baked; kKernels the set's kernel lobe
  // (and no lobes), throwing kUnsupported on the hemisphere, above degree 32 or in paper mode;
  // kAuto picks kernels when the set has them and the predicted cost of `expected_samples`
  // samples with them, their setup included, is below that with lobes (else lobes).
  Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
          SampleMode mode = SampleMode::kMixture, double prune = 0,
          Proposal proposal = Proposal::kLobes, double expected_samples = 256);

  SampleMode mode() const { return mode_; }
  // kLobes or kKernels: the proposal chosen (kAuto resolved).
  Proposal proposal() const { return proposal_; }
  // The share of W (before pruning) in the lobes pruning dropped, and their number.
  double pruned_fraction() const { return pruned_fraction_; }
  size_t pruned_lobes() const { return pruned_lobes_; }
  const SequenceSet& set() const { return *set_; }
  const std::shared_ptr<const SequenceSet>& set_ptr() const { return set_; }
  Domain domain() const { return set_->domain(); }
  int degree() const { return set_->degree(); }

  double ProposalMass() const { return proposal_mass_ * scale_; }  // W
  // Z+ (computed on first use, or at construction when c_0 <= 0).
  double PositiveMass() const { return NormalizedPositiveMass() * scale_; }
  // Z+ / W: the exact mode's acceptance rate, W / Z+ draws per sample.
  double Acceptance() const { return NormalizedPositiveMass() / proposal_mass_; }
  // The same predicted at construction without computing Z+ (unless c_0 <= 0, which needs it
  // anyway): int f / W, a lower bound, or with kernels in exact mode the grid's quadrature of
  // f+ (within a few per cent). Exact mode's sampler sizes its first rounds of draws by it.
  double EstimatedAcceptance() const { return std::min(1.0, positive_estimate_ / proposal_mass_); }

  double Evaluate(const Vector3d& w) const;          // f
  double EvaluateProposal(const Vector3d& w) const;  // g
  // The density of this mode's samples at w, per steradian: g / W (mixture), f+ / Z+ (exact).
  // The paper's "pdf" depends on which basis function produced a sample, not only on w, so
  // there is none to evaluate here: paper mode throws kUnsupported.
  double PDF(const Vector3d& w) const;

  // Per steradian at a batch of directions (x, y, z, out of one length): the target f+ / Z+
  // (computing Z+ first outside exact mode) and the proposal g / W.
  void TargetPDF(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                 std::span<double> out) const;
  void ProposalPDF(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                   std::span<double> out) const;

  // For samplers, all of the coefficients scaled to max |c| = 1 (sampling does not depend on
  // the scale, and float paths then neither overflow nor underflow): the coefficients in
  // double and float, W and Z+ of those, the lobes with weight > 0 and their alias table.
  std::span<const double> normalized_coefficients() const { return coeffs_; }
  std::span<const float> normalized_coefficients_float() const { return coeffs_float_; }
  double NormalizedProposalMass() const { return proposal_mass_; }
  double NormalizedPositiveMass() const;
  struct Lobe {
    uint32_t stored;  // index in the sequence set
    double weight;    // |c_i| M_i
    double sign;      // +1 or -1
    int l, m;
    double bound;
  };
  // With the lobe proposal; empty with kernels.
  std::span<const Lobe> lobes() const { return lobes_; }
  // The stored lobe of each alias entry: lobes()[j].stored, or the kernel lobe for every
  // centre j.
  std::span<const uint32_t> stored_lobes() const { return stored_; }
  // Alias table: slot j keeps entry j (a lobe, or a kernel centre) when the low 32 bits of a
  // uniform word are below alias_threshold[j], else takes entry alias[j].
  std::span<const uint64_t> alias_threshold() const { return alias_threshold_; }
  std::span<const uint32_t> alias() const { return alias_; }

  // With the kernel proposal (null / empty otherwise): the per-degree tables (centres, their
  // frames, A), the weights a_j of the normalized coefficients, and g's SH coefficients
  // A |a| of degree kernel_degree() (M = L or L + 1), in double and float.
  const detail::KernelTable* kernel_table() const { return kernel_; }
  std::span<const double> kernel_weights() const { return kernel_weights_; }
  int kernel_degree() const { return kernel_degree_; }
  std::span<const double> proposal_coefficients() const { return proposal_coeffs_; }
  std::span<const float> proposal_coefficients_float() const { return proposal_coeffs_float_; }
  // The normalized coefficients padded with zeros to kernel_degree(), for one pass over f and g.
  std::span<const double> padded_coefficients() const { return padded_coeffs_; }
  std::span<const float> padded_coefficients_float() const { return padded_coeffs_float_; }

 private:
  // The alias table over the weights of the alias entries.
  void BuildAlias(std::span<const double> weights);
  // Picks the proposal and fills the kernel members if it is kKernels (false: lobes).
  bool UseKernels(Proposal proposal, bool lobes_baked, double expected_samples);
  // g's value at directions in the normalized scale (f too).
  void EvaluateFG(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                  std::span<double> f, std::span<double> g) const;

  std::shared_ptr<const SequenceSet> set_;
  SampleMode mode_;
  Proposal proposal_ = Proposal::kLobes;
  const detail::KernelTable* kernel_ = nullptr;
  int kernel_degree_ = 0;
  std::vector<double> kernel_weights_, proposal_coeffs_, padded_coeffs_;
  std::vector<float> proposal_coeffs_float_, padded_coeffs_float_;
  std::vector<double> coeffs_;
  std::vector<float> coeffs_float_;
  std::vector<Lobe> lobes_;
  std::vector<uint32_t> stored_;
  std::vector<uint64_t> alias_threshold_;
  std::vector<uint32_t> alias_;
  double scale_ = 1;  // the largest |c| given
  double pruned_fraction_ = 0;
  size_t pruned_lobes_ = 0;
  double proposal_mass_ = 0;
  // Z+, computed at construction when c_0 <= 0, else on first use; once.
  mutable double positive_mass_ = -1;  // < 0: not computed
  double positive_estimate_ = 0;       // see EstimatedAcceptance
  mutable std::unique_ptr<std::once_flag> positive_once_ = std::make_unique<std::once_flag>();
};

}  // namespace shs
