#include "proposal/alias_table.h"

namespace shs::detail {

AliasTable::AliasTable(std::span<const double> weights) {
  const size_t n = weights.size();
  double total = 0;
  for (double w : weights) total += w;
  pmf_.resize(n);
  for (size_t j = 0; j < n; ++j) pmf_[j] = weights[j] / total;
  // Scaled shares, and a worklist: small ones from the front, large ones from the back.
  std::vector<double> scaled(n);
  std::vector<uint32_t> worklist(n);
  size_t small = 0, large = n;
  for (size_t j = 0; j < n; ++j) {
    scaled[j] = weights[j] * static_cast<double>(n) / total;
    worklist[scaled[j] < 1 ? small++ : --large] = static_cast<uint32_t>(j);
  }
  alias_.resize(n);
  threshold_.resize(n);
  for (size_t j = 0; j < n; ++j) {
    alias_[j] = static_cast<uint32_t>(j);
    threshold_[j] = uint64_t{1} << 32;
  }
  // Pair each small slot with a large one, which gives it the rest of its share.
  size_t next_small = 0;
  while (next_small < small && large < n) {
    const uint32_t s = worklist[next_small++], g = worklist[large];
    threshold_[s] = static_cast<uint64_t>(scaled[s] * 0x1p32);  // exact: a power of 2
    alias_[s] = g;
    scaled[g] -= 1 - scaled[s];
    if (scaled[g] < 1) {  // g turns small: it takes the next small position in line
      ++large;
      worklist[--next_small] = g;
    }
  }
  // Whatever remains keeps its slot: rounding left it at (almost exactly) 1.
}

}  // namespace shs::detail
