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
            weights.size(), [&](size_t j) { return weights[j]; }, [](size_t) { return 0u; }) {}
  // The same from weight(j), j < n, without a vector of them, and a payload(j) kept per entry
  // in the same allocation (the proposals' stored lobe of each entry).
  template <class WeightOf, class PayloadOf>
  AliasTable(size_t n, WeightOf&& weight, PayloadOf&& payload) : bins_(3 * n), size_(n) {
    double total = 0;
    for (size_t j = 0; j < n; ++j) total += weight(j);
    SetPayloads(payload);
    Build(total, weight);
  }
  // The same with the weights' sum given (a caller that sums in its own order).
  template <class WeightOf, class PayloadOf>
  AliasTable(size_t n, WeightOf&& weight, PayloadOf&& payload, double total)
      : bins_(3 * n), size_(n) {
    SetPayloads(payload);
    Build(total, weight);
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
  template <class PayloadOf>
  void SetPayloads(PayloadOf& payload) {
    uint32_t* payloads = bins_.data() + 2 * size_;
    for (size_t j = 0; j < size_; ++j) payloads[j] = payload(j);
  }

  // Slot j keeps its own entry when the low half of the word is below thresholds[j] (2^32
  // times the share it keeps), else takes aliases[j]; a slot that keeps its entry whole has
  // itself as alias, so its threshold is moot. Thresholds, aliases and payloads in one
  // allocation, in that order.
  template <class WeightOf>
  void Build(double total, WeightOf& weight);
  // Pairs each small slot with a large one; `scaled` and `worklist` hold n entries each.
  void Pair(double* scaled, uint32_t* worklist, size_t small, size_t large);

  std::vector<uint32_t> bins_;
  size_t size_ = 0;
};

template <class WeightOf>
void AliasTable::Build(double total, WeightOf& weight) {
  // Scaled shares, and a worklist: small ones from the front, large ones from the back. Small
  // tables (most densities) keep them on the stack: setup at low degree is mostly allocation.
  constexpr size_t kOnStack = 1024;
  const size_t n = size();
  double scaled_stack[kOnStack];
  uint32_t worklist_stack[kOnStack];
  std::vector<double> scaled_heap;
  std::vector<uint32_t> worklist_heap;
  double* scaled = scaled_stack;
  uint32_t* worklist = worklist_stack;
  if (n > kOnStack) {
    scaled_heap.resize(n);
    worklist_heap.resize(n);
    scaled = scaled_heap.data();
    worklist = worklist_heap.data();
  }
  for (size_t j = 0; j < n; ++j) scaled[j] = weight(j) * static_cast<double>(n);
  simd::DivideBy(n, scaled, total);
  size_t small = 0, large = n;
  for (size_t j = 0; j < n; ++j)
    worklist[scaled[j] < 1 ? small++ : --large] = static_cast<uint32_t>(j);
  Pair(scaled, worklist, small, large);
}

}  // namespace shs::detail
