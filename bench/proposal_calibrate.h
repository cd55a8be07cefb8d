// `proposal_bench --calibrate FILE`: fits shs::ProposalCosts on this machine and writes them
// as JSON, the file shs::LoadProposalCosts (and the CLI's SHS_PROPOSAL_COSTS) reads.
#pragma once

#include <memory>
#include <string>

#include "shs/sequence.h"

namespace shs {

// `kernel_set(degree)`: every lobe and the kernel lobe of that degree.
int Calibrate(const std::string& path,
              std::shared_ptr<const SequenceSet> (*kernel_set)(int degree));

}  // namespace shs
