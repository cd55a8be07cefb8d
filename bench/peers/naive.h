// The seed paper's Algorithm 2 as written, the baseline every claim is measured against:
// pick a basis function by weight, step the generator past 2 x skip outputs one at a time,
// take two more, map them with trigonometry, and return the paper's "probability"
// (pick probability times the picked basis function normalized by its peak). Scalar, one
// direction per call, over the same baked sequences as the engine.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "shs/density.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs::peers {

class NaiveSampler {
 public:
  // The set must use an xorshift generator (the paper's).
  NaiveSampler(const Density& density);

  DirectionSample<double> Sample();

 private:
  struct Lobe {
    std::span<const uint8_t> skips;
    uint64_t byte = 0, state = 0, samples = 0, taken = 0;
    LobeCursor start;
    int l = 0, m = 0;
    double sign = 1, bound = 1, probability = 0;
  };
  bool hemisphere_;
  std::vector<double> cdf_;
  std::vector<Lobe> lobes_;
  Xorshift64Star picks_;
};

}  // namespace shs::peers
