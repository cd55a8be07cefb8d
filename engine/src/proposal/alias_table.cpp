#include "proposal/alias_table.h"

namespace shs::detail {

void AliasTable::Pair(double* scaled, uint32_t* worklist, size_t small, size_t large) {
  const size_t n = size();
  uint32_t* thresholds = bins_.data();
  uint32_t* aliases = thresholds + n;
  for (size_t j = 0; j < n; ++j) thresholds[j] = 0, aliases[j] = static_cast<uint32_t>(j);
  // The large entry g and its share stay in registers while small ones take from it; only
  // when it turns small does it go back in line (in the small position just used) and the
  // next large one come in.
  size_t next_small = 0;
  if (next_small < small && large < n) {
    uint32_t g = worklist[large];
    double share = scaled[g];
    while (true) {
      const uint32_t s = worklist[next_small];
      thresholds[s] = static_cast<uint32_t>(scaled[s] * 0x1p32);  // exact: a power of 2
      aliases[s] = g;
      share -= 1 - scaled[s];
      if (share < 1) {
        scaled[g] = share;
        worklist[next_small] = g;
        if (++large == n) break;
        g = worklist[large];
        share = scaled[g];
      } else if (++next_small == small) {
        scaled[g] = share;
        break;
      }
    }
  }
  // Whatever remains keeps its slot: rounding left it at (almost exactly) 1.
}

double AliasTable::PMF(uint32_t i) const {
  constexpr double kWord = 0x1p32;
  const uint32_t* thresholds = bins_.data();
  const uint32_t* aliases = thresholds + size();
  double share = 0;
  for (size_t j = 0; j < size(); ++j) {
    const bool whole = aliases[j] == j;
    if (j == i) share += whole ? 1 : thresholds[j] / kWord;
    if (!whole && aliases[j] == i) share += 1 - thresholds[j] / kWord;
  }
  return share / static_cast<double>(size());
}

}  // namespace shs::detail
