// The baked sets of the sampler and density tests (sampler_test.cpp, density_test.cpp).
#pragma once

#include <cstdint>
#include <memory>

#include "peers/sets.h"
#include "shs/sequence.h"

namespace shs::test {

// Pools large enough that the fit tests' samples (times W / Z+ draws in exact mode) never
// wrap: a reused pool repeats samples, which a chi-square test rightly sees.
inline uint64_t Candidates(int degree) { return degree <= 4 ? 1 << 19 : 1 << 17; }

// Baked sets shared by the tests of one process.
inline std::shared_ptr<const SequenceSet> Set(Domain domain, int degree,
                                              GeneratorKind generator = GeneratorKind::kCounter,
                                              uint64_t candidates = 0) {
  return peers::BakedSet(domain, degree, generator, candidates ? candidates : Candidates(degree),
                         7);
}

}  // namespace shs::test
