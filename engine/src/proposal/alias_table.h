// Vose's alias table over n weighted entries, picked by one uniform 64-bit word.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "simd/alias.h"

namespace shs::detail {

class AliasTable {
 public:
  AliasTable() = default;
  // Weights >= 0 with a positive sum.
  explicit AliasTable(std::span<const double> weights)
      : AliasTable(
            weights, [](size_t) { return 0u; }, Sum(weights)) {}
  // The same with the weights' sum given (a caller that sums in its own order), and a
  // payload(j) kept per entry in the same allocation (the proposals' stored lobe of each entry).
  template <class PayloadOf>
  AliasTable(std::span<const double> weights, PayloadOf&& payload, double total)
      : bins_(3 * weights.size()), size_(weights.size()) {
    SetPayloads(payload);
    Build(total, weights.data());
  }
  // The same from weight(j), j < n, without a vector of them.
  template <class WeightOf, class PayloadOf>
  AliasTable(size_t n, WeightOf&& weight, PayloadOf&& payload) : bins_(3 * n), size_(n) {
    double total = 0;
    for (size_t j = 0; j < n; ++j) total += weight(j);
    FromWeightOf(weight, payload, total);
  }
  template <class WeightOf, class PayloadOf>
  AliasTable(size_t n, WeightOf&& weight, PayloadOf&& payload, double total)
      : bins_(3 * n), size_(n) {
    FromWeightOf(weight, payload, total);
  }

  size_t size() const { return size_; }
  std::span<const uint32_t> payloads() const { return {bins_.data() + 2 * size(), size()}; }

  // The entry of a uniform word (simd::AliasPickScalar).
  uint32_t Sample(uint64_t word) const {
    return simd::AliasPickScalar(bins_.data(), bins_.data() + size(), size(), word);
  }
  // Sample of each of n words, into entries.
  void SampleBatch(size_t n, const uint64_t* words, uint32_t* entries) const {
    simd::AliasPickBatch(bins_.data(), bins_.data() + size(), size(), n, words, entries);
  }
  // The probability that a uniform word picks entry i: its weight over the sum, as the table
  // holds it (thresholds in steps of 2^-32). O(n): for tests and reports.
  double PMF(uint32_t i) const;

 private:
  static double Sum(std::span<const double> weights) {
    double total = 0;
    for (double w : weights) total += w;
    return total;
  }

  template <class PayloadOf>
  void SetPayloads(PayloadOf& payload) {
    uint32_t* payloads = bins_.data() + 2 * size_;
    for (size_t j = 0; j < size_; ++j) payloads[j] = payload(j);
  }

  // The weights written out (on the stack for small tables: setup at low degree is mostly
  // allocation), then Build.
  template <class WeightOf, class PayloadOf>
  void FromWeightOf(WeightOf& weight, PayloadOf& payload, double total) {
    constexpr size_t kOnStack = 512;
    double stack[kOnStack];
    std::vector<double> heap(size_ > kOnStack ? size_ : 0);
    double* weights = size_ > kOnStack ? heap.data() : stack;
    for (size_t j = 0; j < size_; ++j) weights[j] = weight(j);
    SetPayloads(payload);
    Build(total, weights);
  }

  // Slot j keeps its own entry when the low half of the word is below thresholds[j] (2^32
  // times the share it keeps), else takes aliases[j]; a slot that keeps its entry whole has
  // itself as alias, so its threshold is moot. Thresholds, aliases and payloads in one
  // allocation, in that order. A weight of 0 is never picked: rounding leaves at most a unit
  // per entry unpaired, so only entries within n units of a whole slot can keep one unpaired.
  void Build(double total, const double* weights);
  // Pairs each small entry with a large one; `shares` holds n times the entries'
  // probabilities in units of 2^-32, the lists simd::AliasShares's split of them.
  void Pair(int64_t* shares, uint32_t* smalls, size_t small_count, const uint32_t* larges);

  std::vector<uint32_t> bins_;
  size_t size_ = 0;
};

}  // namespace shs::detail
