// The Highway targets of this build: which one dynamic dispatch picks, and how it rounds
// a * b + c, so that a scalar twin can reproduce a SIMD routine bit for bit.
#pragma once

#include <cstdint>
#include <vector>

namespace shs::simd {

// How a scalar twin rounds a * b + c: separately (fast on any CPU), or once, as the SIMD
// routines do on targets with native FMA.
enum class Rounding { kSeparate, kFused };

// The targets compiled into this build that this CPU supports, best first.
std::vector<int64_t> SupportedTargets();
// The name of the target dispatch picks now (tests restrict it to one target at a time).
const char* DispatchedTargetName();
// The rounding of that target's MulAdd / MulSub.
Rounding DispatchedRounding();

}  // namespace shs::simd
