#include "proposal/alias_table.h"

namespace shs::detail {

void AliasTable::Pair(double* scaled, uint32_t* worklist, size_t small, size_t large) {
  const size_t n = size();
  for (size_t j = 0; j < n; ++j) bins_[j] = {0, static_cast<uint32_t>(j)};
  // Branch-free: whether g turns small is a coin flip. If it does, it takes s's place in line
  // (the small position just used) and the large end moves on; else the line moves on.
  size_t next_small = 0;
  while (next_small < small && large < n) {
    const uint32_t s = worklist[next_small], g = worklist[large];
    bins_[s] = {static_cast<uint32_t>(scaled[s] * 0x1p32), g};  // exact: a power of 2
    scaled[g] -= 1 - scaled[s];
    const size_t turns = scaled[g] < 1 ? 1 : 0;
    large += turns;
    next_small += 1 - turns;
    worklist[next_small - (1 - turns)] = turns != 0 ? g : s;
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
