// A density to sample: a coefficient vector over a baked sequence set (DESIGN.md section 3).
//
// For coefficients c, f(w) = sum_i c_i Y_i(w) and the target is p(w) = f+(w) / Z+,
// f+ = max(f, 0), Z+ = integral of f+. Each non-zero c_i selects the lobe Y_i^{sign c_i} with
// weight w_i = |c_i| M_i; the proposal g = sum_i |c_i| Y_i^{sign c_i} = sum_i max(0, c_i Y_i)
// has mass W = sum_i w_i and g >= f+. Picking a lobe by weight (an alias table) and taking
// its next stored sample draws exactly from g / W.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "shs/basis.h"
#include "shs/export.h"
#include "shs/sequence.h"

namespace shs {

enum class SampleMode : uint8_t {
  kMixture,  // a draw from g / W, returned with pdf g(w) / W: cheapest, and a true pdf
  kExact,    // a draw from g / W accepted with probability f+(w) / g(w): pdf f+(w) / Z+
  kPaper,    // the seed paper's formula, to reproduce it: its "pdf" is not the samples' density
};

SHS_API const char* SampleModeName(SampleMode mode);

// Z+ = integral of max(f, 0) over the domain.
//
// How: for each of 48 (L+1) Gauss-Legendre nodes in cos(theta) (6 per panel, 8 (L+1) panels),
// f is a trigonometric polynomial of degree L in phi; its roots are bracketed on 8 (L+1)
// points and refined to 1e-15 by Newton's method safeguarded by bisection, and its positive
// part is integrated in closed form between them. The phi integrals are exact but for sign changes
// narrower than the bracketing grid; the cos(theta) rule meets only the kinks where such intervals
// open or close. Accuracy (tests/sampler_test.cpp): 1e-12 relative when f >= 0 everywhere (the
// rule is then exact), and within 1e-6 relative of a brute-force integral (itself no better)
// for smooth random densities negative over 10-45% of the domain. Known weakness: where the
// positive set changes shape between nodes the rule loses accuracy, up to 7e-4 relative for a
// lone zonal Y_l^0 (l = 16..64) and 4e-5 for Y_64^37 (tests/extremes_test.cpp), and a positive
// cap thinner than the node spacing (about 1e-3 in z at L = 8) is missed. Cost O(L^3), more
// where f changes sign often: at L = 8 about 0.25 ms for a sharp lobe, 1.7 ms for a random
// vector.
SHS_API double IntegratePositivePart(Domain domain, int degree, std::span<const double> coeffs);

class SHS_API Density {
 public:
  // Validates the coefficients: (degree+1)^2 of them for the set's degree, finite, not all
  // zero, every lobe they need baked, and f > 0 somewhere. Exact mode computes Z+ (see
  // IntegratePositivePart); the other modes cost O(number of coefficients), unless c_0 < 0,
  // when only Z+ tells whether f is positive anywhere.
  //
  // Pruning (prune in [0, 1)): lobes whose weight |c_i| M_i is below prune W are dropped
  // before anything else, their coefficients set to zero; they need not be baked. Everything
  // after, f, g, W, Z+, the samples and their pdfs, is then of the pruned density, so what is
  // sampled and what is returned stay consistent; pruned_fraction() tells how much proposal
  // mass was dropped.
  Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
          SampleMode mode = SampleMode::kMixture, double prune = 0);

  SampleMode mode() const { return mode_; }
  // The share of W (before pruning) in the lobes pruning dropped, and their number.
  double pruned_fraction() const { return pruned_fraction_; }
  size_t pruned_lobes() const { return pruned_lobes_; }
  const SequenceSet& set() const { return *set_; }
  const std::shared_ptr<const SequenceSet>& set_ptr() const { return set_; }
  Domain domain() const { return set_->domain(); }
  int degree() const { return set_->degree(); }

  double ProposalMass() const { return proposal_mass_ * scale_; }  // W
  // Z+ (computed at construction in exact mode, on first use otherwise).
  double PositiveMass() const { return NormalizedPositiveMass() * scale_; }
  // Z+ / W: the exact mode's acceptance rate, W / Z+ draws per sample.
  double Acceptance() const { return NormalizedPositiveMass() / proposal_mass_; }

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
  std::span<const Lobe> lobes() const { return lobes_; }
  std::span<const uint32_t> stored_lobes() const { return stored_; }  // lobes()[j].stored
  // Alias table: slot j keeps lobe j when the low 32 bits of a uniform word are below
  // alias_threshold[j], else takes lobe alias[j].
  std::span<const uint64_t> alias_threshold() const { return alias_threshold_; }
  std::span<const uint32_t> alias() const { return alias_; }

 private:
  std::shared_ptr<const SequenceSet> set_;
  SampleMode mode_;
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
  // Z+, computed at construction in exact mode (or when c_0 < 0), else on first use; once.
  mutable double positive_mass_ = -1;  // < 0: not computed
  mutable std::unique_ptr<std::once_flag> positive_once_ = std::make_unique<std::once_flag>();
};

}  // namespace shs
