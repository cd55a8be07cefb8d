// The cost model of Proposal::kAuto as a JSON file (shs::ProposalCosts, shs/density.h), as
// `bench/proposal_bench --calibrate FILE` writes it:
//
//   {
//     "description": "...",
//     "draw_ns": 6.4, "basis_ns": 0.0495, "kernel_draw_ns": 2,
//     "setup_ns": 1100, "setup_unit_ns": 0.125,
//     "tent_draw_ns": 10.7, "tent_setup_ns": 500, "tent_setup_unit_ns": 0.063,
//     "exact_draw_ns": 8.5,
//     "bound_draw_ns": 13.2, "bound_setup_ns": 0, "bound_setup_unit_ns": 0.129
//   }
//
// One flat object; every field is optional (the defaults of ProposalCosts stand in).
#pragma once

#include <string>

#include "shs/density.h"
#include "shs/export.h"

namespace shs {

// Throws kInvalidArgument naming `source` and the key or position of anything wrong: not one
// flat object, an unknown or repeated key, a value that is not a non-negative number.
SHS_API ProposalCosts ParseProposalCosts(const std::string& text, const std::string& source);

// Throws kIo naming the file when it cannot be read.
SHS_API ProposalCosts LoadProposalCosts(const std::string& path);

}  // namespace shs
