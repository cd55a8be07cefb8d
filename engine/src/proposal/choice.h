// Proposal::kAuto's decision: lobes or kernels, whichever the cost model (shs::ProposalCosts)
// predicts cheaper for the expected number of samples, the kernels' setup included.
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
};

class KernelGrid;

// The kernels' setup work for a grid, in the units ProposalCosts::setup_unit_ns prices: the
// grid's transforms.
double KernelSetupUnits(const KernelGrid& grid);

// True: use the kernels. Throws kUnsupported when kernels are requested but the set, domain,
// degree or mode rules them out. `positive_estimate` (a lower bound of Z+) may be raised by the
// forecast of the coarse grid.
bool ChooseKernels(const ProposalQuery& query, double& positive_estimate);

}  // namespace shs::detail
