#include "proposal/choice.h"

#include <algorithm>
#include <limits>
#include <mutex>
#include <vector>

#include "proposal/bound_grid.h"
#include "proposal/kernel_grid.h"
#include "proposal/proposal.h"
#include "replay/pipeline.h"
#include "validate.h"

namespace shs {
namespace {

std::mutex& CostsMutex() {
  static std::mutex mutex;
  return mutex;
}

ProposalCosts& Costs() {
  static ProposalCosts costs;
  return costs;
}

}  // namespace

void SetProposalCosts(const ProposalCosts& costs) {
  const double values[] = {
      costs.draw_ns,       costs.basis_ns,      costs.kernel_draw_ns, costs.setup_ns,
      costs.setup_unit_ns, costs.tent_draw_ns,  costs.tent_setup_ns,  costs.tent_setup_unit_ns,
      costs.exact_draw_ns, costs.bound_draw_ns, costs.bound_setup_ns, costs.bound_setup_unit_ns};
  for (double v : values) {
    if (!(v >= 0 && v < 1e12)) {
      detail::Fail(ErrorCode::kInvalidArgument, "SetProposalCosts",
                   "cost " + detail::Format(v) + " ns is not a finite non-negative number");
    }
  }
  if (!(costs.draw_ns > 0)) {
    detail::Fail(ErrorCode::kInvalidArgument, "SetProposalCosts", "draw_ns must be positive");
  }
  const std::lock_guard lock(CostsMutex());
  Costs() = costs;
}

ProposalCosts GetProposalCosts() {
  const std::lock_guard lock(CostsMutex());
  return Costs();
}

namespace detail {

double KernelSetupUnits(const KernelGrid& grid) {
  const double l = grid.degree(), m = grid.kernel().degree(), size = grid.ring_size();
  return grid.rings() * (2 * size * (l + m + 2) + (l + 1) * (l + 2) + (m + 1) * (m + 2));
}

double TentSetupUnits(int degree, int rings) {
  const double orders = degree + 1, ring_count = rings + 1;
  return ring_count * (orders * orders + 2.0 * rings * orders);
}

double BoundSetupUnits(int degree, int rings) {
  const double orders = degree + 1, ring_count = rings + 1, cells = 2.0 * rings * rings;
  return 3 * ring_count * (orders * orders + 2.0 * rings * (2 * degree + 1)) + 32 * cells;
}

double BoundFNs(const ProposalCosts& costs, int degree) {
  return kBoundTermShare * costs.basis_ns * BasisCount(degree);
}

namespace {

// The bound's acceptance Z+ / W at the default R that kAuto assumes (measured 0.87-0.92 at
// L = 4 .. 32 for sharp lobes; smoother vectors accept more).
constexpr double kBoundAcceptance = 0.85;

double DrawNs(const ProposalCosts& c, int degree) {
  return c.draw_ns + c.basis_ns * BasisCount(degree);
}

double KernelSetupNs(const ProposalCosts& c, const KernelGrid& grid) {
  return c.setup_ns + c.setup_unit_ns * KernelSetupUnits(grid);
}

// The draws exact mode evaluates for E expected: E and the first round's margin past it (a
// round is RoundDraws of its expected draws, at most a batch). At 16 samples of a lobe
// accepting 4% that is 1.25 E: few samples cost more per draw than many.
double ExactDraws(double expected) {
  const double round = std::min(expected, static_cast<double>(kBatch));
  return expected + RoundDraws(round) - round;
}

// Why the kernels cannot serve this query, or null.
const char* KernelsRuledOut(const ProposalQuery& q) {
  if (q.set->domain() != Domain::kSphere) {
    return "the kernel proposal is for the sphere (hemisphere densities keep signed lobes)";
  }
  if (q.set->degree() > kMaxKernelDegree) return "the kernel proposal goes up to degree 32";
  if (q.set->FindKernel() < 0) return "the set has no kernel lobe (bake it with kernel candidates)";
  if (q.mode == SampleMode::kPaper) return "paper mode samples basis-function lobes only";
  return nullptr;
}

// Predicted cost of the expected samples with lobes and with kernels (infinite where the query
// rules them out): draws per sample (W / Z+ in exact mode, one in mixture mode) times a draw,
// plus the kernels' setup. Z+ may not be known yet: int f <= Z+ stands in first, which can only
// overstate the lobes' cost; if the lobes win even so against kernels that accept every draw,
// or `bar` (another proposal's cost) beats those kernels or loses to the lobes, the kernels are
// not forecast. Else the coarse grid forecasts the kernels' W and Z+ (a quarter of the
// weights' cost).
struct PredictedNs {
  double lobes, kernels;
};

PredictedNs LobesAndKernelsNs(const ProposalQuery& q, bool kernels_possible,
                              double& positive_estimate, double bar, KernelForecast& forecast) {
  const ProposalCosts costs = GetProposalCosts();
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const bool exact = q.mode == SampleMode::kExact;
  const double exact_extra = exact ? costs.exact_draw_ns : 0;
  const double samples = q.expected_samples;
  const auto draws = [&](double per_sample) {
    return exact ? ExactDraws(samples * per_sample) : samples;
  };
  const double lobes_draw = DrawNs(costs, q.set->degree()) + exact_extra;
  const auto lobes = [&](double z) {
    return q.lobes_baked ? draws(q.lobe_mass / z) * lobes_draw : kNever;
  };
  if (!kernels_possible) return {lobes(positive_estimate), kNever};
  const KernelTable& table = GetKernelTable(q.set->degree());
  const double setup = KernelSetupNs(costs, table.grid);
  const double kernels_draw =
      DrawNs(costs, table.grid.kernel().degree()) + costs.kernel_draw_ns + exact_extra;
  const double floor = setup + draws(1) * kernels_draw;
  // No forecast where it cannot change the decision: the lobes or `bar` at most the kernels'
  // least cost, or `bar` (another proposal's) losing to the lobes whatever the kernels cost.
  const double lobes_now = lobes(positive_estimate);
  if (forecast.made) return {lobes_now, forecast.ns};
  if (std::min(lobes_now, bar) <= floor || (bar < kNever && bar >= lobes_now)) {
    return {lobes_now, floor};
  }
  double estimate = 0;
  std::vector<double> coarse(static_cast<size_t>(table.coarse.centre_count()));
  table.coarse.Weights(q.coeffs, coarse, exact && !q.positive_known ? &estimate : nullptr);
  positive_estimate = std::max(positive_estimate, estimate);
  const double z = positive_estimate;
  forecast = {true, setup + draws(table.coarse.ProposalMass(coarse) / z) * kernels_draw};
  return {lobes(z), forecast.ns};
}

bool KernelsPredictedCheaper(const ProposalQuery& q, double& positive_estimate,
                             KernelForecast& forecast) {
  const PredictedNs ns = LobesAndKernelsNs(q, true, positive_estimate,
                                           std::numeric_limits<double>::infinity(), forecast);
  return ns.kernels < ns.lobes;
}

}  // namespace

bool TentPredictedBetter(const ProposalCosts& c, int degree, double expected_samples,
                         double lobe_mass, double positive_estimate, double caller_ns) {
  // A vector nowhere positive (Density refuses it; MakePlan in mixture mode does not look):
  // nothing to weigh, and no division by zero.
  if (!(positive_estimate > 0)) return true;
  const double tent = c.tent_setup_ns +
                      c.tent_setup_unit_ns * TentSetupUnits(degree, DefaultTentRings(degree)) +
                      expected_samples * c.tent_draw_ns + caller_ns;
  const double lobes =
      (expected_samples * DrawNs(c, degree) + caller_ns) * lobe_mass / positive_estimate;
  return tent < lobes;
}

bool ChooseBound(const ProposalQuery& q, double& positive_estimate, KernelForecast& forecast) {
  if (q.requested == Proposal::kBound) return true;
  if (q.requested != Proposal::kAuto || q.mode != SampleMode::kExact) return false;
  const int degree = q.set->degree();
  if (q.set->FindSlot(0) < 0 || degree > kMaxBoundDegree) return false;
  const ProposalCosts c = GetProposalCosts();
  const double bound =
      c.bound_setup_ns +
      c.bound_setup_unit_ns * BoundSetupUnits(degree, DefaultBoundRings(degree)) +
      ExactDraws(q.expected_samples / kBoundAcceptance) * (c.bound_draw_ns + BoundFNs(c, degree));
  const PredictedNs others =
      LobesAndKernelsNs(q, KernelsRuledOut(q) == nullptr, positive_estimate, bound, forecast);
  return bound < std::min(others.lobes, others.kernels);
}

bool ChooseTent(const ProposalQuery& q, double positive_estimate) {
  if (q.requested == Proposal::kTent) return true;
  if (q.requested != Proposal::kAuto || q.mode != SampleMode::kMixture) return false;
  if (q.set->FindSlot(0) < 0) return false;
  // Without the lobes, and without kernels to fall back on, the tent is what can sample: a
  // plan that predicted the tent for this vector baked Y_0^0+ alone.
  if (!q.lobes_baked && q.set->FindKernel() < 0) return true;
  return TentPredictedBetter(GetProposalCosts(), q.set->degree(), q.expected_samples, q.lobe_mass,
                             positive_estimate, q.caller_ns);
}

bool ChooseKernels(const ProposalQuery& q, double& positive_estimate, KernelForecast& forecast) {
  if (q.requested == Proposal::kLobes) return false;
  if (const char* why = KernelsRuledOut(q)) {
    if (q.requested == Proposal::kKernels) Fail(ErrorCode::kUnsupported, "Density", why);
    return false;
  }
  if (q.requested == Proposal::kAuto && q.lobes_baked) {
    return KernelsPredictedCheaper(q, positive_estimate, forecast);
  }
  return true;
}

}  // namespace detail
}  // namespace shs
