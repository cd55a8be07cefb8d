#include "proposal/alias_table.h"

namespace shs::detail {

void AliasTable::Pair(double* scaled, uint32_t* worklist, size_t small, size_t large) {
  const size_t n = size();
  for (size_t j = 0; j < n; ++j) bins_[j] = {0, static_cast<uint32_t>(j)};
  size_t next_small = 0;
  while (next_small < small && large < n) {
    const uint32_t s = worklist[next_small++], g = worklist[large];
    bins_[s] = {static_cast<uint32_t>(scaled[s] * 0x1p32), g};  // exact: a power of 2
    scaled[g] -= 1 - scaled[s];
    if (scaled[g] < 1) {  // g turns small: it takes the next small position in line
      ++large;
      worklist[--next_small] = g;
    }
  }
  // Whatever remains keeps its slot: rounding left it at (almost exactly) 1.
}

double AliasTable::PMF(uint32_t i) const {
  constexpr double kWord = 0x1p32;
  double share = 0;
  for (size_t j = 0; j < size(); ++j) {
    const Bin& bin = bins_[j];
    const bool whole = bin.alias == j;
    if (j == i) share += whole ? 1 : bin.threshold / kWord;
    if (!whole && bin.alias == i) share += 1 - bin.threshold / kWord;
  }
  return share / static_cast<double>(size());
}

}  // namespace shs::detail
