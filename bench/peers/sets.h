// Baked sets shared within a process by the benchmarks and the tests. Header-only, so that
// tests use it without linking the peers.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "shs/sequence.h"

namespace shs::peers {

// The set of these options, baked on first use and kept (thread-safe); kernel_candidates > 0
// adds the kernel-mixture proposal's lobe (sphere).
inline std::shared_ptr<const SequenceSet> BakedSet(Domain domain, int degree,
                                                   GeneratorKind generator, uint64_t candidates,
                                                   uint64_t seed = 1,
                                                   uint64_t kernel_candidates = 0) {
  using Key = std::tuple<Domain, int, GeneratorKind, uint64_t, uint64_t, uint64_t>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const SequenceSet>> cache;
  const std::lock_guard lock(mutex);
  auto& set = cache[{domain, degree, generator, candidates, seed, kernel_candidates}];
  if (!set) {
    BakeOptions o;
    o.domain = domain;
    o.degree = degree;
    o.candidates = candidates;
    o.generator = generator;
    o.seed = seed;
    o.kernel_candidates = kernel_candidates;
    set = SequenceSet::Bake(o);
  }
  return set;
}

}  // namespace shs::peers
