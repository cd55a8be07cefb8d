// Vose's alias table over n weighted entries, picked by one uniform 64-bit word.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace shs::detail {

class AliasTable {
 public:
  AliasTable() = default;
  // Weights >= 0 with a positive sum.
  explicit AliasTable(std::span<const double> weights);

  size_t size() const { return alias_.size(); }

  // The entry of a uniform word: its high 32 bits choose slot j, which keeps entry j when the
  // low 32 bits are below threshold j and else takes its alias. Branch-free: the comparison is
  // a coin flip the predictor cannot learn.
  uint32_t Sample(uint64_t word) const {
    const auto slot = static_cast<uint32_t>(((word >> 32) * size()) >> 32);
    const uint32_t keep = 0u - static_cast<uint32_t>((word & 0xFFFFFFFFull) < threshold_[slot]);
    return (slot & keep) | (alias_[slot] & ~keep);
  }
  // Sample of each of n words, into entries.
  void SampleBatch(size_t n, const uint64_t* words, uint32_t* entries) const {
    const uint64_t* threshold = threshold_.data();
    const uint32_t* alias = alias_.data();
    const uint64_t count = size();
    for (size_t i = 0; i < n; ++i) {
      const uint64_t word = words[i];
      const auto slot = static_cast<uint32_t>(((word >> 32) * count) >> 32);
      const uint32_t keep = 0u - static_cast<uint32_t>((word & 0xFFFFFFFFull) < threshold[slot]);
      entries[i] = (slot & keep) | (alias[slot] & ~keep);
    }
  }
  // The probability of entry i: its weight over the sum.
  double PMF(uint32_t i) const { return pmf_[i]; }

 private:
  std::vector<uint64_t> threshold_;  // 2^32 times the share slot j keeps
  std::vector<uint32_t> alias_;
  std::vector<double> pmf_;
};

}  // namespace shs::detail
