#include "shs/density.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "kernels.h"
#include "shs/error.h"
#include "shs/lobes.h"
#include "shs/positive_part.h"
#include "simd/basis.h"
#include "validate.h"

namespace shs {

const char* SampleModeName(SampleMode mode) {
  switch (mode) {
    case SampleMode::kMixture:
      return "mixture";
    case SampleMode::kExact:
      return "exact";
    case SampleMode::kPaper:
      return "paper";
  }
  return "unknown";
}

const char* ProposalName(Proposal proposal) {
  switch (proposal) {
    case Proposal::kLobes:
      return "lobes";
    case Proposal::kKernels:
      return "kernels";
    case Proposal::kAuto:
      return "auto";
  }
  return "unknown";
}

Density::Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
                 SampleMode mode, double prune, Proposal proposal, double expected_samples)
    : set_(std::move(set)), mode_(mode) {
  constexpr const char* kWhere = "Density";
  if (!set_) detail::Fail(ErrorCode::kInvalidArgument, kWhere, "no sequence set");
  if (mode != SampleMode::kMixture && mode != SampleMode::kExact && mode != SampleMode::kPaper) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown sample mode");
  }
  if (static_cast<int>(proposal) > static_cast<int>(Proposal::kAuto)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown proposal");
  }
  if (!(expected_samples >= 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "expected sample count " + detail::Format(expected_samples) + " is below 1");
  }
  const int degree = set_->degree();
  if (coeffs.size() != static_cast<size_t>(BasisCount(degree))) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 std::to_string(coeffs.size()) + " coefficients given, the set's degree " +
                     std::to_string(degree) + " needs " + std::to_string(BasisCount(degree)));
  }
  detail::CheckCoefficients(kWhere, degree, coeffs);
  // Sampling is invariant to the scale of f, so the coefficients are kept scaled to
  // max |c| = 1: float paths neither overflow for 1e300 nor underflow for 1e-300.
  double largest = 0;
  for (double c : coeffs) largest = std::max(largest, std::fabs(c));
  if (largest == 0) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "all coefficients are zero: the density is nowhere positive");
  }
  coeffs_.resize(coeffs.size());
  coeffs_float_.resize(coeffs.size());
  for (size_t i = 0; i < coeffs.size(); ++i) {
    coeffs_[i] = coeffs[i] / largest;
    coeffs_float_[i] = static_cast<float>(coeffs_[i]);
  }
  scale_ = largest;
  if (!(prune >= 0 && prune < 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "prune threshold " + detail::Format(prune) + " is outside [0, 1)");
  }
  // A coefficient's lobe Y_i^{sign c_i}, if it has one (not for 0, nor for a negative c_0:
  // Y_0 is never negative), as a slot 2 i + sign.
  const auto lobe_slot = [&](size_t i) -> int {
    const double c = coeffs_[i];
    if (c == 0 || (i == 0 && c < 0)) return -1;
    return static_cast<int>(2 * i + (c > 0 ? 0 : 1));
  };
  if (prune > 0) {
    // Weights of every lobe, from the set or (for lobes it lacks) the moments, then the
    // coefficients of those below prune W set to zero: from here on f is the pruned density.
    std::vector<double> weight(coeffs.size(), 0.0);
    double total = 0;
    for (size_t i = 0; i < coeffs.size(); ++i) {
      const int slot = lobe_slot(i);
      if (slot < 0) continue;
      const int stored = set_->FindSlot(static_cast<size_t>(slot));
      const int l = static_cast<int>(std::sqrt(static_cast<double>(i)));
      const Sign sign = slot % 2 == 0 ? Sign::kPositive : Sign::kNegative;
      const double mass =
          stored >= 0
              ? set_->StoredMass(static_cast<size_t>(stored))
              : GetLobeMoments(set_->domain(), l, static_cast<int>(i) - l * (l + 1)).Mass(sign);
      total += weight[i] = std::fabs(coeffs_[i]) * mass;
    }
    double dropped = 0;
    for (size_t i = 0; i < coeffs.size(); ++i) {
      if (weight[i] > 0 && weight[i] < prune * total) {
        dropped += weight[i];
        ++pruned_lobes_;
        coeffs_[i] = 0;
        coeffs_float_[i] = 0;
      }
    }
    pruned_fraction_ = total > 0 ? dropped / total : 0;
  }
  // The lobes of the coefficients (not listed when kernels are forced); a lobe the set lacks
  // matters only to the lobe proposal.
  std::string missing;
  bool any_lobe = false;  // max(0, c_i Y_i) > 0 somewhere
  lobes_.reserve(coeffs.size());
  stored_.reserve(coeffs.size());
  for (int l = 0, i = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m, ++i) {
      const int slot = lobe_slot(static_cast<size_t>(i));
      if (slot < 0) continue;
      any_lobe = true;
      if (proposal == Proposal::kKernels) continue;  // the kernels need no lobe
      const double c = coeffs_[i];
      const int stored = set_->FindSlot(static_cast<size_t>(slot));
      if (stored < 0) {
        if (missing.empty()) {
          const LobeId id{i, c > 0 ? Sign::kPositive : Sign::kNegative};
          missing = "coefficient " + std::to_string(i) + " (" + detail::Format(coeffs[i]) +
                    ") needs lobe " + LobeName(id) + ", which the set did not bake";
        }
        continue;
      }
      const auto k = static_cast<size_t>(stored);
      lobes_.push_back({static_cast<uint32_t>(stored), std::fabs(c) * set_->StoredMass(k),
                        c > 0 ? 1.0 : -1.0, l, m, set_->StoredBound(k)});
      stored_.push_back(static_cast<uint32_t>(stored));
      proposal_mass_ += lobes_.back().weight;
    }
  }
  if (!any_lobe) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "the density is nowhere positive: no coefficient has a positive lobe");
  }
  // With c_0 >= 0, f integrates to c_0 sqrt(area) >= 0 and is not identically 0, so it is
  // positive somewhere; only c_0 < 0 needs the integral to tell. Otherwise Z+ waits for its
  // first use (a pdf): exact mode's draws need only f+ / g, and Z+ can cost milliseconds.
  if (coeffs_[0] <= 0) {
    positive_mass_ = IntegratePositivePart(set_->domain(), degree, coeffs_);
    if (!(positive_mass_ > 0)) {
      detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                   "the density is nowhere positive (the integral of max(f, 0) is 0)");
    }
  }
  // Until Z+ is known, int f = c_0 sqrt(area) <= Z+ stands in for it (the kernels refine it).
  positive_estimate_ =
      positive_mass_ > 0 ? positive_mass_ : coeffs_[0] * std::sqrt(DomainArea(set_->domain()));
  if (UseKernels(proposal, missing.empty(), expected_samples)) return;
  if (!missing.empty()) detail::Fail(ErrorCode::kInvalidArgument, kWhere, missing);
  // W and the largest g, in the caller's scale, must be finite for ProposalMass, Evaluate and
  // EvaluateProposal to be (the samples and pdfs are scale-free and would be anyway).
  double peak = 0;
  for (const Lobe& lobe : lobes_)
    peak += std::fabs(coeffs_[BasisIndex(lobe.l, lobe.m)]) * lobe.bound;
  if (!std::isfinite(proposal_mass_ * scale_) || !std::isfinite(peak * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "coefficients up to " + detail::Format(scale_) +
                     " in magnitude make f overflow double (its bound is " + detail::Format(peak) +
                     " times that)");
  }
  std::vector<double> weights(lobes_.size());
  for (size_t j = 0; j < lobes_.size(); ++j) weights[j] = lobes_[j].weight;
  BuildAlias(weights);
}

void Density::BuildAlias(std::span<const double> weights) {
  // Vose's alias method, with one scratch allocation.
  const size_t n = weights.size();
  double total = 0;
  for (double w : weights) total += w;
  std::vector<double> scaled(n);
  std::vector<uint32_t> worklist(n);  // small ones from the front, large ones from the back
  size_t small = 0, large = n;
  for (size_t j = 0; j < n; ++j) {
    scaled[j] = weights[j] * static_cast<double>(n) / total;
    worklist[scaled[j] < 1 ? small++ : --large] = static_cast<uint32_t>(j);
  }
  alias_.resize(n);
  alias_threshold_.resize(n);
  for (size_t j = 0; j < n; ++j) {
    alias_[j] = static_cast<uint32_t>(j);
    alias_threshold_[j] = uint64_t{1} << 32;
  }
  // Pair each small slot with a large one, which gives it the rest of its share.
  size_t next_small = 0;
  while (next_small < small && large < n) {
    const uint32_t s = worklist[next_small++], g = worklist[large];
    alias_threshold_[s] = static_cast<uint64_t>(scaled[s] * 0x1p32);  // exact: a power of 2
    alias_[s] = g;
    scaled[g] -= 1 - scaled[s];
    if (scaled[g] < 1) {  // g turns small: it takes the next small position in line
      ++large;
      worklist[--next_small] = g;
    }
  }
  // Whatever remains keeps its slot: rounding left it at (almost exactly) 1.
}

namespace {

// The cost model of Proposal::kAuto, in nanoseconds, fitted to bench/proposal_bench on the
// 2-core AVX-512 VM of DESIGN.md section 7 (bench/results/proposal_bench.md): a proposal draw
// of float samples, with f and g evaluated, costs about kDrawNs + kBasisNs (M + 1)^2 with either
// proposal (18 + 0.105 N: 27 ns at L = 8, 84 ns at L = 24); the kernels' setup about
// kSetupNs + kSetupUnitNs per unit of KernelGrid's transforms (9.6 / 26 / 61 us at L = 8 / 16 /
// 24), and a kernel draw kKernelDrawNs more for its rotation and its centre's frame (2 ns more
// per draw on sharp lobes at L = 8, where the weights sit on few centres, up to 20 ns on random
// densities at L = 24, whose weights spread over the grid's 1225 frames). Double samples cost
// about twice per draw either way, which moves the break-even S but not which proposal draws
// less.
constexpr double kDrawNs = 18;
constexpr double kKernelDrawNs = 6;
constexpr double kBasisNs = 0.105;
constexpr double kSetupNs = 5000;
constexpr double kSetupUnitNs = 0.36;

double DrawNs(int degree) { return kDrawNs + kBasisNs * BasisCount(degree); }

double KernelSetupNs(const detail::KernelGrid& grid) {
  const double l = grid.degree(), m = grid.kernel().degree(), size = grid.ring_size();
  const double units =
      grid.rings() * (2 * size * (l + m + 2) + (l + 1) * (l + 2) + (m + 1) * (m + 2));
  return kSetupNs + kSetupUnitNs * units;
}

}  // namespace

bool Density::UseKernels(Proposal proposal, bool lobes_baked, double expected_samples) {
  constexpr const char* kWhere = "Density";
  if (proposal == Proposal::kLobes) return false;
  const int degree = set_->degree();
  const char* why = nullptr;
  if (set_->domain() != Domain::kSphere) {
    why = "the kernel proposal is for the sphere (hemisphere densities keep signed lobes)";
  } else if (degree > detail::kMaxKernelDegree) {
    why = "the kernel proposal goes up to degree 32";
  } else if (set_->FindKernel() < 0) {
    why = "the set has no kernel lobe (bake it with kernel candidates)";
  } else if (mode_ == SampleMode::kPaper) {
    why = "paper mode samples basis-function lobes only";
  }
  if (why != nullptr) {
    if (proposal == Proposal::kKernels) detail::Fail(ErrorCode::kUnsupported, kWhere, why);
    return false;
  }
  const detail::KernelTable& table = detail::GetKernelTable(degree);
  const detail::KernelGrid& grid = table.grid;
  const bool predict = proposal == Proposal::kAuto && lobes_baked;
  const bool exact = mode_ == SampleMode::kExact;
  const double kernel_mass = grid.kernel().Mass();
  if (predict) {
    // Predicted cost of expected_samples samples: draws per sample (W / Z+ in exact mode, one
    // in mixture mode) times a draw, plus the kernels' setup. Z+ may not be known yet: int f
    // <= Z+ stands in first, which can only overstate the lobes' cost; if the lobes win even
    // so against kernels that accept every draw, nothing more is computed. Else the coarse
    // grid forecasts the kernels' W and Z+ (a quarter of the weights' cost).
    const double setup = KernelSetupNs(grid);
    const double lobes_draw = DrawNs(degree);
    const double kernels_draw = DrawNs(grid.kernel().degree()) + kKernelDrawNs;
    const auto lobes = [&](double z) {
      return expected_samples * (exact ? proposal_mass_ / z : 1) * lobes_draw;
    };
    if (lobes(positive_estimate_) <= setup + expected_samples * kernels_draw) return false;
    double estimate = 0;
    std::vector<double> coarse(static_cast<size_t>(table.coarse.centre_count()));
    table.coarse.Weights(coeffs_, coarse, exact && positive_mass_ < 0 ? &estimate : nullptr);
    positive_estimate_ = std::max(positive_estimate_, estimate);
    const double z = positive_estimate_;
    const double kernels = setup + expected_samples *
                                       (exact ? table.coarse.ProposalMass(coarse) / z : 1) *
                                       kernels_draw;
    if (!(kernels < lobes(z))) return false;
  }
  std::vector<double> a(static_cast<size_t>(grid.centre_count()));
  grid.Weights(coeffs_, a);
  const double kernel_proposal_mass = grid.ProposalMass(a);
  // The kernel proposal: g's coefficients A |a|, the alias table over centres by |a_j| int K.
  const double peak = kernel_proposal_mass / kernel_mass * grid.kernel().Bound();
  if (!std::isfinite(kernel_proposal_mass * scale_) || !std::isfinite(peak * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "coefficients up to " + detail::Format(scale_) +
                     " in magnitude make the kernel proposal overflow double");
  }
  proposal_ = Proposal::kKernels;
  kernel_ = &table;
  kernel_degree_ = grid.kernel().degree();
  std::vector<double> weights(a.size());
  for (size_t j = 0; j < a.size(); ++j) weights[j] = std::fabs(a[j]);
  proposal_coeffs_.resize(static_cast<size_t>(BasisCount(kernel_degree_)));
  grid.Coefficients(weights, proposal_coeffs_);
  proposal_coeffs_float_.assign(proposal_coeffs_.begin(), proposal_coeffs_.end());
  padded_coeffs_ = coeffs_;
  padded_coeffs_.resize(proposal_coeffs_.size(), 0.0);
  padded_coeffs_float_.assign(padded_coeffs_.begin(), padded_coeffs_.end());
  for (double& w : weights) w *= kernel_mass;
  kernel_weights_ = std::move(a);
  lobes_.clear();
  stored_.assign(weights.size(), static_cast<uint32_t>(set_->FindKernel()));
  proposal_mass_ = kernel_proposal_mass;
  BuildAlias(weights);
  return true;
}

double Density::NormalizedPositiveMass() const {
  std::call_once(*positive_once_, [this] {
    if (positive_mass_ < 0)
      positive_mass_ = IntegratePositivePart(set_->domain(), degree(), coeffs_);
  });
  return positive_mass_;
}

void Density::EvaluateFG(std::span<const double> x, std::span<const double> y,
                         std::span<const double> z, std::span<double> f,
                         std::span<double> g) const {
  if (kernel_ != nullptr) {
    // One pass over the kernel's basis for f and g, the directions checked as
    // EvalDensityProposal checks them.
    detail::CheckDirections<double>("Density", {x, y, z});
    const size_t n = x.size();
    simd::EvalDensityMixture<double>(false, kernel_degree_, padded_coeffs_.data(),
                                     proposal_coeffs_.data(), n, x.data(), y.data(), z.data(),
                                     f.data(), g.data());
    return;
  }
  EvalDensityProposal<double>(domain(), degree(), coeffs_, {x, y, z}, f, g);
}

double Density::Evaluate(const Vector3d& w) const {
  double f, g;
  EvaluateFG({&w.x, 1}, {&w.y, 1}, {&w.z, 1}, {&f, 1}, {&g, 1});
  return f * scale_;
}

double Density::EvaluateProposal(const Vector3d& w) const {
  double f, g;
  EvaluateFG({&w.x, 1}, {&w.y, 1}, {&w.z, 1}, {&f, 1}, {&g, 1});
  return g * scale_;
}

double Density::PDF(const Vector3d& w) const {
  if (domain() == Domain::kHemisphere && w.z < 0) return 0;
  double f, g;
  EvaluateFG({&w.x, 1}, {&w.y, 1}, {&w.z, 1}, {&f, 1}, {&g, 1});
  switch (mode_) {
    case SampleMode::kMixture:
      return g / proposal_mass_;
    case SampleMode::kExact:
      return std::max(f, 0.0) / NormalizedPositiveMass();
    case SampleMode::kPaper:
      break;
  }
  throw Error(ErrorCode::kUnsupported,
              "Density::PDF: the paper's pdf depends on the basis function a sample came "
              "from, not on its direction alone");
}

void Density::TargetPDF(std::span<const double> x, std::span<const double> y,
                        std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::TargetPDF", "out", out.size(), x.size());
  const double mass = NormalizedPositiveMass();
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) {
    out[k] = hemisphere && z[k] < 0 ? 0.0 : std::max(f[k], 0.0) / mass;
  }
}

void Density::ProposalPDF(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvaluateFG(x, y, z, f, g);
  detail::CheckSize("Density::ProposalPDF", "out", out.size(), x.size());
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) {
    out[k] = hemisphere && z[k] < 0 ? 0.0 : g[k] / proposal_mass_;
  }
}

}  // namespace shs
