// A density to sample: a coefficient vector over a baked sequence set (engine/DESIGN.md section 3).
//
// For coefficients c, f(w) = sum_i c_i Y_i(w) and the target is p(w) = f+(w) / Z+,
// f+ = max(f, 0), Z+ = integral of f+. Each non-zero c_i selects the lobe Y_i^{sign c_i} with
// weight w_i = |c_i| M_i; the proposal g = sum_i |c_i| Y_i^{sign c_i} = sum_i max(0, c_i Y_i)
// has mass W = sum_i w_i and g >= f+. Picking a lobe by weight (an alias table) and taking
// its next stored sample draws exactly from g / W.
//
// The kernel-mixture proposal (engine/DESIGN.md section 11, sphere only, degree <= 32, a set baked
// with BakeOptions::kernel_candidates): f = sum_j a_j K(w . mu_j) exactly, with one non-negative
// zonal kernel K about J ~ 2 (L + 1)^2 fixed centres on a quadrature grid, whose weights
// a_j = q_j h(mu_j), h = sum c_lm / lambda_l Y_l^m, reproduce f exactly
// (engine/src/proposal/kernel_grid.h); g = sum_j |a_j| K(w . mu_j) >= |f| >= f+, W = int K sum_j
// |a_j|. Picking centre j by |a_j| (an alias table), taking the next stored sample of the kernel
// about +z and rotating it into centre j's frame draws exactly from g / W. g is far closer to
// f+ than the signed lobes' at high degree (exact mode's acceptance Z+ / W 32% against 2.7% for
// a sharp lobe at L = 24), at the cost of a per-vector setup of O(L^3) (about 0.1 ms at L = 24).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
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
  kLobes,    // signed lobes of the basis functions (engine/DESIGN.md section 3)
  kKernels,  // the kernel mixture (see above); mixture and exact modes only
  kAuto,     // by the cost model, for this vector and its expected samples: in mixture mode
             // the tent where it is predicted more accurate per second than the lobes (and
             // the set has Y_0^0+); else kernels where the set has them and they are expected
             // to pay for their setup; else lobes
  kTent,     // mixture mode only: the bilinear interpolant of f+ through a (z, phi) grid of
             // R + 1 rings and 2R azimuths, R = max(10, ceil(1.25 (L + 1))); samples follow it
             // and pdfs are its own. It is 0 where f+ is positive only between nodes. Needs
             // lobe Y_0^0+ in the set.
  kBound,    // exact mode only: a certified bound B >= f+ and a squeeze S <= f on each cell of
             // a grid of R rings in the polar angle and 2R azimuths (Bernstein's inequality
             // bounds the interpolation error; engine/src/proposal/bound_grid.h), R =
             // max(ceil(pi L), k (L + 1)), k = 10 up to L = 16 and 12 above; draws uniform in
             // a cell picked by B times its solid angle, accepted without evaluating f where
             // U B < S. Both domains, degree <= 64. Needs lobe Y_0^0+ in the set.
};

SHS_API const char* ProposalName(Proposal proposal);

// The cost model Proposal::kAuto decides by, in nanoseconds. A proposal draw of float samples,
// f and g evaluated, costs draw_ns + basis_ns (M + 1)^2 at degree M with either proposal; a
// kernel draw kernel_draw_ns more (its rotation and its centre's frame); the kernels' setup per
// vector setup_ns + setup_unit_ns per unit of their grid's transforms; a tent draw with its pdf
// tent_draw_ns, its setup tent_setup_ns + tent_setup_unit_ns (R + 1) ((L + 1)^2 + 2R (L + 1));
// an exact-mode draw exact_draw_ns more than a mixture-mode one; the bound's draw and setup
// their own (below).
// Double samples cost about twice per draw either way, which moves the break-even count but not
// which proposal draws less. The defaults were fitted, all in one run, by
// `bench/proposal_bench --calibrate` on a 2-core AMD EPYC VM (AVX-512); on another machine, run it
// there and load its JSON (shs::LoadProposalCosts, or the CLI's SHS_PROPOSAL_COSTS) so that kAuto
// decides on that machine's numbers.
struct SHS_API ProposalCosts {
  double draw_ns = 6.4;
  double basis_ns = 0.0495;
  double kernel_draw_ns = 2;
  double setup_ns = 1100;
  double setup_unit_ns = 0.125;
  // The tent (mixture mode): a draw with its pdf, and the setup beyond the lobes' (the same
  // checks and scaling), fixed plus per unit of work.
  double tent_draw_ns = 10.7;
  double tent_setup_ns = 500;
  double tent_setup_unit_ns = 0.063;
  // An exact-mode draw (either proposal) costs exact_draw_ns more than the mixture-mode draw
  // above (the acceptance test, the staging, the stream's save and restore), and exact mode
  // evaluates its first round's margin, 0.05 E + 4 sqrt(E) + 1 draws past the E expected.
  double exact_draw_ns = 8.5;
  // The bound (exact mode): a draw with its pdf beyond f's basis_ns (L + 1)^2 / 2 (f alone
  // costs half the lobes' f and g per term; the draw: the cell, the direction, the squeeze and
  // the acceptance test), and the setup, fixed plus per unit of BoundSetupUnits (the nodes'
  // three syntheses and the cells; --calibrate fits it as the median ratio, the fixed part 0).
  // kAuto counts W / Z+ = 1 / 0.85 draws per sample at the default R (0.87-0.92 measured at L = 4
  // .. 32).
  double bound_draw_ns = 13.2;
  double bound_setup_ns = 0;
  double bound_setup_unit_ns = 0.129;
};

// Process-wide: every Density built afterwards decides by these. Throws kInvalidArgument for a
// negative or non-finite cost, or draw_ns <= 0.
SHS_API void SetProposalCosts(const ProposalCosts& costs);
SHS_API ProposalCosts GetProposalCosts();

namespace detail {
class ProposalDensity;
}

// Density's settings beyond the set and the coefficients, as the positional constructor takes
// them, and the tent's ring count R (0: max(10, ceil(1.25 (L + 1))); else 2 .. 1024, only with
// Proposal::kTent): more rings follow f+ more closely and cost more setup, (R + 1) 2R nodes.
// caller_ns: what the caller spends on this vector and its expected samples beyond the engine
// (building the vector, tracing and shading the samples), in ns, >= 0. kAuto weighs variance
// against the whole cost: a renderer whose samples cost more than they take to draw wants the
// lower-variance proposal even for few samples.
struct SHS_API DensityOptions {
  SampleMode mode = SampleMode::kMixture;
  double prune = 0;
  Proposal proposal = Proposal::kLobes;
  double expected_samples = 256;
  int tent_rings = 0;
  double caller_ns = 0;
  // The bound proposal's ring count R (0: max(ceil(pi L), k (L + 1)), k = 10 up to L = 16 and
  // 12 above); else ceil(pi L) .. 1448, only with Proposal::kBound: more rings raise the
  // acceptance and the squeeze's share, for 2 R^2 cells of setup.
  int bound_rings = 0;
};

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
  // kAuto, in mixture mode, picks the tent when the set has Y_0^0+ and the tent's predicted
  // setup and draws for `expected_samples` samples, plus the caller's cost (caller_ns), cost
  // less than the lobes' draws plus the caller's cost, weighted by W / int f (the lobes'
  // variance is at most W / Z+ times the tent's); otherwise it picks kernels
  // when the set has them and the predicted cost of `expected_samples` samples with them, their
  // setup included, is below that with lobes (else lobes).
  Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
          SampleMode mode = SampleMode::kMixture, double prune = 0,
          Proposal proposal = Proposal::kLobes, double expected_samples = 256);
  Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
          const DensityOptions& options);

  SampleMode mode() const { return mode_; }
  // kLobes, kKernels, kTent or kBound: the proposal chosen (kAuto resolved).
  Proposal proposal() const { return proposal_; }
  // The tent's ring count R, or 0 for the other proposals.
  int tent_rings() const { return tent_rings_; }
  // The bound's ring count R, or 0 for the other proposals.
  int bound_rings() const { return bound_rings_; }
  // The share of W (before pruning) in the lobes pruning dropped, and their number.
  double pruned_fraction() const { return pruned_fraction_; }
  size_t pruned_lobes() const { return pruned_lobes_; }
  const SequenceSet& set() const { return *set_; }
  const std::shared_ptr<const SequenceSet>& set_ptr() const { return set_; }
  Domain domain() const { return domain_; }
  int degree() const { return degree_; }

  double ProposalMass() const { return NormalizedProposalMass() * scale_; }  // W
  // Z+ (computed on first use, or at construction when c_0 <= 0).
  double PositiveMass() const { return NormalizedPositiveMass() * scale_; }
  // Z+ / W: the exact mode's acceptance rate, W / Z+ draws per sample.
  double Acceptance() const { return NormalizedPositiveMass() / NormalizedProposalMass(); }
  // The same predicted at construction without computing Z+ (unless c_0 <= 0, which needs it
  // anyway): int f / W, a lower bound, or with kernels in exact mode the grid's quadrature of
  // f+ (within a few per cent). Exact mode's sampler sizes its first rounds of draws by it.
  double EstimatedAcceptance() const;

  double Evaluate(const Vector3d& w) const;          // f
  double EvaluateProposal(const Vector3d& w) const;  // g
  // The density of this mode's samples at w, per steradian: g / W (mixture), f+ / Z+ (exact).
  // One direction sums in a latency-bound order of its own, from the eighth call on from tables
  // the density builds once (degree <= 16): equal to the batch entries to rounding (1e-13 of
  // the terms' magnitudes), not bit for bit. The paper's "pdf"
  // depends on which basis function produced a sample, not only on w, so there is none to evaluate
  // here: paper mode throws kUnsupported.
  double PDF(const Vector3d& w) const;

  // Per steradian at a batch of directions (x, y, z, out of one length): the target f+ / Z+
  // (computing Z+ first outside exact mode) and the proposal g / W.
  void TargetPDF(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                 std::span<double> out) const;
  void ProposalPDF(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                   std::span<double> out) const;

  // For samplers and tests, in the normalized scale (max |c| = 1; sampling does not depend on
  // the scale, and float paths then neither overflow nor underflow): the coefficients, W and
  // Z+ of those, and the signed lobes of the lobe proposal (empty with kernels).
  std::span<const double> normalized_coefficients() const { return coeffs_; }
  double NormalizedProposalMass() const;
  double NormalizedPositiveMass() const;
  struct Lobe {
    uint32_t stored;  // index in the sequence set
    double weight;    // |c_i| M_i
    double sign;      // +1 or -1
    int l, m;
    double bound;
  };
  std::span<const Lobe> lobes() const;
  // The proposal as the engine's samplers read it (engine/src/proposal/proposal.h); its type
  // is internal.
  const detail::ProposalDensity& proposal_density() const { return *proposal_density_; }

 private:
  // Scales the coefficients to max |c| in [1, 2) by a power of 2 and prunes them.
  void Normalize(std::span<const double> coeffs, double prune);
  double NormalizedLargest() const;
  double LargestCoefficient() const;
  // The lobes of the coefficients and W with them; the first lobe the set lacks, if any, in
  // `missing`.
  std::vector<Lobe> ListLobes(std::span<const double> given, bool kernels_only,
                              std::string& missing, double& lobe_mass) const;
  void BuildLobes(std::vector<Lobe> lobes, double lobe_mass);
  void BuildTent(int rings);
  void BuildBound(int rings);
  // The set's Y_0^0+, whose candidates the grid proposals draw as uniforms (throws if absent).
  uint32_t UniformLobe(const char* proposal) const;
  // Throws when the proposal's mass W overflows double in the given scale.
  void CheckProposalMass(const char* proposal, double mass) const;
  void BuildKernels();
  double ComputePositiveMass() const;  // Z+ on first use, once
  // f and g at directions in the normalized scale.
  void EvaluateFG(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                  std::span<double> f, std::span<double> g) const;

  std::shared_ptr<const SequenceSet> set_;
  SampleMode mode_;
  Domain domain_ = Domain::kSphere;  // the set's, kept here for the per-direction calls
  int degree_ = 0;
  Proposal proposal_ = Proposal::kLobes;
  int tent_rings_ = 0;
  int bound_rings_ = 0;
  std::shared_ptr<const detail::ProposalDensity> proposal_density_;
  std::vector<double> coeffs_;
  double scale_ = 1;  // a power of 2, the given coefficients over coeffs_
  double pruned_fraction_ = 0;
  size_t pruned_lobes_ = 0;
  // Z+, computed at construction when c_0 <= 0, else on first use; once.
  mutable double positive_mass_ = -1;  // < 0: not computed
  double positive_estimate_ = 0;       // see EstimatedAcceptance
  mutable std::unique_ptr<std::once_flag> positive_once_ = std::make_unique<std::once_flag>();
};

}  // namespace shs
