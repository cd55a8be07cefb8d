// The kernel-mixture proposal of issue 8, as the measuring tools see it: the engine's own
// kernel math (engine/src/kernels.h), under the peers' names.
#pragma once

#include "kernels.h"

namespace shs::peers {

using detail::CholeskyFactor;
using detail::CholeskySolve;
using detail::FibonacciCentres;
using detail::KernelMixture;
using detail::KernelWindow;
using detail::KernelWindowName;
using detail::WeightedGram;
using detail::ZonalKernel;

}  // namespace shs::peers
