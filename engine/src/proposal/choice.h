// Proposal::kAuto's decision: in mixture mode the tent where the cost model (shs::ProposalCosts)
// predicts it more accurate per second than the signed lobes; else lobes or kernels, whichever
// it predicts cheaper for the expected number of samples, the kernels' setup included.
#pragma once

#include <span>

#include "shs/density.h"

namespace shs::detail {

struct ProposalQuery {
  Proposal requested;
  SampleMode mode;
  const SequenceSet* set;
  bool lobes_baked;         // every lobe of the coefficients is in the set
  double expected_samples;  // >= 1
  double lobe_mass;         // W with the lobes
  bool positive_known;      // Z+ computed already (the estimate is then Z+ itself)
  std::span<const double> coeffs;
  double caller_ns = 0;  // DensityOptions::caller_ns
};

class KernelGrid;

// The kernels' setup work for a grid, in the units ProposalCosts::setup_unit_ns prices: the
// grid's transforms.
double KernelSetupUnits(const KernelGrid& grid);

// The tent's setup work at a degree and ring count, in the units ProposalCosts::
// tent_setup_unit_ns prices: the rings' row combinations and the nodes' trigonometric sums.
double TentSetupUnits(int degree, int rings);

// Mixture mode's variance per second, tent against signed lobes. The tent follows f+ to within
// a few percent (its variance is about f+ / Z+'s); the lobes' g / W, with f+ <= g, has at most
// W / Z+ times that second moment. So the tent is predicted better when its setup and draws
// cost less than the lobes' draws weighted by W / Z+, the caller's cost C for the vector and its
// samples on both sides: setup + S tent_draw + C < (S lobe_draw + C) W / Z.
// With int f <= Z+ for Z the factor is overstated, which errs towards the tent only for vectors
// whose lobes cancel. Also what shs::MakePlan assumes of kAuto, to size Y_0^0+'s pool.
bool TentPredictedBetter(const ProposalCosts& costs, int degree, double expected_samples,
                         double lobe_mass, double positive_estimate, double caller_ns);

// The bound's setup work at a degree and ring count, in the units ProposalCosts::
// bound_setup_unit_ns prices: three ring syntheses of the (R + 1) 2R nodes and 32 per cell.
double BoundSetupUnits(int degree, int rings);
// The bound's f alone (simd::EvalDensity, the column form) per basis term, as a share of
// basis_ns, the lobes' f and g: 0.48-0.49 measured at L = 8, 16, 32 (bench/basis_bench,
// BM_DensitySimd against BM_DensityProposalSimd, float).
inline constexpr double kBoundTermShare = 0.5;
// What a bound draw's f alone costs at a degree, as kAuto prices it (and --calibrate fits
// bound_draw_ns beyond it): kBoundTermShare basis_ns (L + 1)^2.
double BoundFNs(const ProposalCosts& costs, int degree);

// The kernels' cost as the coarse grid forecast it, kept by the Density's constructor so that
// ChooseBound and ChooseKernels forecast once between them.
struct KernelForecast {
  bool made = false;
  double ns = 0;
};

// True: use the bound: kBound requested, or kAuto in exact mode with Y_0^0+ baked and the bound's
// predicted setup and draws for the expected samples below the lobes' and the kernels'.
// `positive_estimate` as ChooseKernels'.
bool ChooseBound(const ProposalQuery& query, double& positive_estimate, KernelForecast& forecast);

// True: use the tent: kTent requested, or kAuto in mixture mode with Y_0^0+ baked and the tent
// predicted better, or the lobes missing and no kernels to take their place.
bool ChooseTent(const ProposalQuery& query, double positive_estimate);

// True: use the kernels. Throws kUnsupported when kernels are requested but the set, domain,
// degree or mode rules them out. `positive_estimate` (a lower bound of Z+) may be raised by the
// forecast of the coarse grid.
bool ChooseKernels(const ProposalQuery& query, double& positive_estimate, KernelForecast& forecast);

}  // namespace shs::detail
